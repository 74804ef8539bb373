# The benchmark engine (plots/benchmark.h): jobs, the thread pool, records and
# summaries (engine.cpp); the table, CSV, JSON and curve data (reports.cpp).
target_sources(plots PRIVATE engine.cpp reports.cpp)
find_package(Threads REQUIRED)
target_link_libraries(plots PRIVATE Threads::Threads)

# The benchmark engine (plots/benchmark.h): jobs, the thread pool, records and
# summaries (engine.cpp); the table, CSV, JSON and curve data (reports.cpp);
# the information bound B_p a table divides by (information_bound.cpp).
target_sources(plots PRIVATE engine.cpp reports.cpp information_bound.cpp)
find_package(Threads REQUIRED)
target_link_libraries(plots PRIVATE Threads::Threads)

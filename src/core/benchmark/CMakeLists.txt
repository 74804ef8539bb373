# The benchmark engine (plots/benchmark.h), a layer over the runner: jobs,
# the thread pool, records and summaries (engine.cpp); the table, CSV, JSON
# and curve data (reports.cpp); the information bound B_p a table divides by
# (information_bound.cpp).
plots_add_layer(plots_benchmark
  SOURCES engine.cpp reports.cpp information_bound.cpp
  DEPENDS plots_runner
  INTO plots)
find_package(Threads REQUIRED)
target_link_libraries(plots_benchmark PRIVATE Threads::Threads)  # for its compile flags
target_link_libraries(plots PRIVATE Threads::Threads)

# Wall-clock benchmarks (Google Benchmark, the distribution's libbenchmark-dev).
# Built by default, run on demand: build/bench/plots-microbench. They are not
# part of ctest: timings belong in docs/benchmarks.md, not in assertions.
find_package(benchmark REQUIRED)
add_executable(plots-microbench microbench.cpp)
plots_warnings(plots-microbench)
target_link_libraries(plots-microbench PRIVATE plots::plots benchmark::benchmark)
# The policy-gradient baselines' speed, down to the networks (machinery the
# library does not export: the benchmark links their layer).
target_sources(plots-microbench PRIVATE neural.cpp)
target_link_libraries(plots-microbench PRIVATE plots_neural)
# The Box2D arm: what a reset and a step cost, and a learning run
# (continuous.cpp).
target_sources(plots-microbench PRIVATE continuous.cpp)
target_link_libraries(plots-microbench PRIVATE plots::continuous)

# One learning run on a long sketched chain, for CPU time and peak RSS
# (/usr/bin/time -v): the scale figures of docs/benchmarks.md.
add_executable(plots-scale plots_scale.cpp)
plots_warnings(plots-scale)
target_link_libraries(plots-scale PRIVATE plots::plots CLI11::CLI11)

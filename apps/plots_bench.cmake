# plots-bench: the paper's Table 1 and learning curves in one command.
find_package(Threads REQUIRED)
add_executable(plots-bench plots_bench.cpp cli_common.cpp)
plots_warnings(plots-bench)
target_link_libraries(plots-bench PRIVATE plots::plots CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
# --plot runs scripts/plot_curves.py, found in the source tree for a build
# run in place and under share/plots/scripts once installed.
target_compile_definitions(plots-bench PRIVATE
  PLOTS_SOURCE_SCRIPT_DIR="${PROJECT_SOURCE_DIR}/scripts"
  PLOTS_INSTALL_SCRIPT_DIR="${CMAKE_INSTALL_FULL_DATADIR}/plots/scripts")
install(TARGETS plots-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/plot_curves.py DESTINATION ${CMAKE_INSTALL_DATADIR}/plots/scripts)

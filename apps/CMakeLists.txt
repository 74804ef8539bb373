# The command-line tools: they parse the command line and print; what they
# run is the libraries'. Installed with an RPATH relative to themselves, so a
# moved install tree still finds its libraries.
add_library(plots_cli_common STATIC cli_common.cpp plot_scripts.cpp)
plots_warnings(plots_cli_common)
target_link_libraries(plots_cli_common PUBLIC plots::plots plots::continuous CLI11::CLI11)

add_executable(plots-run plots_run.cpp plots_run_continuous.cpp)
add_executable(plots-demos plots_demos.cpp)
add_executable(plots-bench plots_bench.cpp)
foreach(tool plots-run plots-demos plots-bench)
  plots_warnings(${tool})
  target_link_libraries(${tool} PRIVATE plots_cli_common)
  set_target_properties(${tool} PROPERTIES INSTALL_RPATH "${PLOTS_TOOL_INSTALL_RPATH}")
endforeach()
install(TARGETS plots-run plots-demos plots-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

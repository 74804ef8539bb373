add_executable(plots-run plots_run.cpp cli_common.cpp)
plots_warnings(plots-run)
target_link_libraries(plots-run PRIVATE plots::plots CLI11::CLI11)

add_executable(plots-demos plots_demos.cpp cli_common.cpp)
plots_warnings(plots-demos)
target_link_libraries(plots-demos PRIVATE plots::plots CLI11::CLI11)

install(TARGETS plots-run plots-demos RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Further tools (plots-bench, ...) live in their own files and add themselves here.
file(GLOB plots_app_parts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(part IN LISTS plots_app_parts)
  include(${part})
endforeach()

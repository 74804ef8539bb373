# The runner and the formats: the layer every other one builds on (see the
# top-level CMakeLists.txt), and which builds on none of them.
plots_add_layer(plots_runner
  SOURCES
    agent.cpp
    conformance.cpp
    data_files.cpp
    demonstration.cpp
    environment.cpp
    episode_runner.cpp
    errors.cpp
    parameters.cpp
    plan_file.cpp
    plugin.cpp
    registry.cpp
    isolation.cpp
    learn.cpp
    run_report.cpp
  DEPENDS plots_detail
  INTO plots)
target_compile_definitions(plots_runner PRIVATE ${plots_data_location_definitions})

# The layers over it: each subfolder (agents/, baselines/, ...) defines its
# own and adds its registrars.
file(GLOB plots_core_parts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(part IN LISTS plots_core_parts)
  get_filename_component(part_dir ${part} DIRECTORY)
  add_subdirectory(${part_dir})
endforeach()

target_sources(plots PRIVATE
  agent.cpp
  conformance.cpp
  data_files.cpp
  demonstration.cpp
  environment.cpp
  episode_runner.cpp
  parameters.cpp
  plan_file.cpp
  plugin.cpp
  registry.cpp
  isolation.cpp
  run_report.cpp)

# Each subfolder (agents/, baselines/, ...) adds its own sources and registrars.
file(GLOB plots_core_parts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(part IN LISTS plots_core_parts)
  get_filename_component(part_dir ${part} DIRECTORY)
  add_subdirectory(${part_dir})
endforeach()

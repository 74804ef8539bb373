find_package(Catch2 2 REQUIRED)
include(Catch)

# One Catch2 main for every test executable, compiled once.
add_library(plots_catch_main OBJECT support/catch_main.cpp)
target_link_libraries(plots_catch_main PUBLIC Catch2::Catch2)

# Plugin libraries the loader's tests load.
add_subdirectory(plugins)

# Tests mirror the source tree: every folder holding *_test.cpp files becomes
# one executable (tests/domains/craft -> plots_tests_domains_craft), so a new
# component's tests join the suite without editing this file.
file(GLOB_RECURSE plots_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
set(plots_test_dirs "")
foreach(source IN LISTS plots_test_sources)
  get_filename_component(dir ${source} DIRECTORY)
  list(APPEND plots_test_dirs ${dir})
endforeach()
list(REMOVE_DUPLICATES plots_test_dirs)

# catch_discover_tests makes a CMake list of the test names, so a ';' in a
# name splits it into filters that match nothing: that test would run no
# assertion under ctest and pass. Refuse such a name.
foreach(source IN LISTS plots_test_sources)
  file(STRINGS ${source} split_names REGEX "TEST_CASE\\(\"[^\"]*[;]")
  if(split_names)
    message(FATAL_ERROR "${source}: a TEST_CASE name holds ';', which ctest's discovery splits; use ',' instead")
  endif()
endforeach()

foreach(dir IN LISTS plots_test_dirs)
  file(RELATIVE_PATH relative ${CMAKE_CURRENT_SOURCE_DIR} ${dir})
  if(relative MATCHES "^(consumer|plugins)")
    continue()
  endif()
  string(REPLACE "/" "_" suffix ${relative})
  set(target plots_tests_${suffix})
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*_test.cpp)
  add_executable(${target} ${sources} $<TARGET_OBJECTS:plots_catch_main>)
  plots_warnings(${target})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${target} PRIVATE plots::plots plots::testing plots::continuous Catch2::Catch2 nlohmann_json::nlohmann_json)
  target_compile_definitions(${target} PRIVATE
    PLOTS_RUN_PATH="$<TARGET_FILE:plots-run>"
    PLOTS_DEMOS_PATH="$<TARGET_FILE:plots-demos>"
    PLOTS_BENCH_PATH="$<TARGET_FILE:plots-bench>"
    PLOTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PLOTS_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp"
    PLOTS_TEST_PLUGIN_DIR="${CMAKE_CURRENT_BINARY_DIR}/plugins")
  add_dependencies(${target} plots-run plots-demos plots-bench ${PLOTS_TEST_PLUGINS})
  catch_discover_tests(${target} TEST_PREFIX "${relative}: " PROPERTIES TIMEOUT 300)
endforeach()
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)

# Tests of machinery the libraries do not export link the layer that holds
# it (an object library: the test gets its own copy, beside the library's
# hidden one) instead of the library exporting it.
target_link_libraries(plots_tests_detail PRIVATE plots_detail)
target_link_libraries(plots_tests_core_neural PRIVATE plots_neural)
target_link_libraries(plots_tests_core_agents PRIVATE plots_agents plots_agent_parts)

# The package as users consume it (tests/consumer/): projects built against
# the *installed* tree (a discrete-only one where Box2D and NLopt cannot be
# found, a continuous one, the tea example plugin run by the installed tools),
# and an install tree that is moved before its tools run.
if(NOT PLOTS_SANITIZE AND PLOTS_SHARED_LIBS)
  add_test(NAME "consumer: find_package(plots), components, and the tea plugin from the installed tree"
    COMMAND ${CMAKE_COMMAND}
      -DPLOTS_BUILD_DIR=${PROJECT_BINARY_DIR}
      -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
      -DTEA_SOURCE_DIR=${PROJECT_SOURCE_DIR}/examples/tea
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-work
      -DGENERATOR=${CMAKE_GENERATOR}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
  add_test(NAME "consumer: a moved install tree runs plots-run, plots-bench and plots-demos"
    COMMAND ${CMAKE_COMMAND}
      -DPLOTS_BUILD_DIR=${PROJECT_BINARY_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/relocated-work
      -DGENERATOR=${CMAKE_GENERATOR}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_relocated_test.cmake)
  set_tests_properties("consumer: find_package(plots), components, and the tea plugin from the installed tree"
                       "consumer: a moved install tree runs plots-run, plots-bench and plots-demos"
                       PROPERTIES TIMEOUT 300)
endif()

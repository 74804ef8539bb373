# libFuzzer harnesses for every parser and for parse-then-learn, built when
# PLOTS_FUZZ is ON with clang (tests/fuzzing/run.sh does both). The library
# itself is compiled with -fsanitize=fuzzer-no-link (the top-level
# CMakeLists.txt) so libFuzzer sees its coverage; each harness links
# libFuzzer's main.
set(plots_fuzzers demo_fuzzer continuous_demo_fuzzer craft_recipes_fuzzer craft_task_fuzzer plan_file_fuzzer
    parameter_spec_fuzzer
    learn_fuzzer)
foreach(fuzzer IN LISTS plots_fuzzers)
  add_executable(${fuzzer} ${fuzzer}.cpp)
  target_include_directories(${fuzzer} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${fuzzer} PRIVATE plots::plots plots::continuous)
  target_compile_options(${fuzzer} PRIVATE -fsanitize=fuzzer)
  target_link_options(${fuzzer} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(plots_fuzzers DEPENDS ${plots_fuzzers})

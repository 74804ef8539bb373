# Small plugin libraries for the plugin loader's tests (tests/core/plugin_test.cpp,
# tests/apps/plots_run_plugin_test.cpp): a good one, one for each way a
# plugin can be refused, one whose environments misbehave in ways the tools
# must name (tests/apps/plots_tools_robustness_test.cpp), and one whose
# environments crash, abort, hang or are not deterministic, for the tests of
# isolation (tests/core/benchmark/isolation_test.cpp). Built as MODULE
# libraries, as users build theirs.
set(plots_test_plugins good_plugin wrong_abi_plugin duplicate_plugin throwing_plugin not_a_plugin broken_plugin
    misbehaving_plugin crashing_plugin)
foreach(plugin IN LISTS plots_test_plugins)
  add_library(${plugin} MODULE ${plugin}.cpp)
  plots_warnings(${plugin})
  target_link_libraries(${plugin} PRIVATE plots::plots)
endforeach()
target_include_directories(crashing_plugin PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
set(PLOTS_TEST_PLUGINS ${plots_test_plugins} PARENT_SCOPE)

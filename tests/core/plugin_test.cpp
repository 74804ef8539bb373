// The plugin loader: a plugin's entries join the registry; a missing file, a
// library that is not a plugin, the wrong ABI, a name already taken and a
// failing register function are input errors naming the plugin, and leave
// the registry as it was.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>

#include "plots/plugin.h"
#include "support/test_support.h"

using namespace plots;
using Catch::Contains;
using plots::testing::test_plugin;

namespace {

std::size_t entry_count(const Registry& registry) {
  return registry.environment_names().size() + registry.agent_names().size();
}

// Sets an environment variable for one scope.
class ScopedVariable {
 public:
  ScopedVariable(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    setenv(name, value.c_str(), 1);
  }
  ~ScopedVariable() {
    if (old_) {
      setenv(name_, old_->c_str(), 1);
    } else {
      unsetenv(name_);
    }
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

}  // namespace

TEST_CASE("A plugin adds its environments and agents to the registry") {
  Registry registry = Registry::builtin();
  const PluginContext context = load_plugin(registry, test_plugin("good_plugin"));
  CHECK_THAT(context.path, Contains("libgood_plugin.so"));
  CHECK(context.directory == std::string(PLOTS_TEST_PLUGIN_DIR));
  CHECK(registry.environment_kind("plugin-counter") == std::optional<std::string>(Registry::kDiscrete));
  CHECK_THAT(registry.environment("plugin-counter").description, Contains(context.path));
  CHECK(registry.agent_kind("plugin-bps"));

  // Its entries work like built-in ones: its recorded demo is learned by its agent.
  const EnvironmentChoice counter = registry.choose_environment("plugin-counter");
  CHECK(counter.demo_origin == DemoOrigin::recorded);
  const Demonstration demo = counter.demo();
  EpisodeRunner runner(counter.make, demo);
  auto agent = registry.choose_agent("plugin-bps").make();
  const LearnResult result = runner.learn(*agent, "plugin-bps");
  CHECK(result.learned());
  CHECK(result.plan == std::vector<Action>{1, 1, 0, 1});
  const ConformanceReport report = check_environment(counter.make, &demo);
  INFO(report.text());
  CHECK(report.passed());
}

TEST_CASE("A bare plugin name is looked for in PLOTS_PLUGIN_PATH") {
  {
    ScopedVariable path("PLOTS_PLUGIN_PATH", std::string("/nonexistent:") + PLOTS_TEST_PLUGIN_DIR);
    CHECK(find_plugin("good_plugin") == test_plugin("good_plugin"));
    CHECK_THROWS_WITH(find_plugin("nothing_here"), Contains("plugin 'nothing_here' not found in PLOTS_PLUGIN_PATH") &&
                                                      Contains("/nonexistent/libnothing_here.so"));
  }
  ScopedVariable unset("PLOTS_PLUGIN_PATH", "");
  CHECK_THROWS_WITH(find_plugin("good_plugin"), Contains("PLOTS_PLUGIN_PATH, which is not set"));
}

TEST_CASE("Plugins that cannot be loaded are input errors naming the path, and change nothing") {
  Registry registry = Registry::builtin();
  const std::size_t before = entry_count(registry);
  auto error_of = [&](const std::string& path) {
    try {
      load_plugin(registry, path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };

  CHECK_THAT(error_of("/nonexistent/libtea.so"), Contains("plugin '/nonexistent/libtea.so': no such file"));
  const std::string text_file = testing::scratch_path("not_a_library.so");
  std::ofstream(text_file) << "this is not a shared library\n";
  CHECK_THAT(error_of(text_file), Contains("plugin '" + text_file + "': cannot load it"));
  CHECK_THAT(error_of(PLOTS_TEST_PLUGIN_DIR), Contains("not a regular file"));
  CHECK_THAT(error_of(test_plugin("not_a_plugin")), Contains(test_plugin("not_a_plugin")) &&
                                                        Contains("not a plots plugin") && Contains("PLOTS_PLUGIN"));
  CHECK_THAT(error_of(test_plugin("wrong_abi_plugin")),
             Contains("built for plugin ABI version " + std::to_string(PLOTS_PLUGIN_ABI_VERSION + 1000)) &&
                 Contains("rebuild it"));
  CHECK_THAT(error_of(test_plugin("duplicate_plugin")),
             Contains(test_plugin("duplicate_plugin")) && Contains("agent 'bps' is registered twice"));
  CHECK_THAT(error_of(test_plugin("throwing_plugin")), Contains("missing.json: cannot open file for reading"));

  // Entries a failing plugin added before it failed are not kept.
  CHECK(entry_count(registry) == before);
  CHECK(!registry.agent_kind("duplicate-plugin-agent"));
  CHECK(!registry.agent_kind("throwing-plugin-agent"));

  // Loading the same plugin twice is a clash too.
  load_plugin(registry, test_plugin("good_plugin"));
  CHECK_THAT(error_of(test_plugin("good_plugin")), Contains("'plugin-counter' is registered twice"));
}

TEST_CASE("a plugin environment's null factory is reported naming the plugin and the entry") {
  Registry registry;
  const PluginContext context = load_plugin(registry, test_plugin("misbehaving_plugin"));
  CHECK_THROWS_WITH(registry.environment("null-factory").make(),
                    "plugin '" + test_plugin("misbehaving_plugin") +
                        "': environment 'null-factory': the factory returned no environment (a null pointer)");
  // The runner meets it first, at construction.
  CHECK_THROWS_AS(EpisodeRunner(registry.environment("null-factory").make, registry.environment("null-factory").record_demo()),
                  EnvironmentContractError);
  // Entries added afterwards, outside the plugin, are not its.
  EnvironmentEntry later;
  later.name = "later";
  later.make = []() -> std::unique_ptr<Environment> { return nullptr; };
  registry.add(later);
  CHECK_THROWS_WITH(registry.environment("later").make(), "environment 'later': the factory returned no environment (a null pointer)");
  (void)context;
}

TEST_CASE("an environment whose step throws a non-standard exception is an environment error with its position") {
  Registry registry;
  load_plugin(registry, test_plugin("misbehaving_plugin"));
  const EnvironmentEntry& entry = registry.environment("throws-int");
  EpisodeRunner runner(entry.make, entry.record_demo());
  auto agent = Registry::builtin().agent("bps").make_default();
  CHECK_THROWS_WITH(runner.learn(*agent, "bps"),
                    Contains("episode 1, step 0") && Contains("step() threw an exception that is not a std::exception"));
}

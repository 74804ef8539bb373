// Helpers shared by the test suites: learning a demo in one call, running a
// command-line tool and capturing its output and exit code.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>

#include "plots/plots.h"
#include "plots/testing.h"

namespace plots::testing {

// Learns `demo` in `environment` with a fresh agent of a registered agent
// spec, NAME or NAME(key=value,...).
inline LearnResult learn_with(const EnvironmentFactory& environment, const Demonstration& demo,
                              const std::string& agent_spec, std::uint64_t seed, std::uint64_t max_episodes = 100000) {
  RunnerOptions options;
  options.seed = seed;
  options.max_episodes = max_episodes;
  EpisodeRunner runner(environment, demo, options);
  const AgentChoice agent = Registry::builtin().choose_agent(agent_spec);
  auto made = agent.make();
  return runner.learn(*made, agent.name);
}

// Learns the committed demo of a registered environment.
inline LearnResult learn_registered(const std::string& environment_name, const std::string& agent_name,
                                    std::uint64_t seed, std::uint64_t max_episodes = 100000) {
  const Registry& registry = Registry::builtin();
  return learn_with(registry.environment(environment_name).make, registry.default_demo(environment_name), agent_name,
                    seed, max_episodes);
}

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs a shell command line, capturing both streams.
inline CommandResult run_command(const std::string& command_line) {
  CommandResult result;
  FILE* pipe = popen((command_line + " 2>&1").c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer{};
  std::size_t read = 0;
  while ((read = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), read);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

// One of the plugin libraries built in tests/plugins/.
inline std::string test_plugin(const std::string& name) {
  return std::string(PLOTS_TEST_PLUGIN_DIR) + "/lib" + name + ".so";
}

// A path under the tests' scratch directory.
inline std::string scratch_path(const std::string& name) { return std::string(PLOTS_TEST_TMP_DIR) + "/" + name; }

}  // namespace plots::testing

// Parse-then-learn: a demonstration the loader accepts is learned by a
// registered discrete agent with a small budget. Learning may end learned
// or not (budget, no plan), or refuse a demo that does not fit its
// environment (InputError); it must never crash, and a built-in
// environment must never be reported as breaking its contract.
#include "fuzz_support.h"
#include "plots/episode_runner.h"
#include "plots/registry.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // The first byte picks the agent and the seed; the rest is the demo.
  static const char* const kAgents[] = {"bps", "sketch", "nosketch", "rmax", "ucb"};
  const std::uint8_t choice = data[0];
  plots::fuzzing::expect_accepted_or_refused([&] {
    plots::Demonstration demo = plots::parse_demonstration(plots::fuzzing::text_of(data + 1, size - 1), "fuzz.json");
    // Plain names only: a spec with parameters could ask for a chain of a
    // billion steps, which is a valid request, not a finding.
    if (demo.environment.find('(') != std::string::npos || demo.horizon() > 200) return;
    const plots::Registry& registry = plots::Registry::builtin();
    const plots::EnvironmentChoice environment = registry.choose_environment(demo.environment);
    const std::string agent_name = kAgents[choice % (sizeof kAgents / sizeof *kAgents)];
    const plots::AgentChoice agent = registry.choose_agent(agent_name);
    plots::RunnerOptions options;
    options.seed = choice / 8;
    options.max_episodes = 200;
    plots::EpisodeRunner runner(environment.make, std::move(demo), options);
    auto learner = agent.make();
    runner.learn(*learner, agent.name);
  });
  return 0;
}

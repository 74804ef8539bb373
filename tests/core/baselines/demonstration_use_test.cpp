// Task::demonstration hands every agent the demonstrated observations, but
// only an imitation learner (gail) may learn from them: the plan-search
// agents and the other baselines are defined by what they learn from the
// runner's verdicts. Each registered agent runs once with the task as the
// runner gives it and once with the demonstration taken out; it must either
// refuse the second with an InputError (it needs them) or behave exactly the
// same, episode for episode.
#include <catch2/catch.hpp>

#include "plots/domains/synthetic_chain.h"
#include "support/test_support.h"

using namespace plots;

namespace {

// Forwards everything to `inner`, but starts it without the demonstrated
// observations.
class WithoutDemonstration final : public plots::testing::ForwardingAgent {
 public:
  using ForwardingAgent::ForwardingAgent;
  void start(const Task& task) override {
    Task stripped = task;
    stripped.demonstration.clear();
    inner().start(stripped);
  }
};

}  // namespace

TEST_CASE("Only agents that refuse to run without them read the demonstrated observations") {
  // A sketched, aliased chain, so that every agent (sketch and oracle need a
  // sketch and an alignment) runs, and backtracking happens.
  ChainSpec spec;
  spec.sketch = {"b1", "b2", "b1", "b3", "b1"};
  spec.alias_every = 4;
  spec.seed = 5;
  const Demonstration demo = SyntheticChain(spec).record("chain-test");
  const EnvironmentFactory make = [spec] { return std::make_unique<SyntheticChain>(spec); };
  RunnerOptions options;
  options.seed = 9;
  options.max_episodes = 400;

  const Registry& registry = Registry::builtin();
  int refused = 0;
  for (const std::string& name : registry.agent_names()) {
    INFO("agent " << name);
    EpisodeRunner runner(make, demo, options);
    auto as_given = registry.agent(name).make_default();
    const LearnResult with = runner.learn(*as_given, name);
    WithoutDemonstration without_agent(registry.agent(name).make_default());
    try {
      const LearnResult without = runner.learn(without_agent, name);
      CHECK(without.episodes == with.episodes);
      CHECK(without.plan == with.plan);
      CHECK(without.matched_per_episode == with.matched_per_episode);
      CHECK(without.agent_stats == with.agent_stats);
    } catch (const InputError& error) {
      CHECK_THAT(error.what(), Catch::Contains("demonstrated observations"));
      ++refused;
    }
  }
  CHECK(refused == 1);  // gail
}

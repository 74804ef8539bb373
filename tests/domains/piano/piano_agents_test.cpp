// Every registered agent but UCB+ learns the Piano demo, and its plan
// replays.
#include <catch2/catch.hpp>

#include "plots/domains/piano.h"
#include "support/test_support.h"

using namespace plots;

TEST_CASE("Piano: every registered agent learns the demo within its budget and the plan replays") {
  // BPS needed 312 +- 37 episodes over 100 seeds (at most 385, docs/piano.md);
  // the structure-exploiting agents only reorder its choices. A budget of
  // 2000 is over 40 standard deviations above BPS's mean.
  const std::uint64_t budget = 2000;
  const Demonstration demo = Registry::builtin().default_demo("piano");
  for (const std::string& agent : Registry::builtin().agent_names()) {
    // UCB+ is myopic: in this aliased domain it does not learn within 30,000
    // episodes (0 of 100 seeds, docs/results.md; the paper reports 30,000+
    // too). RMax+ plans through its model once its state key is the action
    // history and learns in 1244 +- 36 episodes, well inside the budget.
    if (agent == "ucb") continue;
    if (Registry::builtin().agent(agent).policy_gradient) continue;  // thousands of episodes; tests/core/baselines
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      INFO("agent " << agent << ", seed " << seed);
      const LearnResult result = testing::learn_registered("piano", agent, seed, budget);
      REQUIRE(result.learned());
      PianoEnvironment environment;
      CHECK(rollout(environment, result.plan) == demo.observations);
    }
  }
}

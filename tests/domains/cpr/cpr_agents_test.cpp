// Every registered agent learns the CPR demo, and its plan replays.
#include <catch2/catch.hpp>

#include "plots/domains/cpr.h"
#include "support/test_support.h"

using namespace plots;

TEST_CASE("CPR: every registered agent learns the demo within its budget and the plan replays") {
  // Each demonstrated step is reproduced by exactly one action and the
  // observation is the whole state, never repeated (cpr_test.cpp), so an
  // agent that tries every action at most once per state needs at most
  // 1 + H(k-1) = 1 + 197 * 22 = 4335 episodes: the tabular baselines keyed
  // by observation never meet a contradiction here. Twice that leaves room
  // for agents that spend extra episodes on their own model; none should
  // need more.
  const std::uint64_t budget = 2 * (1 + 197 * 22);
  const Demonstration demo = Registry::builtin().default_demo("cpr");
  for (const std::string& agent : Registry::builtin().agent_names()) {
    if (Registry::builtin().agent(agent).family == AgentFamily::policy_gradient) continue;  // no such bound; tests/core/baselines
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      INFO("agent " << agent << ", seed " << seed);
      const LearnResult result = testing::learn_registered("cpr", agent, seed, budget);
      REQUIRE(result.learned());
      CprEnvironment environment;
      CHECK(rollout(environment, result.plan) == demo.observations);
      if (result.agent_stats.count("contradictions")) CHECK(result.agent_stats.at("contradictions") == 0);
    }
  }
}

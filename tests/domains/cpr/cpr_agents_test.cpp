// Every registered agent but the policy-gradient ones learns the CPR demo
// within a budget derived from the domain, and its plan replays.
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
  testing::LearningTarget target;
  target.environment = "cpr";
  target.families = {AgentFamily::plan_search, AgentFamily::model_based, AgentFamily::other};  // policy gradient: tests/core/baselines
  target.budget = 2 * (1 + 197 * 22);
  for (const testing::LearningVerdict& verdict : testing::learns_within(target)) {
    INFO(verdict.describe());
    CHECK(verdict.passed);
    const AgentStats& stats = verdict.result.agent_stats;
    if (stats.count("contradictions")) CHECK(stats.at("contradictions") == 0);
  }
}

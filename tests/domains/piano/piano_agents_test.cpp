// Every plan-search agent learns the Piano demo and its plan replays; the
// tabular baselines, whose tables are keyed by what they hear or by the
// action history, do not learn it and end cleanly.
#include <catch2/catch.hpp>

#include <optional>

#include "plots/baselines/tabular.h"
#include "plots/domains/piano.h"
#include "support/test_support.h"

using namespace plots;

namespace {

// A registered agent's refinement policy if it is one of the tabular
// baselines, nothing if it is not.
std::optional<KeyRefinement> tabular_refinement(const std::string& agent) {
  const auto made = Registry::builtin().agent(agent).make_default();
  if (const auto* tabular = dynamic_cast<const TabularAgent*>(made.get())) return tabular->refinement();
  return std::nullopt;
}

}  // namespace

TEST_CASE("Piano: every plan-search agent learns the demo within its budget and the plan replays") {
  // BPS needs 531 episodes on average, sd 157 (piano_test.cpp derives
  // both from the hand's tree); the structure-exploiting agents only reorder
  // its choices. A budget of 5000 is over 25 standard deviations above
  // BPS's mean.
  testing::LearningTarget target;
  target.environment = "piano";
  target.families = {AgentFamily::plan_search};  // the tabular baselines: the next test
  target.budget = 5000;
  for (const testing::LearningVerdict& verdict : testing::learns_within(target)) {
    INFO(verdict.describe());
    CHECK(verdict.passed);
  }
}

TEST_CASE("Piano: the tabular baselines do not learn it, and end 'not learned within budget'") {
  // The paper's RMax+ and UCB+ (30,000+ in its Table 1) key their tables by
  // the note heard. Silence comes before the first note and after every
  // rest move, so their table holds that a move after silence is rewarded
  // and they keep choosing one where the demonstration wants a note: the
  // first outcome of a state and action is never revised, contradictions
  // are only counted, and the key never changes. Our rmax-history refines
  // its key to the action history, where the table is exact, but then has
  // to explore the tree of reproducing prefixes (16,128 whole plans, far
  // more prefixes) with every action of every state tried before it trusts
  // one. None of them may claim that no plan exists.
  const std::uint64_t budget = 2000;
  int tabular_agents = 0;
  for (const std::string& agent : Registry::builtin().agent_names()) {
    const std::optional<KeyRefinement> refinement = tabular_refinement(agent);
    if (!refinement) continue;
    ++tabular_agents;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      INFO("agent " << agent << ", seed " << seed);
      const LearnResult result = testing::learn_registered("piano", agent, seed, budget);
      CHECK(result.outcome == Outcome::budget_exhausted);
      CHECK(result.episodes == budget);
      if (*refinement == KeyRefinement::on_contradiction) {
        CHECK(result.agent_stats.at("state_key_level") == 2);
      } else {
        CHECK(result.agent_stats.at("contradictions") > 0);
        CHECK(result.agent_stats.at("state_key_level") == 0);
        CHECK(result.agent_stats.at("state_key_refinements") == 0);
      }
    }
  }
  CHECK(tabular_agents == 3);  // rmax, ucb, rmax-history
}

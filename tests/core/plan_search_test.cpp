// Backtracking Procedure Search: completeness, backtracking, budgets and the
// paper's expected cost on a Markov chain.
#include <catch2/catch.hpp>

#include <cmath>

#include "plots/domains/synthetic_chain.h"
#include "support/test_support.h"

using namespace plots;
using plots::testing::learn_with;

namespace {

EnvironmentFactory chain_factory(const ChainSpec& spec) {
  return [spec] { return std::make_unique<SyntheticChain>(spec); };
}

Demonstration chain_demo(const ChainSpec& spec) { return SyntheticChain(spec).record("chain"); }

}  // namespace

TEST_CASE("BPS needs 1 + H(k-1)/2 episodes on average on a Markov chain") {
  // At each step the correct action sits at a uniformly random position of
  // the order in which the k actions are tried, so the failures before it
  // are uniform on {0..k-1}: mean (k-1)/2, variance (k^2-1)/12. Summed over
  // H steps, plus the final successful episode, the mean is 1 + H(k-1)/2 =
  // 121 and the standard deviation sqrt(H (k^2-1)/12) = 10.95, so the mean
  // over 200 seeds has a standard error of 0.77: the 5% tolerance (6.05) is
  // about 8 standard errors wide and a biased search falls outside it.
  ChainSpec spec;
  spec.num_actions = 5;
  spec.horizon = 60;
  const Demonstration demo = chain_demo(spec);
  const double expected = 1.0 + 60.0 * (5 - 1) / 2.0;

  double total = 0.0;
  const int seeds = 200;
  for (int seed = 1; seed <= seeds; ++seed) {
    const LearnResult result = learn_with(chain_factory(spec), demo, "bps", static_cast<std::uint64_t>(seed));
    REQUIRE(result.learned());
    REQUIRE(result.plan == SyntheticChain(spec).expert_plan());  // the only plan in a chain
    REQUIRE(result.backtracks == 0);                             // Markov: nothing to undo
    total += static_cast<double>(result.episodes);
  }
  const double mean = total / seeds;
  CHECK(std::abs(mean - expected) <= 0.05 * expected);
}

TEST_CASE("BPS never tries a failed action twice at the same prefix") {
  // With k actions and H steps it can need at most 1 + H(k-1) episodes.
  ChainSpec spec;
  spec.num_actions = 4;
  spec.horizon = 25;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const LearnResult result = learn_with(chain_factory(spec), chain_demo(spec), "bps", seed);
    REQUIRE(result.learned());
    CHECK(result.episodes <= 1 + 25 * 3);
  }
}

TEST_CASE("BPS backtracks out of aliased dead ends and still learns") {
  ChainSpec spec;
  spec.horizon = 40;
  spec.alias_every = 5;
  spec.alias_depth = 3;
  const Demonstration demo = chain_demo(spec);
  long long backtracks = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const LearnResult result = learn_with(chain_factory(spec), demo, "bps", seed);
    REQUIRE(result.learned());
    backtracks += result.backtracks;
  }
  // Each of the 7 aliased steps offers the decoy before the correct action
  // with probability 1/2, so over 20 seeds the chance of no backtrack at all
  // is 2^-140.
  CHECK(backtracks > 0);
}

TEST_CASE("An episode budget stops learning with the longest matched prefix") {
  ChainSpec spec;
  spec.horizon = 60;
  const Demonstration demo = chain_demo(spec);
  const LearnResult result = learn_with(chain_factory(spec), demo, "bps", 3, /*max_episodes=*/20);
  CHECK(result.outcome == Outcome::budget_exhausted);
  CHECK(result.episodes == 20);
  REQUIRE(!result.plan.empty());
  CHECK(result.plan.size() < 60);
  const std::vector<Action> expert = SyntheticChain(spec).expert_plan();
  CHECK(std::equal(result.plan.begin(), result.plan.end(), expert.begin()));
}

namespace {

// Two actions; the observation is the step count, except that the
// demonstration asks for an observation that no action produces at step 2.
class Unreachable final : public Environment {
 public:
  int num_actions() const override { return 2; }
  std::string action_name(Action a) const override { return a == 0 ? "left" : "right"; }
  std::size_t observation_size() const override { return 1; }
  Observation reset() override {
    t_ = 0;
    return {0};
  }

 protected:
  Observation apply(Action) override { return {++t_}; }

 private:
  int t_ = 0;
};

}  // namespace

TEST_CASE("An exhausted search reports that no plan exists instead of looping") {
  Demonstration demo;
  demo.environment = "unreachable";
  demo.observations = {{0}, {1}, {99}, {3}};
  EpisodeRunner runner([] { return std::make_unique<Unreachable>(); }, demo);
  PlanSearchAgent agent;
  const LearnResult result = runner.learn(agent, "bps");
  CHECK(result.outcome == Outcome::no_plan_exists);
  // Step 0: one of the two actions matches at once or after one failure;
  // either way both depth-0 choices are explored and each leads to 2 failing
  // episodes at depth 1, so exactly 4 episodes are spent, and each depth-1
  // dead end is backtracked out of once.
  CHECK(result.episodes == 4);
  CHECK(result.backtracks == 2);
  CHECK(result.plan.size() == 1);
}

TEST_CASE("A replayed prefix that stops matching is reported as a non-deterministic environment") {
  Task task;
  task.num_actions = 2;
  task.horizon = 3;
  PlanSearchAgent agent;
  agent.start(task);
  Rng rng = make_rng(1, kAgentStream);
  REQUIRE(agent.begin_episode());
  const Action first = agent.propose(0, {0}, rng);
  agent.observe(0, first, {1}, true);
  REQUIRE(agent.plan() == std::vector<Action>{first});
  REQUIRE(agent.begin_episode());
  CHECK(agent.propose(0, {0}, rng) == first);  // the matched prefix is replayed
  CHECK_THROWS_AS(agent.observe(0, first, {2}, false), EnvironmentContractError);
}

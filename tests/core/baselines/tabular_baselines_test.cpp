// RMax+ and UCB+ against what theory says they must do. In a deterministic
// domain their only randomness is the order in which a state's untried
// actions are tried (and, for UCB+, ties among actions that matched); every
// bound below is derived in the comment above it, and the one statistical
// check states its tolerance.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <set>
#include <vector>

#include "plots/baselines/tabular.h"
#include "plots/domains/synthetic_chain.h"
#include "plots/rng.h"
#include "support/test_support.h"

using namespace plots;

namespace {

LearnResult learn_tabular(TabularRule rule, StateKey first_key, const EnvironmentFactory& make_environment,
                          const Demonstration& demo, std::uint64_t seed, std::uint64_t max_episodes = 100000,
                          KeyRefinement refinement = KeyRefinement::none) {
  RunnerOptions options;
  options.seed = seed;
  options.max_episodes = max_episodes;
  EpisodeRunner runner(make_environment, demo, options);
  TabularAgent agent(rule, first_key, refinement);
  return runner.learn(agent, rule == TabularRule::rmax ? "rmax" : "ucb");
}

const char* name_of(TabularRule rule) { return rule == TabularRule::rmax ? "rmax" : "ucb"; }

// Matches on the first episode's first step whatever the action, fails
// everywhere else: the same actions from reset give different outcomes.
class FlakyEnvironment final : public Environment {
 public:
  int num_actions() const override { return 2; }
  std::string action_name(Action action) const override { return "a" + std::to_string(action); }
  std::size_t observation_size() const override { return 1; }
  Observation reset() override {
    ++resets_;
    step_ = 0;
    return {0};
  }

 protected:
  Observation apply(Action) override { return {resets_ == 1 && step_++ == 0 ? 0 : 1}; }

 private:
  int resets_ = 0;
  int step_ = 0;
};

}  // namespace

// The theory on a Markov chain of H steps, k actions, one matching action
// per step. At every state an untried action goes first (RMax+: its
// optimistic value H - t is the most possible and ties go to it; UCB+: its
// bound is infinite), so the actions of a state are tried in a uniformly
// random order and each wrong one ends an episode. A state whose wrong
// actions were all tried costs k - 1 episodes: 1 + H(k-1) in all (the
// paper's Island, H = 67, k = 5: 269, reported 265). The exception is the
// last episode: past the last state t* whose first-tried action was wrong,
// every state is new and its first try matches, so the run goes through
// without trying the rest. With c = the position of the matching action in
// state t*'s order (uniform on 2..k) and L = H - 1 - t* (P(L >= l) = k^-l),
// the episodes saved are S = (k-1) L + (k - c), so
//   E[S] = (k-1) sum_{l=1..H} k^-l + (1 - k^-H) (k-2)/2  (= k/2 for large H),
//   Var[S] = (k-1)^2 Var[L] + ((k-1)^2 - 1)/12.
TEST_CASE("On a Markov chain every failing episode tries a new action and at most 1 + H(k-1) are needed") {
  // Exact for every run: no failure is repeated, so the tables end with the
  // episodes - 1 failures plus one matching action for each of the H
  // states.
  for (TabularRule rule : {TabularRule::rmax, TabularRule::ucb}) {
    for (StateKey key : {StateKey::observation, StateKey::step, StateKey::action_history}) {
      for (auto [k, horizon] : {std::pair<int, std::size_t>{5, 60}, {2, 13}, {7, 25}}) {
        ChainSpec spec;
        spec.num_actions = k;
        spec.horizon = horizon;
        spec.seed = 11;
        const Demonstration demo = SyntheticChain(spec).record("chain");
        const EnvironmentFactory make = [spec] { return std::make_unique<SyntheticChain>(spec); };
        for (std::uint64_t seed : {1, 2, 3}) {
          INFO(name_of(rule) << " key " << describe(key) << " k " << k << " H " << horizon << " seed " << seed);
          const LearnResult result = learn_tabular(rule, key, make, demo, seed);
          const std::uint64_t kk = static_cast<std::uint64_t>(k);
          CHECK(result.learned());
          CHECK(result.episodes <= 1 + horizon * (kk - 1));
          CHECK(result.agent_stats.at("known_state_actions") == static_cast<long long>(result.episodes - 1 + horizon));
          CHECK(result.agent_stats.at("state_key_refinements") == 0);
        }
      }
    }
  }
}

TEST_CASE("On a Markov chain the mean episode count is 1 + H(k-1) - E[S]") {
  // k = 5, H = 60: E[S] = 4 * 0.25 + 1.5 = 2.5 and Var[S] = 16 * 0.3125 +
  // 1.25 = 6.25 (sd 2.5), so over 300 independent seeds the mean is
  // 241 - 2.5 = 238.5 with standard error 2.5 / sqrt(300) = 0.144; we allow
  // 4 standard errors. UCB+ makes the same choices as RMax+ here (one
  // matching action per state leaves nothing to plan), seed for seed.
  ChainSpec spec;  // k = 5, H = 60
  const Demonstration demo = SyntheticChain(spec).record("chain");
  const EnvironmentFactory make = [spec] { return std::make_unique<SyntheticChain>(spec); };
  const int seeds = 300;
  double total = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const LearnResult rmax = learn_tabular(TabularRule::rmax, StateKey::observation, make, demo, seed);
    const LearnResult ucb = learn_tabular(TabularRule::ucb, StateKey::observation, make, demo, seed);
    REQUIRE(rmax.learned());
    CHECK(ucb.episodes == rmax.episodes);
    total += static_cast<double>(rmax.episodes);
  }
  const double standard_error = 2.5 / std::sqrt(static_cast<double>(seeds));
  CHECK(total / seeds == Approx(238.5).margin(4 * standard_error));
}

TEST_CASE("The registered rmax, ucb and rmax-history learn the synthetic chain within 1 + H(k-1) episodes") {
  // A Markov chain never contradicts an observation-keyed table, so the
  // refining rmax-history makes exactly rmax's choices, seed for seed.
  for (const char* agent : {"rmax", "ucb", "rmax-history"}) {
    INFO(agent);
    const LearnResult result = testing::learn_registered("chain", agent, 7);
    CHECK(result.learned());
    CHECK(result.episodes <= 1 + 60 * 4);
    CHECK(result.agent_stats.at("state_key_level") == static_cast<long long>(StateKey::observation));
    CHECK(result.agent_stats.at("contradictions") == 0);
  }
  CHECK(testing::learn_registered("chain", "rmax-history", 7).matched_per_episode ==
        testing::learn_registered("chain", "rmax", 7).matched_per_episode);
}

TEST_CASE("Where the observation is not a state, the paper's baselines keep their key and run out of budget") {
  // chain-aliased: at steps 9, 19, 29, 39, 49 a decoy gives the same
  // observation as the correct action but dooms the run 3 steps later. An
  // observation-keyed table that first saw a state from a doomed run holds
  // that every action fails there and never revises it, so the agent only
  // gets through by choosing at random among actions it believes fail (and
  // between decoy and correct action, which look alike): in 300 episodes it
  // does not learn. It plays the whole budget (no "no plan exists": its
  // table proves nothing) and counts the outcomes that disagreed.
  for (TabularRule rule : {TabularRule::rmax, TabularRule::ucb}) {
    for (std::uint64_t seed : {1, 2, 3}) {
      INFO(name_of(rule) << " seed " << seed);
      const Registry& registry = Registry::builtin();
      const LearnResult result = learn_tabular(rule, StateKey::observation, registry.environment("chain-aliased").make,
                                               registry.default_demo("chain-aliased"), seed, 300);
      CHECK(result.outcome == Outcome::budget_exhausted);
      CHECK(result.episodes == 300);
      CHECK(result.agent_stats.at("contradictions") > 0);
      CHECK(result.agent_stats.at("state_key_level") == static_cast<long long>(StateKey::observation));
      CHECK(result.agent_stats.at("state_key_refinements") == 0);
    }
  }
}

TEST_CASE("Where the observation is not a state, the refining baselines change key and still learn") {
  // chain-aliased, as above: the observation (and the step) alias different
  // hidden states. Only the action history separates them.
  //
  // Under the action history the tables form a tree (one state per matched
  // prefix), and RMax+ never repeats a failure: it enters a state only if
  // its value promises the most still obtainable, which a known dead end
  // does not, and a coarse-key table that claims no plan exists is refined
  // before another episode. So its tables end with episodes - 1 failures
  // plus one matched action per state but the root. The prefixes that match
  // are the correct path's (60 states, 4 failures each, 3 at an aliased
  // step where the decoy matches: 235) and each decoy's doomed branch (2
  // states of 4 failures and the doomed one's 5: 13, 65 for the 5 decoys),
  // so at most 1 + 235 + 65 = 301 episodes. UCB+ may repeat failures (it
  // picks at random among actions that matched, doomed or not), so for it
  // we ask only that it learns.
  const Registry& registry = Registry::builtin();
  for (std::uint64_t seed : {1, 2, 3, 4, 5}) {
    const LearnResult rmax = testing::learn_registered("chain-aliased", "rmax-history", seed);
    INFO("seed " << seed);
    CHECK(rmax.learned());
    CHECK(rmax.episodes <= 301);
    CHECK(rmax.agent_stats.at("known_state_actions") ==
          static_cast<long long>(rmax.episodes - 1) + rmax.agent_stats.at("model_states") - 1);
    CHECK(rmax.agent_stats.at("state_key_level") == static_cast<long long>(StateKey::action_history));
    CHECK(rmax.agent_stats.at("state_key_refinements") == 2);

    const LearnResult ucb =
        learn_tabular(TabularRule::ucb, StateKey::observation, registry.environment("chain-aliased").make,
                      registry.default_demo("chain-aliased"), seed, 100000, KeyRefinement::on_contradiction);
    CHECK(ucb.learned());
    CHECK(ucb.agent_stats.at("state_key_level") == static_cast<long long>(StateKey::action_history));
  }
}

TEST_CASE("Only an exact key proves that no plan exists") {
  // The chain never shows observation 1 twice in a row: at step 0 one of
  // the 5 actions matches (4 failing episodes), at step 1 all 5 fail (5
  // more). Under the observation key that only shows the key might be
  // wrong; under the action history it is a proof, so after 9 episodes a
  // refining agent gives up. The paper's agents never refine, so they play
  // on by their table until the budget is spent.
  ChainSpec spec;
  const EnvironmentFactory make = [spec] { return std::make_unique<SyntheticChain>(spec); };
  Demonstration impossible;
  impossible.environment = "chain";
  impossible.observations = {{0}, {1}, {1}};
  for (TabularRule rule : {TabularRule::rmax, TabularRule::ucb}) {
    INFO(name_of(rule));
    const LearnResult refining =
        learn_tabular(rule, StateKey::observation, make, impossible, 3, 100000, KeyRefinement::on_contradiction);
    CHECK(refining.outcome == Outcome::no_plan_exists);
    CHECK(refining.episodes == 9);
    CHECK(refining.agent_stats.at("state_key_level") == static_cast<long long>(StateKey::action_history));

    const LearnResult exact = learn_tabular(rule, StateKey::action_history, make, impossible, 3);
    CHECK(exact.outcome == Outcome::no_plan_exists);
    CHECK(exact.episodes == 9);

    const LearnResult paper = learn_tabular(rule, StateKey::observation, make, impossible, 3, 50);
    CHECK(paper.outcome == Outcome::budget_exhausted);
    CHECK(paper.episodes == 50);
  }
}

TEST_CASE("A non-deterministic environment is caught where the key is exact, not learned around") {
  // Episode 1 matches at step 0 and fails at step 1; episode 2 tries the
  // other action at step 0 and fails; episode 3 trusts the action that
  // matched, which now fails: under the action history that can only be the
  // environment's fault, and a refining agent gets there. The paper's
  // observation-keyed agent cannot tell non-determinism from aliasing, but
  // its first episode (a at step 0 back to observation {0}, then b failing
  // there) leaves its table no choice at step 0, so in episode 2 it asks the
  // runner to repeat that step (Agent::repeated_steps); this environment
  // has no snapshots, so the runner replays it from reset and sees the
  // outcome change.
  Demonstration demo;
  demo.environment = "flaky";
  demo.observations = {{0}, {0}, {0}};
  const EnvironmentFactory make = [] { return std::make_unique<FlakyEnvironment>(); };
  for (TabularRule rule : {TabularRule::rmax, TabularRule::ucb}) {
    INFO(name_of(rule));
    CHECK_THROWS_AS(learn_tabular(rule, StateKey::action_history, make, demo, 1), EnvironmentContractError);
    CHECK_THROWS_AS(
        learn_tabular(rule, StateKey::observation, make, demo, 1, 100000, KeyRefinement::on_contradiction),
        EnvironmentContractError);
    try {
      learn_tabular(rule, StateKey::observation, make, demo, 1, 20);
      FAIL("the paper's agent learned around a non-deterministic environment");
    } catch (const EnvironmentFailure& e) {
      CHECK_THAT(e.what(), Catch::Contains("episode 2") && Catch::Contains("not deterministic"));
      CHECK(e.partial().episodes == 2);
    }
  }
}

TEST_CASE("The baselines' results depend only on the seed") {
  for (const char* agent : {"rmax", "ucb", "rmax-history"}) {
    const LearnResult first = testing::learn_registered("chain-aliased", agent, 42);
    const LearnResult again = testing::learn_registered("chain-aliased", agent, 42);
    CHECK(first.episodes == again.episodes);
    CHECK(first.steps == again.steps);
    CHECK(first.matched_per_episode == again.matched_per_episode);
    CHECK(first.plan == again.plan);
  }
}

TEST_CASE("In every registered Markov environment no failure is repeated") {
  // The chain's argument on the real domains, for the paper's agents. Where
  // the observation is a state and the demonstration never asks for two
  // different things after the same observation (Island, Gem, CPR), the
  // table never meets a contradiction and each failing episode tries a new
  // (state, action) pair that leaves the trajectory: so episodes <= 1 + F,
  // F = the number of such pairs over the trajectory's distinct states; and
  // the tables hold those episodes - 1 failures plus, for each of the D
  // distinct states, at least one and at most all M of its matching
  // actions. We count F, M and D by probing the environment along the
  // learned plan (tests may step environments; agents may not). Where the
  // observation is not a state (Piano, chain-aliased) the agent does not
  // learn within the budget and the argument does not apply; that is
  // reported.
  const Registry& registry = Registry::builtin();
  for (const std::string& name : registry.environment_names()) {
    const Demonstration demo = registry.default_demo(name);
    const EnvironmentFactory& make = registry.environment(name).make;
    for (TabularRule rule : {TabularRule::rmax, TabularRule::ucb}) {
      const LearnResult result = learn_tabular(rule, StateKey::observation, make, demo, 1, 10000);
      const auto key = static_cast<StateKey>(result.agent_stats.at("state_key_level"));
      REQUIRE(key == StateKey::observation);
      if (!result.learned()) {
        WARN(name << " " << name_of(rule) << ": " << describe(result.outcome) << " after " << result.episodes
                  << " episodes; not asserted");
        continue;
      }
      CHECK(result.agent_stats.at("contradictions") == 0);
      std::set<Observation> seen;
      long long failing = 0, matching = 0, distinct = 0;
      for (std::size_t t = 0; t < demo.horizon(); ++t) {
        if (!seen.insert(demo.observations[t]).second) continue;
        ++distinct;
        auto environment = make();
        for (Action a = 0; a < environment->num_actions(); ++a) {
          environment->reset();
          for (std::size_t s = 0; s < t; ++s) environment->step(result.plan[s]);
          if (environment->step(a) == demo.observations[t + 1]) {
            ++matching;
          } else {
            ++failing;
          }
        }
      }
      INFO(name << " " << name_of(rule) << " (" << describe(key) << " key): " << result.episodes
                << " episodes, F = " << failing << ", M = " << matching << ", D = " << distinct);
      const long long failures = static_cast<long long>(result.episodes) - 1;
      const long long known = result.agent_stats.at("known_state_actions");
      CHECK(failures <= failing);
      CHECK(known - failures >= distinct);
      CHECK(known - failures <= matching);
    }
  }
}

TEST_CASE("CounterRng: discard(n) lands where n draws do, and its draws look uniform") {
  // The tabular baselines owe their stream one draw per repeated step and
  // skip them with discard(); a skip that landed elsewhere would change
  // which actions they try.
  for (std::uint64_t skip : {0ull, 1ull, 7ull, 1000ull, 123457ull}) {
    CounterRng drawn(42), skipped(42);
    for (std::uint64_t i = 0; i < skip; ++i) drawn();
    skipped.discard(skip);
    for (int i = 0; i < 5; ++i) REQUIRE(drawn() == skipped());
  }
  // uniform_index over 5 from it: 50000 draws, each count's sd is
  // sqrt(50000 * 0.2 * 0.8) = 89; 5 sd either side.
  CounterRng rng(7);
  std::vector<int> counts(5, 0);
  for (int i = 0; i < 50000; ++i) ++counts[uniform_index(rng, 5)];
  for (int c : counts) CHECK(std::abs(c - 10000) < 5 * 89);
  // Different keys, different streams.
  CounterRng a(1), b(2);
  CHECK(a() != b());
}

// The policy-gradient baselines (gail, pg, modular) through the
// EpisodeRunner: they learn small chains within stated budgets, a seed fixes
// every episode whatever the thread, and they refuse what they cannot use.
#include <catch2/catch.hpp>

#include <algorithm>
#include <thread>

#include "plots/baselines/modular.h"
#include "plots/baselines/policy_gradient.h"
#include "plots/domains/synthetic_chain.h"
#include "plots/registry.h"
#include "support/test_support.h"

using namespace plots;

namespace {

// A synthetic chain of `horizon` steps and 5 actions, registered under no
// name: the agents use their generic defaults on it.
struct SmallChain {
  ChainSpec spec;
  Demonstration demo;
  EnvironmentFactory make;
};

SmallChain small_chain(ChainSpec spec) {
  SmallChain chain{spec, SyntheticChain(spec).record("test-chain"), [spec] { return std::make_unique<SyntheticChain>(spec); }};
  return chain;
}

SmallChain chain_of(std::size_t horizon) {
  ChainSpec spec;
  spec.horizon = horizon;
  spec.seed = 3;
  return small_chain(spec);
}

// Four sketch elements over two labels, subtasks of 2 or 3 actions.
SmallChain sketched_chain() {
  ChainSpec spec;
  spec.sketch = {"b1", "b2", "b1", "b2"};
  spec.min_subtask_length = 2;
  spec.max_subtask_length = 3;
  spec.seed = 3;
  return small_chain(spec);
}

LearnResult learn(const SmallChain& chain, const std::string& agent, std::uint64_t seed, std::uint64_t budget) {
  return testing::learn_with(chain.make, chain.demo, agent, seed, budget);
}

}  // namespace

TEST_CASE("pg and gail learn the H = 5 chain within 1000 episodes on every seed") {
  // Over seeds 1..40 of such a chain they needed at most 423 (pg) and 475
  // (gail) episodes. A uniformly random policy reproduces the 5 steps with
  // probability 5^-5 = 1/3125 per episode, so it succeeds within 1000
  // episodes with probability 1 - (1 - 1/3125)^1000 = 0.27 per seed, and on
  // all 8 seeds with probability 3e-5: a learner that does not learn fails.
  const SmallChain chain = chain_of(5);
  for (const char* agent : {"pg", "gail"}) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      INFO(agent << " seed " << seed);
      const LearnResult result = learn(chain, agent, seed, 1000);
      CHECK(result.learned());
      CHECK(result.agent_stats.at("updates") >= 1);
    }
  }
}

TEST_CASE("gail's absorbing state: the discriminator's learning, not the early ending, makes it learn") {
  // The H = 8 chain, budget 1500 episodes, over seeds 1..40:
  //   gail(absorbing_state=1)                       learned 40 of 40 (at most 1,376 episodes)
  //   the same with a frozen discriminator          learned  3 of 40
  //   gail with a frozen discriminator              learned 40 of 40 (at most 1,253)
  // With the runner's early ending alone, a positive reward per step pays
  // for staying on the demonstration, so gail learns with a discriminator
  // that learns nothing. With the absorbing state every episode is worth H
  // steps of discriminator reward, and a short one is worth less only where
  // the discriminator has learned that the absorbing state is the policy's.
  // So an absorbing treatment that dropped the absorbing steps' reward, or
  // never showed them to the discriminator, fails one of the checks below.
  // A uniformly random policy reproduces the 8 steps with probability
  // 5^-8 per episode, 0.004 within 1500 episodes.
  const SmallChain chain = chain_of(8);
  const std::string frozen = "discriminator_learning_rate=0.0000001";
  int absorbing_learned = 0, frozen_absorbing_learned = 0, frozen_learned = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    absorbing_learned += learn(chain, "gail(absorbing_state=1)", seed, 1500).learned();
    frozen_absorbing_learned += learn(chain, "gail(absorbing_state=1," + frozen + ")", seed, 1500).learned();
    frozen_learned += learn(chain, "gail(" + frozen + ")", seed, 1500).learned();
  }
  CHECK(absorbing_learned == 8);
  CHECK(frozen_absorbing_learned <= 2);
  CHECK(frozen_learned == 8);
}

TEST_CASE("gail's absorbing state pads an early-ended episode to the horizon for the discriminator") {
  // Every policy pair the discriminator judges is one step of a fixed-H
  // episode: the decisions' own pairs plus the absorbing steps after an
  // early end. Seen through the counters: after an update, every episode
  // of the batch stood for H pairs, so the discriminator's loss was taken
  // over batch_episodes * H pairs; without the padding it is the decisions.
  const SmallChain chain = chain_of(8);
  RunnerOptions options;
  options.seed = 1;
  options.max_episodes = 8;
  EpisodeRunner runner(chain.make, chain.demo, options);
  PolicyGradientAgent agent(PolicyReward::discriminator, {{"absorbing_state", 1}, {"batch_episodes", 8}});
  const LearnResult result = runner.learn(agent, "gail");
  CHECK(result.episodes == 8);
  CHECK(agent.stats().at("absorbing_pairs") + static_cast<long long>(result.steps) == 8 * 8);
  PolicyGradientAgent plain(PolicyReward::discriminator, {{"batch_episodes", 8}});
  EpisodeRunner again(chain.make, chain.demo, options);
  again.learn(plain, "gail");
  CHECK(plain.stats().count("absorbing_pairs") == 0);
}

TEST_CASE("modular learns a four-element sketch chain within its budget on every seed") {
  const SmallChain chain = sketched_chain();
  const std::size_t horizon = chain.demo.horizon();
  REQUIRE(horizon >= 8);
  // Over seeds 1..20 it needed at most 1158 episodes. Random play
  // reproduces H >= 8 steps with probability 5^-8 per episode:
  // 1 - (1 - 5^-8)^3000 = 0.008 per seed within the budget.
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    INFO("seed " << seed);
    const LearnResult result = learn(chain, "modular", seed, 3000);
    CHECK(result.learned());
    CHECK(result.agent_stats.at("modules") == 2);
  }
}

TEST_CASE("A modular module stops only after acting and never as the last element") {
  // With the stop's bias at +100 a module stops whenever it may, so in an
  // episode of n steps the sketch advances min(n - 1, L - 1) times; at -100
  // it never stops. Each episode ends at its first mismatch (or the end).
  const SmallChain chain = sketched_chain();
  const long long elements = static_cast<long long>(chain.demo.sketch()->size());
  for (double bias : {100.0, -100.0}) {
    RunnerOptions options;
    options.seed = 2;
    options.max_episodes = 30;
    EpisodeRunner runner(chain.make, chain.demo, options);
    ModularAgent agent({{"stop_bias", bias}, {"batch_episodes", 1000}});  // no update: the bias stays
    const LearnResult result = runner.learn(agent, "modular");
    long long expected = 0;
    for (std::uint32_t matched : result.matched_per_episode) {
      const long long steps = std::min<long long>(matched + 1, static_cast<long long>(chain.demo.horizon()));
      if (bias > 0) expected += std::min(steps - 1, elements - 1);
    }
    INFO("stop bias " << bias);
    CHECK(result.agent_stats.at("stops") == expected);
  }
}

TEST_CASE("The same seed gives the same episodes, and running in parallel threads changes nothing") {
  const SmallChain plain = chain_of(8);
  const SmallChain sketched = sketched_chain();
  for (const char* agent : {"pg", "gail", "modular"}) {
    const SmallChain& chain = std::string(agent) == "modular" ? sketched : plain;
    INFO(agent);
    const LearnResult first = learn(chain, agent, 11, 300);
    const LearnResult again = learn(chain, agent, 11, 300);
    CHECK(again.episodes == first.episodes);
    CHECK(again.steps == first.steps);
    CHECK(again.matched_per_episode == first.matched_per_episode);
    CHECK(again.agent_stats == first.agent_stats);
    const LearnResult other_seed = learn(chain, agent, 12, 300);
    CHECK(other_seed.matched_per_episode != first.matched_per_episode);

    LearnResult in_thread_a, in_thread_b;
    std::thread a([&] { in_thread_a = learn(chain, agent, 11, 300); });
    std::thread b([&] { in_thread_b = learn(chain, agent, 12, 300); });
    a.join();
    b.join();
    CHECK(in_thread_a.matched_per_episode == first.matched_per_episode);
    CHECK(in_thread_b.matched_per_episode == other_seed.matched_per_episode);
    CHECK(in_thread_a.agent_stats == first.agent_stats);
  }
}

TEST_CASE("modular needs a sketch, gail the demonstrated observations, and both say so") {
  const SmallChain chain = chain_of(5);
  try {
    learn(chain, "modular", 1, 10);
    FAIL("modular ran without a sketch");
  } catch (const InputError& error) {
    CHECK_THAT(error.what(), Catch::Contains("needs the demonstration's sketch") && Catch::Contains("test-chain"));
  }
  PolicyGradientAgent gail(PolicyReward::discriminator);
  Task task;
  task.num_actions = 5;
  task.horizon = 5;
  task.demo_source = "demo.json";
  CHECK_THROWS_WITH(gail.start(task), Catch::Contains("demonstrated observations") && Catch::Contains("demo.json"));
  PolicyGradientAgent pg(PolicyReward::demonstration_match);
  CHECK_NOTHROW(pg.start(task));  // pg learns from the runner's verdicts alone
}

TEST_CASE("Hyperparameters are set by name over the per-domain defaults, and bad ones are refused at once") {
  // Gem's defaults (the sweep's choice) set gail's learning_rate and width
  // over the generic ones; the named values go over those.
  const PolicyGradientParameters generic;
  const PolicyGradientParameters gem = PolicyGradientParameters::for_environment(PolicyReward::discriminator, "gem");
  REQUIRE(gem.width != generic.width);
  REQUIRE(gem.learning_rate != generic.learning_rate);
  PolicyGradientAgent agent(PolicyReward::discriminator, {{"learning_rate", 0.02}, {"entropy_bonus", 0.05}});
  Task task;
  task.num_actions = 5;
  task.horizon = 1;
  task.environment = "gem";
  task.demonstration = {{0}, {1}};  // gail refuses to start without the demonstrated observations
  agent.start(task);
  CHECK(agent.parameters().learning_rate == 0.02);
  CHECK(agent.parameters().entropy_bonus == 0.05);
  CHECK(agent.parameters().width == gem.width);                        // the domain's default where not named
  CHECK(agent.parameters().batch_episodes == generic.batch_episodes);  // the generic one where the domain sets none
  // Another domain's defaults do not leak into a later start.
  task.environment = "cpr";
  agent.start(task);
  CHECK(agent.parameters().width == generic.width);

  CHECK_THROWS_WITH(PolicyGradientAgent(PolicyReward::discriminator, {{"learning_rat", 0.1}}),
                    Catch::Contains("agent 'gail'") && Catch::Contains("no hyperparameter 'learning_rat'") &&
                        Catch::Contains("learning_rate"));
  CHECK_THROWS_WITH(PolicyGradientAgent(PolicyReward::demonstration_match, {{"batch_episodes", 2.5}}),
                    Catch::Contains("'batch_episodes' needs a whole number"));
  CHECK_THROWS_WITH(PolicyGradientAgent(PolicyReward::demonstration_match, {{"discount", 1.5}}),
                    Catch::Contains("'discount' = 1.5 is outside [0, 1]"));
  CHECK_THROWS_WITH(ModularAgent({{"step_input", 2}}), Catch::Contains("agent 'modular'") && Catch::Contains("step_input"));
  CHECK_THROWS_AS(ModularAgent({{"discriminator_width", 8}}), InputError);  // a gail-only field

  // Every field of the structs is in its table, with a description.
  const auto& table = PolicyGradientParameters::table();
  PolicyGradientParameters parameters;
  for (const auto& entry : table.entries()) {
    INFO(entry.name);
    CHECK(!entry.description.empty());
    const double value = entry.minimum <= 1 && 1 <= entry.maximum ? 1.0 : entry.minimum;
    table.set(parameters, entry.name, value, "test");
    CHECK(table.get(parameters, entry) == value);
  }
  CHECK(table.entries().size() == 18);
  CHECK(ModularParameters::table().entries().size() == 14);
}

TEST_CASE("A registry spec sets hyperparameters by name, the table still checks their range") {
  const Registry& registry = Registry::builtin();
  const AgentChoice choice = registry.choose_agent("pg(learning_rate=0.02,batch_episodes=3,step_input=false)");
  const auto agent = choice.make();
  Task task;
  task.num_actions = 5;
  task.horizon = 5;
  task.environment = "cpr";
  agent->start(task);
  const auto& parameters = dynamic_cast<const PolicyGradientAgent&>(*agent).parameters();
  CHECK(parameters.learning_rate == 0.02);
  CHECK(parameters.batch_episodes == 3);
  CHECK(!parameters.step_input);
  // Not given: the domain's default.
  CHECK(parameters.entropy_bonus ==
        PolicyGradientParameters::for_environment(PolicyReward::demonstration_match, "cpr").entropy_bonus);
  CHECK_THROWS_WITH(registry.choose_agent("gail(learning_rat=0.1)"), Catch::Contains("learning_rate"));
  CHECK_THROWS_WITH(registry.choose_agent("gail(discount=1.5)").make(),
                    Catch::Contains("agent 'gail'") && Catch::Contains("'discount' = 1.5 is outside [0, 1]"));
  // Every field of the table is a registry parameter, and the entries say
  // what the agents are.
  for (const char* name : {"pg", "gail", "modular"}) {
    const AgentEntry& entry = registry.agent(name);
    CHECK(entry.family == AgentFamily::policy_gradient);
    CHECK(!entry.benchmarked_by_default);
  }
  CHECK(registry.agent("pg").parameters.size() == PolicyGradientParameters::table().entries().size());
  CHECK(registry.agent("modular").parameters.size() == ModularParameters::table().entries().size());
  CHECK(registry.agent("modular").needs.sketch);
  CHECK(registry.agent("gail").table1_column == 7);
}

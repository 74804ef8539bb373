// PLOTS-Auto's own parts: the transition memory (exact facts, Markov
// predictions, aliasing detection), the arbitration's evidence counters, and
// the agent on a procedure built so that the memory misleads it.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "plots/agents/auto.h"
#include "plots/domains/synthetic_chain.h"
#include "support/test_support.h"

using namespace plots;
using Prediction = TransitionMemory::Prediction;

namespace {

const Observation kStart{0}, kNext{1}, kElsewhere{7}, kOther{8};

}  // namespace

TEST_CASE("The memory predicts from the simulator's answers: a match, a rejection, the demonstrated observation") {
  TransitionMemory memory;
  memory.see(0, kStart);
  CHECK(memory.predict(0, 0) == Prediction::unknown);
  memory.record(0, 2, kElsewhere, /*matched=*/false);
  // Action 2 from kStart gave kElsewhere, which is not the demo's step-1
  // observation: it fails again (on a Markov procedure).
  CHECK(memory.predict(0, 2) == Prediction::fails);
  memory.record(0, 1, kNext, /*matched=*/true);
  CHECK(memory.predict(0, 1) == Prediction::matches);
  CHECK(memory.known_to_match(0, {false, false, false}) == Action{1});
  CHECK_FALSE(memory.known_to_match(0, {false, true, false}).has_value());

  // A later step that sees kStart again: the demonstrator chose 1 here
  // before, so that is the earlier choice; whether it matches depends on the
  // demo's next observation there, which is not known yet.
  memory.see(5, kStart);
  CHECK(memory.earlier_choice(5, {}) == Action{1});
  CHECK(memory.predict(5, 1) == Prediction::unknown);
  memory.record(5, 0, kNext, /*matched=*/false);  // kNext is not the demo's at step 6
  CHECK(memory.predict(5, 1) == Prediction::fails);  // 1 leads to kNext too
  CHECK_FALSE(memory.earlier_choice(5, {}).has_value());
  CHECK(memory.pairs() == 3);
  CHECK(memory.aliased_pairs() == 0);
}

TEST_CASE("The memory detects a pair that gives two next observations and stops predicting from it") {
  TransitionMemory memory;
  memory.see(0, kStart);
  memory.record(0, 1, kNext, true);
  memory.see(1, kNext);
  memory.record(1, 0, kElsewhere, false);
  CHECK(memory.predict(1, 0) == Prediction::fails);
  // The same observation at the same step, reached another way (a hidden
  // state differs): action 0 now gives a different observation.
  memory.see(1, kNext);
  memory.record(1, 0, kOther, false);
  CHECK(memory.aliased_pairs() == 1);
  CHECK(memory.predict(1, 0) == Prediction::unknown);
  memory.record(1, 0, kElsewhere, false);  // a third answer counts the pair once
  CHECK(memory.aliased_pairs() == 1);
}

TEST_CASE("Source hit rates are Beta(1, 1) posterior means") {
  SuggestionSource source;
  CHECK(source.hit_rate() == Approx(0.5));
  source.suggested = 8;
  source.matched = 2;
  CHECK(source.hit_rate() == Approx(0.3));
}

TEST_CASE("On an aliased chain the memory misleads, detects it, and the agent still learns") {
  // A decoy action at a step gives the same observation as the correct one
  // but dooms the run `alias_depth` steps later, where every action falls off
  // the chain. The memory then holds "from this observation, the correct
  // action falls off", which is wrong once the search has backtracked and
  // taken the correct action: a "will fail" prediction that matches, and a
  // pair seen giving two observations.
  long long aliased = 0;
  long long wrong_fail_predictions = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    ChainSpec spec;
    spec.seed = seed;
    spec.horizon = 30;
    spec.num_actions = 3;
    spec.alias_every = 4;
    spec.alias_depth = 2;
    const Demonstration demo = SyntheticChain(spec).record("chain");
    PlotsAutoAgent agent;
    RunnerOptions options;
    options.seed = seed;
    EpisodeRunner runner([spec] { return std::make_unique<SyntheticChain>(spec); }, demo, options);
    const LearnResult result = runner.learn(agent, "auto");
    INFO("seed " << seed);
    REQUIRE(result.learned());
    CHECK(result.plan == SyntheticChain(spec).expert_plan());
    const AgentStats stats = agent.stats();
    aliased += stats.at("memory_aliased_pairs");
    wrong_fail_predictions += stats.at("memory_fail_predictions") - stats.at("memory_fail_predictions_right");
    // The source counters are consistent: no source is right more often
    // than it was judged.
    for (std::size_t s = 0; s < PlotsAuto::kSources; ++s) {
      CHECK(agent.strategy().source(s).matched <= agent.strategy().source(s).suggested);
    }
  }
  CHECK(aliased > 0);
  CHECK(wrong_fail_predictions > 0);
}

TEST_CASE("The auto agent refuses a malformed alignment naming the demo, and accepts a demo without a sketch") {
  ChainSpec spec;
  spec.sketch = {"A", "B", "A"};
  Demonstration demo = SyntheticChain(spec).record("chain-sketch");
  demo.structure.alignment = std::vector<std::size_t>{0, 2};  // one entry short of the sketch
  const EnvironmentFactory factory = [spec] { return std::make_unique<SyntheticChain>(spec); };
  CHECK_THROWS_AS(plots::testing::learn_with(factory, demo, "auto", 1), InputError);
  demo.structure.sketch.reset();
  demo.structure.alignment.reset();
  CHECK(plots::testing::learn_with(factory, demo, "auto", 1).learned());
}

TEST_CASE("The sources parameter switches source groups off, and a bad name is an input error naming it") {
  CHECK(PlotsAuto::parse_groups("all", "test") == PlotsAuto::kAllGroups);
  CHECK(PlotsAuto::parse_groups("memory.sketch", "test") == (PlotsAuto::memory_group | PlotsAuto::sketch_group));
  CHECK_THROWS_WITH(PlotsAuto::parse_groups("sketch.oracle", "agent 'auto'"), Catch::Contains("'oracle'"));
  CHECK_THROWS_AS(PlotsAuto::parse_groups("sketch..memory", "test"), InputError);
  CHECK_THROWS_AS(PlotsAuto::parse_groups("", "test"), InputError);

  // A sketched, aliased chain with an alignment: every source has something
  // to say, but with only the repeats on, no other source may suggest.
  ChainSpec spec;
  spec.seed = 5;
  spec.sketch = {"A", "B", "A", "C", "A", "B"};
  spec.alias_every = 4;
  const Demonstration demo = SyntheticChain(spec).record("chain-sketch");
  REQUIRE(demo.structure.alignment.has_value());
  auto run = [&](unsigned groups) {
    PlotsAutoAgent agent(0, groups);
    RunnerOptions options;
    options.seed = 2;
    EpisodeRunner runner([spec] { return std::make_unique<SyntheticChain>(spec); }, demo, options);
    REQUIRE(runner.learn(agent, "auto").learned());
    return agent.stats();
  };
  const AgentStats all = run(PlotsAuto::kAllGroups);
  const AgentStats repeats_only = run(PlotsAuto::repeats_group);
  CHECK(all.at("suggestions_alignment") > 0);
  CHECK(all.at("suggestions_from_assignment") > 0);
  for (const char* off : {"alignment", "from_assignment", "optimistic", "transition", "revisit"}) {
    INFO("source " << off);
    CHECK(repeats_only.at(std::string("suggestions_") + off) == 0);
  }
  CHECK(repeats_only.at("suggestions_repeats") > 0);
}

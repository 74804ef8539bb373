// The shipped Craft tasks: Island has the paper's numbers and repeats its
// subtasks action for action, Gem has the original sketch, the expert plans
// reproduce the committed demos, and BPS learns both.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <set>

#include "craft_test_support.h"
#include "support/test_support.h"

using namespace plots;
using namespace plots::testing;

namespace {

CraftTask shipped_task(const std::string& name) { return load_craft_task(data_path("craft/tasks/" + name + ".json")); }

}  // namespace

TEST_CASE("Craft: the expert plans reproduce the committed demos") {
  for (const std::string name : {"island", "gem"}) {
    SECTION(name) {
      const CraftTask task = shipped_task(name);
      const Demonstration recorded = record_craft_demonstration(task);
      CHECK(demonstration_to_json(recorded) == read_text_file(data_path("demos/" + name + ".json")));
      CHECK(recorded.environment == name);
      // The registry's entry records the same demo and builds the same world.
      const EnvironmentEntry& entry = Registry::builtin().environment(name);
      CHECK(demonstration_to_json(entry.record_demo()) == demonstration_to_json(recorded));
      CHECK(entry.make()->reset() == recorded.observations[0]);
    }
  }
}

TEST_CASE("Craft: every expert step changes the observation") {
  // A step that changes nothing could be reproduced by several actions; with
  // none, exactly one action matches each demonstrated step, which is what
  // makes BPS's episode count 1 + sum of uniform{0..4} failures below.
  for (const std::string name : {"island", "gem"}) {
    SECTION(name) {
      const CraftTask task = shipped_task(name);
      CraftWorld world(std::make_shared<const CraftTask>(task));
      const std::vector<Observation> observations = rollout(world, task.expert_plan());
      for (std::size_t t = 0; t + 1 < observations.size(); ++t) {
        INFO("step " << t);
        CHECK(observations[t] != observations[t + 1]);
      }
    }
  }
}

TEST_CASE("Craft: island has the paper's numbers, H = 67, L = 16, 9 distinct subtasks") {
  const Demonstration demo = Registry::builtin().default_demo("island");
  CHECK(demo.horizon() == 67);
  REQUIRE(demo.sketch());
  CHECK(demo.sketch()->size() == 16);
  const std::set<std::string> distinct(demo.sketch()->begin(), demo.sketch()->end());
  CHECK(distinct.size() == 9);
  REQUIRE(demo.alignment());
  CHECK(demo.alignment()->size() == 16);
}

TEST_CASE("Craft: island's repeated subtasks repeat with identical actions") {
  const CraftTask task = shipped_task("island");
  std::map<std::string, std::set<std::vector<Action>>> action_sequences;
  std::map<std::string, int> occurrences;
  for (const ExpertBlock& block : task.expert) {
    action_sequences[block.label].insert(block.actions);
    ++occurrences[block.label];
  }
  for (const auto& [label, sequences] : action_sequences) {
    INFO(label);
    CHECK(sequences.size() == 1);
  }
  CHECK(occurrences["get_wood"] == 4);
  CHECK(occurrences["make0"] == 4);
  CHECK(occurrences["get_gold"] == 2);
  // The gold is what the procedure ends with, carried by the raft's sailor.
  CraftWorld world(std::make_shared<const CraftTask>(task));
  rollout(world, task.expert_plan());
  CHECK(holding(world, "gold") == 2);
  CHECK(holding(world, "raft") == 1);
}

TEST_CASE("Craft: gem has the original get[gem] sketch and no repeated subtask") {
  const Demonstration demo = Registry::builtin().default_demo("gem");
  REQUIRE(demo.sketch());
  CHECK(*demo.sketch() == std::vector<std::string>{"get_wood", "make1", "get_iron", "make0", "get_gem"});
  CHECK(demo.horizon() == 21);
  const CraftTask task = shipped_task("gem");
  CraftWorld world(std::make_shared<const CraftTask>(task));
  rollout(world, task.expert_plan());
  CHECK(holding(world, "gem") == 1);
  CHECK(holding(world, "axe") == 1);
}

TEST_CASE("Craft: BPS learns island and gem, and the plan replays the demo") {
  for (const std::string name : {"island", "gem"}) {
    SECTION(name) {
      const Registry& registry = Registry::builtin();
      const Demonstration demo = registry.default_demo(name);
      const std::size_t horizon = demo.horizon();
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        const LearnResult result = learn_registered(name, "bps", seed);
        REQUIRE(result.learned());
        CHECK(result.plan.size() == horizon);
        // Fully observed and deterministic: a matched observation is the
        // demonstrated state, so BPS never reaches a dead end; each step
        // costs at most k - 1 = 4 failed episodes.
        CHECK(result.backtracks == 0);
        CHECK(result.episodes >= 1);
        CHECK(result.episodes <= 1 + 4 * horizon);
        auto world = registry.environment(name).make();
        CHECK(rollout(*world, result.plan) == demo.observations);
      }
    }
  }
}

TEST_CASE("Craft: BPS's mean episode count matches 1 + H(k-1)/2") {
  // With exactly one matching action per step (see "every expert step changes
  // the observation") and no backtracking, the episodes are 1 + the sum of H
  // independent failure counts, each uniform on {0..4}: mean 2, variance 2.
  // Over n seeds the mean has standard deviation sqrt(2H / n); 4 of them is
  // a tolerance a correct implementation misses with probability < 1e-4.
  constexpr int kSeeds = 30;
  for (const std::string name : {"island", "gem"}) {
    SECTION(name) {
      const double horizon = static_cast<double>(Registry::builtin().default_demo(name).horizon());
      double total = 0.0;
      for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) total += static_cast<double>(learn_registered(name, "bps", seed).episodes);
      const double mean = total / kSeeds;
      const double expected = 1.0 + 2.0 * horizon;
      const double tolerance = 4.0 * std::sqrt(2.0 * horizon / kSeeds);
      INFO("mean " << mean << ", expected " << expected << " +- " << tolerance);
      CHECK(std::abs(mean - expected) <= tolerance);
    }
  }
}

// The COBYLA agents on the arm demo: both learn it and the plan replays
// within tolerance; cobyla-sketch seeds from the earlier instance of a
// subtask and needs the alignment; back-ups and the budget bound a search.
#include <catch2/catch.hpp>

#include <map>

#include "plots/continuous/continuous.h"
#include "support/test_support.h"

using namespace plots;
using Catch::Contains;

namespace {

// Replays `plan` on a fresh arm and returns the largest distance to the demo.
double largest_replay_distance(const ContinuousDemonstration& demo, const std::vector<ContinuousAction>& plan,
                               const std::vector<ContinuousObservation>& reported) {
  ArmEnvironment fresh;
  const auto replayed = continuous_rollout(fresh, plan);
  REQUIRE(replayed.size() == demo.observations.size());
  double largest = 0.0;
  for (std::size_t t = 0; t < replayed.size(); ++t) {
    CHECK(replayed[t] == reported[t]);
    largest = std::max(largest, (replayed[t] - demo.observations[t]).norm());
  }
  return largest;
}

}  // namespace

TEST_CASE("cobyla and cobyla-sketch learn the arm demo, the plan replays within tolerance at every step") {
  const ContinuousSection& registry = continuous_section(builtin_with_continuous());
  const ContinuousDemonstration demo = registry.default_demo("arm");
  std::map<std::string, std::uint64_t> episodes;
  for (const char* const agent_name : {"cobyla", "cobyla-sketch"}) {
    const std::string name = agent_name;
    RunnerOptions options;
    options.seed = 1;
    ContinuousEpisodeRunner runner(registry.environment("arm").make, demo, options);
    auto agent = registry.agent(name).make_default();
    const ContinuousLearnResult result = runner.learn(*agent, name);
    INFO(name << ": " << describe(result.outcome) << " after " << result.episodes << " episodes");
    REQUIRE(result.learned());
    REQUIRE(result.plan.size() == demo.horizon());
    CHECK(largest_replay_distance(demo, result.plan, result.observations) <= demo.tolerance);
    for (double distance : result.distances) CHECK(distance <= demo.tolerance);
    // Every episode was one objective evaluation of one step's search.
    std::uint64_t per_step_total = 0;
    for (std::uint64_t count : result.episodes_per_step) per_step_total += count;
    CHECK(per_step_total == result.episodes);
    CHECK(result.agent_stats.at("evaluations") == static_cast<long long>(result.episodes));
    CHECK(result.agent_stats.at("searches") >= static_cast<long long>(demo.horizon()));
    episodes[name] = result.episodes;

    // Same seed, same result: all randomness came from the runner's seed.
    ContinuousEpisodeRunner again(registry.environment("arm").make, demo, options);
    auto twin = registry.agent(name).make_default();
    CHECK(again.learn(*twin, name).episodes == result.episodes);
  }
  // The 16 steps of the second and third strokes have an earlier instance.
  // With random starts COBYLA spends about 12 episodes on each (measured over
  // 20 seeds: 202 +- 20 episodes on those steps); seeded from the first
  // stroke it matches about half of them on the first evaluation, and on the
  // 18 other steps the two agents do the same kind of search (230 +- 20).
  // The saving (about 150 episodes) is more than five run-to-run standard
  // deviations (under 30), so one seed must show it.
  CHECK(episodes["cobyla-sketch"] < episodes["cobyla"]);
}

TEST_CASE("cobyla-sketch seeds from the earlier instance of the aligned label") {
  const ContinuousDemonstration demo = continuous_section(builtin_with_continuous()).default_demo("arm");
  CobylaOptions options;
  options.seed_from_sketch = true;
  CobylaAgent agent(options);
  ContinuousEpisodeRunner runner([] { return std::make_unique<ArmEnvironment>(); }, demo);
  const ContinuousLearnResult result = runner.learn(agent, "cobyla-sketch");
  REQUIRE(result.learned());
  REQUIRE(result.backtracks == 0);
  // Without back-ups, exactly the 16 steps of strokes 2 and 3 have a hypothesis.
  CHECK(result.agent_stats.at("seeded_starts") == 16);
  CHECK(result.agent_stats.at("random_starts") == 18);
  CHECK(result.agent_stats.at("seeded_first_try") > 0);
}

TEST_CASE("cobyla-sketch needs a sketch with an alignment") {
  ContinuousDemonstration demo = record_arm_demonstration();
  demo.structure.alignment.reset();
  demo.source = "no-alignment.json";
  ContinuousEpisodeRunner runner([] { return std::make_unique<ArmEnvironment>(); }, demo);
  auto agent = continuous_section(builtin_with_continuous()).agent("cobyla-sketch").make_default();
  CHECK_THROWS_WITH(runner.learn(*agent, "cobyla-sketch"), Contains("no-alignment.json has a sketch but no alignment"));
}

TEST_CASE("A step that cannot be matched makes COBYLA back up a bounded number of times, then give up") {
  const ContinuousDemonstration demo = continuous_section(builtin_with_continuous()).default_demo("arm");
  // Two evaluations per step are too few for COBYLA in two dimensions (it
  // needs three just to build its first linear model), so nearly every step
  // fails and the agent must back up until its limit.
  CobylaOptions options;
  options.evaluations_per_step = 2;
  options.max_backups = 5;
  CobylaAgent agent(options);
  ContinuousEpisodeRunner runner([] { return std::make_unique<ArmEnvironment>(); }, demo);
  const ContinuousLearnResult result = runner.learn(agent, "cobyla");
  CHECK(result.outcome == Outcome::gave_up);
  CHECK(result.backtracks == 5);
  CHECK(result.agent_stats.at("gave_up") == 1);
  // Each search costs at most 2 episodes. A search either extends the plan
  // or fails; each failure but the last spends a back-up, and each back-up
  // undoes at most one extension, so there are at most (H + 5) + (5 + 1)
  // searches.
  CHECK(result.episodes <= 2 * (demo.horizon() + 5 + 5 + 1));
  CHECK(result.plan.size() < demo.horizon());
  CHECK(result.observations.size() == result.plan.size() + 1);
}

TEST_CASE("COBYLA stops at the runner's budget with the matched prefix") {
  const ContinuousDemonstration demo = continuous_section(builtin_with_continuous()).default_demo("arm");
  RunnerOptions options;
  options.max_episodes = 40;
  ContinuousEpisodeRunner runner([] { return std::make_unique<ArmEnvironment>(); }, demo, options);
  auto agent = continuous_section(builtin_with_continuous()).agent("cobyla").make_default();
  const ContinuousLearnResult result = runner.learn(*agent, "cobyla");
  CHECK(result.outcome == Outcome::budget_exhausted);
  CHECK(result.episodes == 40);
  CHECK(!result.plan.empty());
  CHECK(result.plan.size() < demo.horizon());
}

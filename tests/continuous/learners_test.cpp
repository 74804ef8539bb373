// The continuous runner's counting and verification, user environments that
// break the contract, and the COBYLA learners on the arm demo.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <map>

#include "plots/continuous/continuous.h"
#include "support/test_support.h"

using namespace plots;
using Catch::Contains;

namespace {

ContinuousAction scalar(double value) { return (ContinuousAction(1) << value).finished(); }

// A user's environment: a point on a line moved by its action in [-1, 1].
// Optionally misbehaving, to check the runner's and step()'s guards.
class LineWorld : public ContinuousEnvironment {
 public:
  enum class Fault { none, bad_bounds, nan_observation, wrong_dimension };
  explicit LineWorld(Fault fault = Fault::none) : fault_(fault) {}

  ActionBounds action_bounds() const override {
    if (fault_ == Fault::bad_bounds) return {scalar(1.0), scalar(-1.0)};  // lower > upper
    return {scalar(-1.0), scalar(1.0)};
  }
  std::size_t observation_dimension() const override { return 1; }
  ContinuousObservation reset() override {
    position_ = 0.0;
    return scalar(position_);
  }

 protected:
  ContinuousObservation apply(const ContinuousAction& action) override {
    position_ += action[0];
    if (fault_ == Fault::nan_observation && position_ > 0.5) return scalar(std::nan(""));
    if (fault_ == Fault::wrong_dimension) return ContinuousObservation::Zero(2);
    return scalar(position_);
  }

 private:
  Fault fault_;
  double position_ = 0.0;
};

ContinuousEnvironmentFactory line_factory(LineWorld::Fault fault = LineWorld::Fault::none) {
  return [fault] { return std::make_unique<LineWorld>(fault); };
}

ContinuousDemonstration line_demo(const std::vector<double>& moves, double tolerance = 0.01) {
  LineWorld expert;
  std::vector<ContinuousAction> plan;
  for (double move : moves) plan.push_back(scalar(move));
  return record_continuous_demonstration("line", expert, plan, tolerance, {});
}

// A learner that runs a fixed script of episodes through the oracle, and
// records what the oracle reported.
class ScriptedLearner : public ContinuousLearner {
 public:
  explicit ScriptedLearner(std::function<void(EpisodeOracle&)> script) : script_(std::move(script)) {}
  void start(const ContinuousTask& task) override { task_ = task; }
  void search(EpisodeOracle& oracle, Rng&) override { script_(oracle); }
  ContinuousTask task_;

 private:
  std::function<void(EpisodeOracle&)> script_;
};

std::vector<ContinuousAction> actions(const std::vector<double>& values) {
  std::vector<ContinuousAction> result;
  for (double value : values) result.push_back(scalar(value));
  return result;
}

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

TEST_CASE("The runner counts episodes and steps, stopping an episode at the first miss") {
  const ContinuousDemonstration demo = line_demo({0.5, 0.25, -0.5});
  std::vector<EpisodeReport> reports;
  ScriptedLearner learner([&](EpisodeOracle& oracle) {
    reports.push_back(oracle.run_episode(actions({0.5})));               // 1 step, matches
    reports.push_back(oracle.run_episode(actions({0.5, 0.9, -0.5})));    // misses at step 1: 2 steps
    reports.push_back(oracle.run_episode(actions({0.5, 0.25})));         // 2 steps, both match
    CHECK(oracle.episodes_used() == 3);
  });
  ContinuousEpisodeRunner runner(line_factory(), demo);
  const ContinuousLearnResult result = runner.learn(learner, "scripted");

  CHECK(learner.task_.horizon == 3);
  CHECK(learner.task_.tolerance == 0.01);
  CHECK(learner.task_.action_names == std::vector<std::string>{"u0"});
  CHECK(result.episodes == 3);
  CHECK(result.steps == 1 + 2 + 2);
  CHECK(result.episodes_per_step == std::vector<std::uint64_t>{1, 1, 1});
  CHECK(result.matched_per_episode == std::vector<std::uint32_t>{1, 1, 2});
  REQUIRE(reports.size() == 3);
  CHECK(reports[1].matched == 1);
  CHECK(reports[1].observations.size() == 2);  // the third action never ran
  CHECK(reports[1].distances[1] == Approx(0.65));
  CHECK(!reports[2].complete);
  // The learner returned without reproducing the demo: it gave up, and the
  // result holds the longest matched prefix with what it reached.
  CHECK(result.outcome == ContinuousOutcome::gave_up);
  CHECK(describe(result.outcome) == "not learned: the learner gave up");
  REQUIRE(result.plan.size() == 2);
  CHECK(result.observations.size() == 3);
  CHECK(result.observations[2][0] == 0.75);
}

TEST_CASE("A complete match is verified and closes the oracle") {
  const ContinuousDemonstration demo = line_demo({0.5, 0.25});
  bool closed = false;
  ScriptedLearner learner([&](EpisodeOracle& oracle) {
    const EpisodeReport report = oracle.run_episode(actions({0.5, 0.255}));  // within 0.01 at every step
    CHECK(report.complete);
    CHECK(oracle.episodes_remaining() == 0);
    try {
      oracle.run_episode(actions({0.5}));
    } catch (const NoEpisodesLeft&) {
      closed = true;
    }
  });
  ContinuousEpisodeRunner runner(line_factory(), demo);
  const ContinuousLearnResult result = runner.learn(learner, "scripted");
  CHECK(closed);
  CHECK(result.outcome == ContinuousOutcome::learned);
  CHECK(result.episodes == 1);
  CHECK(result.distances[1] == Approx(0.005));
  CHECK_THAT(to_json(result), Contains("\"outcome\": \"learned\"") && Contains("\"episodes_per_step\": [\n    0,\n    1"));
}

TEST_CASE("A learner that never stops is stopped by the episode budget") {
  const ContinuousDemonstration demo = line_demo({0.5, 0.25});
  ScriptedLearner endless([](EpisodeOracle& oracle) {
    for (;;) oracle.run_episode(actions({0.1}));  // ignores the budget; NoEpisodesLeft ends it
  });
  ContinuousRunnerOptions options;
  options.max_episodes = 7;
  ContinuousEpisodeRunner runner(line_factory(), demo, options);
  const ContinuousLearnResult result = runner.learn(endless, "endless");
  CHECK(result.outcome == ContinuousOutcome::budget_exhausted);
  CHECK(result.episodes == 7);
  CHECK(result.plan.empty());
}

TEST_CASE("A learner's out-of-bounds or malformed action is refused before it costs an episode") {
  const ContinuousDemonstration demo = line_demo({0.5, 0.25});
  std::uint64_t used = 99;
  ScriptedLearner wild([&](EpisodeOracle& oracle) {
    CHECK_THROWS_WITH(oracle.run_episode(actions({0.5, 1.5})),
                      Contains("learner 'wild', action 1: component 0 = 1.5 is outside its bounds [-1, 1]"));
    CHECK_THROWS_AS(oracle.run_episode(actions({std::numeric_limits<double>::quiet_NaN()})), ActionOutOfRange);
    CHECK_THROWS_AS(oracle.run_episode({ContinuousAction::Zero(2)}), ActionOutOfRange);
    CHECK_THROWS_WITH(oracle.run_episode({}), Contains("an episode holds 1 to 2"));
    CHECK_THROWS_AS(oracle.run_episode(actions({0.1, 0.1, 0.1})), Error);
    used = oracle.episodes_used();
  });
  ContinuousEpisodeRunner runner(line_factory(), demo);
  runner.learn(wild, "wild");
  CHECK(used == 0);
}

TEST_CASE("Out-of-bounds actions from a user's environment and plan are refused clearly") {
  // The user's expert plan leaves the bounds their environment declares.
  LineWorld expert;
  CHECK_THROWS_WITH(record_continuous_demonstration("line", expert, actions({0.5, -1.25}), 0.01, {}),
                    Contains("component 0 = -1.25 is outside its bounds [-1, 1]"));

  // The user's environment declares an empty box (lower > upper).
  const ContinuousDemonstration demo = line_demo({0.5});
  CHECK_THROWS_WITH(ContinuousEpisodeRunner(line_factory(LineWorld::Fault::bad_bounds), demo),
                    Contains("environment 'line': action bounds for component 0 are [1, -1]"));
  LineWorld bad_bounds(LineWorld::Fault::bad_bounds);
  bad_bounds.reset();
  CHECK_THROWS_AS(bad_bounds.step(scalar(0.0)), EnvironmentContractError);
}

TEST_CASE("A user environment returning NaN or the wrong dimension breaks the contract") {
  const ContinuousDemonstration demo = line_demo({0.5, 0.25});
  auto run_with = [&](LineWorld::Fault fault) {
    ScriptedLearner learner([](EpisodeOracle& oracle) { oracle.run_episode(actions({0.5, 0.25})); });
    ContinuousEpisodeRunner runner(line_factory(fault), demo);
    runner.learn(learner, "scripted");
  };
  CHECK_THROWS_WITH(run_with(LineWorld::Fault::nan_observation), Contains("non-finite observation"));
  CHECK_THROWS_WITH(run_with(LineWorld::Fault::wrong_dimension), Contains("observation of 2 values"));
}

TEST_CASE("A demonstration of the wrong dimension is refused by the runner") {
  ContinuousDemonstration demo = line_demo({0.5, 0.25});
  for (auto& observation : demo.observations) observation = ContinuousObservation::Zero(2);
  CHECK_THROWS_WITH(ContinuousEpisodeRunner(line_factory(), demo), Contains("has 2 values but environment 'line' observes 1"));
}

TEST_CASE("cobyla and cobyla-sketch learn the arm demo; the plan replays within tolerance at every step") {
  const Registry& registry = Registry::builtin();
  const ContinuousDemonstration demo = registry.default_continuous_demo("arm");
  std::map<std::string, std::uint64_t> episodes;
  for (const char* const learner_name : {"cobyla", "cobyla-sketch"}) {
    const std::string name = learner_name;
    ContinuousRunnerOptions options;
    options.seed = 1;
    ContinuousEpisodeRunner runner(registry.continuous_environment("arm").make, demo, options);
    auto learner = registry.continuous_learner(name).make({});
    const ContinuousLearnResult result = runner.learn(*learner, name);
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
    ContinuousEpisodeRunner again(registry.continuous_environment("arm").make, demo, options);
    auto twin = registry.continuous_learner(name).make({});
    CHECK(again.learn(*twin, name).episodes == result.episodes);
  }
  // The 16 steps of the second and third strokes have an earlier instance.
  // With random starts COBYLA spends about 12 episodes on each (measured over
  // 20 seeds: 202 +- 20 episodes on those steps); seeded from the first
  // stroke it matches about half of them on the first evaluation, and on the
  // 18 other steps the two learners do the same kind of search (230 +- 20).
  // The saving (about 150 episodes) is more than five run-to-run standard
  // deviations (under 30), so one seed must show it.
  CHECK(episodes["cobyla-sketch"] < episodes["cobyla"]);
}

TEST_CASE("cobyla-sketch seeds from the earlier instance of the aligned label") {
  const ContinuousDemonstration demo = Registry::builtin().default_continuous_demo("arm");
  CobylaOptions options;
  options.seed_from_sketch = true;
  CobylaLearner learner(options);
  ContinuousEpisodeRunner runner([] { return std::make_unique<ArmEnvironment>(); }, demo);
  const ContinuousLearnResult result = runner.learn(learner, "cobyla-sketch");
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
  auto learner = Registry::builtin().continuous_learner("cobyla-sketch").make({});
  CHECK_THROWS_WITH(runner.learn(*learner, "cobyla-sketch"), Contains("no-alignment.json has a sketch but no alignment"));
}

TEST_CASE("A step that cannot be matched makes COBYLA back up a bounded number of times, then give up") {
  const ContinuousDemonstration demo = Registry::builtin().default_continuous_demo("arm");
  // Two evaluations per step are too few for COBYLA in two dimensions (it
  // needs three just to build its first linear model), so nearly every step
  // fails and the learner must back up until its limit.
  CobylaOptions options;
  options.evaluations_per_step = 2;
  options.max_backups = 5;
  CobylaLearner learner(options);
  ContinuousEpisodeRunner runner([] { return std::make_unique<ArmEnvironment>(); }, demo);
  const ContinuousLearnResult result = runner.learn(learner, "cobyla");
  CHECK(result.outcome == ContinuousOutcome::gave_up);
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
  const ContinuousDemonstration demo = Registry::builtin().default_continuous_demo("arm");
  ContinuousRunnerOptions options;
  options.max_episodes = 40;
  ContinuousEpisodeRunner runner([] { return std::make_unique<ArmEnvironment>(); }, demo, options);
  auto learner = Registry::builtin().continuous_learner("cobyla").make({});
  const ContinuousLearnResult result = runner.learn(*learner, "cobyla");
  CHECK(result.outcome == ContinuousOutcome::budget_exhausted);
  CHECK(result.episodes == 40);
  CHECK(!result.plan.empty());
  CHECK(result.plan.size() < demo.horizon());
}

// The COBYLA agents on the arm demo: both learn it and the plan replays
// within tolerance; cobyla-sketch seeds from the earlier instance of a
// subtask, elsewhere continues the plan's motion within the subtask, and
// needs the alignment; back-ups and the budget bound a search.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <memory>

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
  // 20 seeds: 202 +- 16 episodes on those steps); seeded from the first
  // stroke, about 2.4. On the 18 other steps, continuing the motion within
  // the subtask costs 152 +- 15 episodes where random starts cost 230 +- 16.
  // In all, 431.8 +- 26.8 against 190.8 +- 15.2 (docs/continuous.md): the
  // saving is more than five run-to-run standard deviations, so one seed
  // must show it.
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

TEST_CASE("cobyla-sketch continues the plan's motion where no earlier instance offers an action") {
  const ContinuousSection& registry = continuous_section(builtin_with_continuous());
  auto registered = [&](const std::string& name) {
    auto agent = registry.agent(name).make_default();
    return dynamic_cast<CobylaAgent&>(*agent).options().continue_motion;
  };
  CHECK(registered("cobyla-sketch"));
  CHECK_FALSE(registered("cobyla"));

  const ContinuousDemonstration demo = registry.default_demo("arm");
  ContinuousEpisodeRunner runner([] { return std::make_unique<ArmEnvironment>(); }, demo);
  auto agent = registry.agent("cobyla-sketch").make_default();
  const ContinuousLearnResult result = runner.learn(*agent, "cobyla-sketch");
  REQUIRE(result.learned());
  REQUIRE(result.backtracks == 0);
  // Strokes 2 and 3 copy stroke 1 (16 steps). Of the other 18 steps, the
  // first of reach, of stroke 1 and of withdraw start a subtask, with no
  // motion in it yet: those start at random, the other 15 continue.
  CHECK(result.agent_stats.at("seeded_starts") == 16);
  CHECK(result.agent_stats.at("continued_starts") == 15);
  CHECK(result.agent_stats.at("random_starts") == 3);
}

namespace {

// A point on a line that goes where it is sent: the observation is the last
// action. It logs the actions of every episode, so a test can see where
// each step's search started: at the action its first episode tried.
class Pointer final : public ContinuousEnvironment {
 public:
  explicit Pointer(std::shared_ptr<std::vector<std::vector<double>>> episodes) : episodes_(std::move(episodes)) {}
  ActionBounds action_bounds() const override {
    return {Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0)};
  }
  std::size_t observation_dimension() const override { return 1; }
  ContinuousObservation reset() override {
    episodes_->emplace_back();
    return Eigen::VectorXd::Zero(1);
  }
  ContinuousObservation apply(const ContinuousAction& action) override {
    episodes_->back().push_back(action[0]);
    return action;
  }

 private:
  std::shared_ptr<std::vector<std::vector<double>>> episodes_;
};

}  // namespace

TEST_CASE("Continuing the motion extrapolates the latest change of action, within the subtask") {
  // Two subtasks: up in steps of 0.1 from 0.3, then down in steps of 0.2 from 0.9.
  std::vector<ContinuousAction> expert;
  for (double x : {0.3, 0.4, 0.5, 0.6, 0.7, 0.9, 0.7, 0.5, 0.3}) expert.push_back(Eigen::VectorXd::Constant(1, x));
  SketchAnnotation structure;
  structure.sketch = std::vector<std::string>{"up", "down"};
  structure.alignment = std::vector<std::size_t>{0, 5};
  auto log = std::make_shared<std::vector<std::vector<double>>>();
  Pointer recorder(log);
  const ContinuousDemonstration demo = record_continuous_demonstration("pointer", recorder, expert, 0.01, structure);
  log->clear();

  CobylaOptions options;
  options.seed_from_sketch = true;
  options.continue_motion = true;
  CobylaAgent agent(options);
  ContinuousEpisodeRunner runner([log] { return std::make_unique<Pointer>(log); }, demo);
  const ContinuousLearnResult result = runner.learn(agent, "cobyla-sketch");
  REQUIRE(result.learned());
  REQUIRE(result.backtracks == 0);
  const std::vector<ContinuousAction>& plan = result.plan;
  // Where step t's search started: the last action of the first episode
  // that went t + 1 steps deep.
  auto first_try = [&](std::size_t t) {
    for (const std::vector<double>& episode : *log) {
      if (episode.size() == t + 1) return episode.back();
    }
    FAIL("no episode reached step " << t);
    return 0.0;
  };
  // Steps 0 and 5 begin a subtask (random starts); steps 1 and 6 hold the
  // subtask's one action so far; the others extrapolate its latest change.
  CHECK(result.agent_stats.at("random_starts") == 2);
  CHECK(result.agent_stats.at("continued_starts") == 7);
  for (std::size_t t : {1, 6}) CHECK(first_try(t) == plan[t - 1][0]);
  for (std::size_t t : {2, 3, 4, 7, 8}) {
    INFO("step " << t);
    CHECK(first_try(t) == Approx(plan[t - 1][0] + (plan[t - 1][0] - plan[t - 2][0])).margin(1e-12));
  }
  // Those starts are within three tolerances of the demonstrated action, so
  // the searches from them are short; random starts anywhere in [-1, 1]
  // are not.
  for (std::size_t t : {2, 3, 4, 7, 8}) CHECK(std::abs(first_try(t) - expert[t][0]) <= 3 * demo.tolerance + 1e-12);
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

TEST_CASE("The continuous default agent is cobyla-sketch for a demo with a sketch and its alignment, cobyla otherwise") {
  const ContinuousSection& registry = continuous_section(builtin_with_continuous());
  ContinuousDemonstration demo = registry.default_demo("arm");
  REQUIRE(demo.structure.sketch);
  REQUIRE(demo.structure.alignment);
  CHECK(default_agent_for(demo) == "cobyla-sketch");
  // Whatever it picks must take the demo: cobyla-sketch needs both parts.
  CHECK_FALSE(registry.choose_agent(default_agent_for(demo)).needs.unmet(demo.structure, demo.source));

  demo.structure.alignment.reset();
  CHECK(default_agent_for(demo) == "cobyla");
  demo.structure.sketch.reset();
  CHECK(default_agent_for(demo) == "cobyla");
  CHECK_FALSE(registry.choose_agent(default_agent_for(demo)).needs.unmet(demo.structure, demo.source));
}

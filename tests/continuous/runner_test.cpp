// The continuous runner's counting and verification, its progress and stop
// token, and user environments that break the contract.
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

// An agent that runs a fixed script of episodes through the oracle, and
// records what the oracle reported.
class ScriptedAgent : public ContinuousAgent {
 public:
  explicit ScriptedAgent(std::function<void(EpisodeOracle&)> script) : script_(std::move(script)) {}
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

}  // namespace

TEST_CASE("The runner counts episodes and steps, stopping an episode at the first miss") {
  const ContinuousDemonstration demo = line_demo({0.5, 0.25, -0.5});
  std::vector<EpisodeReport> reports;
  ScriptedAgent agent([&](EpisodeOracle& oracle) {
    reports.push_back(oracle.run_episode(actions({0.5})));               // 1 step, matches
    reports.push_back(oracle.run_episode(actions({0.5, 0.9, -0.5})));    // misses at step 1: 2 steps
    reports.push_back(oracle.run_episode(actions({0.5, 0.25})));         // 2 steps, both match
    CHECK(oracle.episodes_used() == 3);
  });
  ContinuousEpisodeRunner runner(line_factory(), demo);
  const ContinuousLearnResult result = runner.learn(agent, "scripted");

  CHECK(agent.task_.horizon == 3);
  CHECK(agent.task_.tolerance == 0.01);
  CHECK(agent.task_.action_names == std::vector<std::string>{"u0"});
  CHECK(result.episodes == 3);
  CHECK(result.steps == 1 + 2 + 2);
  CHECK(result.episodes_per_step == std::vector<std::uint64_t>{1, 1, 1});
  CHECK(result.matched_per_episode == std::vector<std::uint32_t>{1, 1, 2});
  REQUIRE(reports.size() == 3);
  CHECK(reports[1].matched == 1);
  CHECK(reports[1].observations.size() == 2);  // the third action never ran
  CHECK(reports[1].distances[1] == Approx(0.65));
  CHECK(!reports[2].complete);
  // The agent returned without reproducing the demo: it gave up, and the
  // result holds the longest matched prefix with what it reached.
  CHECK(result.outcome == Outcome::gave_up);
  CHECK(describe(result.outcome) == "not learned: the agent gave up");
  REQUIRE(result.plan.size() == 2);
  CHECK(result.observations.size() == 3);
  CHECK(result.observations[2][0] == 0.75);
}

TEST_CASE("A complete match is verified and closes the oracle") {
  const ContinuousDemonstration demo = line_demo({0.5, 0.25});
  bool closed = false;
  ScriptedAgent agent([&](EpisodeOracle& oracle) {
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
  const ContinuousLearnResult result = runner.learn(agent, "scripted");
  CHECK(closed);
  CHECK(result.outcome == Outcome::learned);
  CHECK(result.episodes == 1);
  CHECK(result.distances[1] == Approx(0.005));
  CHECK_THAT(to_json(result), Contains("\"outcome\": \"learned\"") && Contains("\"episodes_per_step\": [\n    0,\n    1"));
}

TEST_CASE("An agent that never stops is stopped by the episode budget") {
  const ContinuousDemonstration demo = line_demo({0.5, 0.25});
  ScriptedAgent endless([](EpisodeOracle& oracle) {
    for (;;) oracle.run_episode(actions({0.1}));  // ignores the budget; NoEpisodesLeft ends it
  });
  RunnerOptions options;
  options.max_episodes = 7;
  ContinuousEpisodeRunner runner(line_factory(), demo, options);
  const ContinuousLearnResult result = runner.learn(endless, "endless");
  CHECK(result.outcome == Outcome::budget_exhausted);
  CHECK(result.episodes == 7);
  CHECK(result.plan.empty());
}

TEST_CASE("An agent's out-of-bounds or malformed action is refused before it costs an episode") {
  const ContinuousDemonstration demo = line_demo({0.5, 0.25});
  std::uint64_t used = 99;
  ScriptedAgent wild([&](EpisodeOracle& oracle) {
    CHECK_THROWS_WITH(oracle.run_episode(actions({0.5, 1.5})),
                      Contains("agent 'wild', action 1: component 0 = 1.5 is outside its bounds [-1, 1]"));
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
    ScriptedAgent agent([](EpisodeOracle& oracle) { oracle.run_episode(actions({0.5, 0.25})); });
    ContinuousEpisodeRunner runner(line_factory(fault), demo);
    runner.learn(agent, "scripted");
  };
  CHECK_THROWS_WITH(run_with(LineWorld::Fault::nan_observation), Contains("non-finite observation"));
  CHECK_THROWS_WITH(run_with(LineWorld::Fault::wrong_dimension), Contains("observation of 2 values"));
}

TEST_CASE("A demonstration of the wrong dimension is refused by the runner") {
  ContinuousDemonstration demo = line_demo({0.5, 0.25});
  for (auto& observation : demo.observations) observation = ContinuousObservation::Zero(2);
  CHECK_THROWS_WITH(ContinuousEpisodeRunner(line_factory(), demo), Contains("has 2 values but environment 'line' observes 1"));
}


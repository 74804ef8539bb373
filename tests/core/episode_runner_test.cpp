// The runner is the one component that counts: every reset is an episode,
// every step() is a step, and it ends an episode at the first mismatch.
#include <catch2/catch.hpp>

#include <cctype>

#include <nlohmann/json.hpp>

#include "plots/domains/synthetic_chain.h"
#include "support/test_support.h"

using namespace plots;

namespace {

// Plays a fixed script of episodes and records what it was told.
class ScriptedAgent final : public Agent {
 public:
  explicit ScriptedAgent(std::vector<std::vector<Action>> episodes) : episodes_(std::move(episodes)) {}
  void start(const Task& task) override { task_ = task; }
  bool begin_episode() override {
    ++episode_;
    return true;
  }
  Action propose(std::size_t step, const Observation&, Rng&) override {
    const auto& script = episodes_[std::min(episode_ - 1, episodes_.size() - 1)];
    return script[std::min(step, script.size() - 1)];
  }
  void observe(std::size_t step, Action, const Observation&, bool matched) override {
    heard.emplace_back(step, matched);
  }

  Task task_;
  std::vector<std::pair<std::size_t, bool>> heard;

 private:
  std::vector<std::vector<Action>> episodes_;
  std::size_t episode_ = 0;
};

}  // namespace

TEST_CASE("The runner counts resets and steps and ends an episode at the first mismatch") {
  ChainSpec spec;
  spec.num_actions = 3;
  spec.horizon = 4;
  SyntheticChain chain(spec);
  const std::vector<Action> expert = chain.expert_plan();
  const Demonstration demo = chain.record("chain");
  const Action wrong_at_1 = (expert[1] + 1) % 3;

  // Episode 1 fails at step 1 (2 steps), episode 2 plays the expert plan (4 steps).
  ScriptedAgent agent({{expert[0], wrong_at_1, expert[2], expert[3]}, expert});
  EpisodeRunner runner([spec] { return std::make_unique<SyntheticChain>(spec); }, demo);
  const LearnResult result = runner.learn(agent, "scripted");

  CHECK(result.learned());
  CHECK(result.episodes == 2);
  CHECK(result.steps == 6);
  CHECK(result.plan == expert);
  CHECK(result.matched_per_episode == std::vector<std::uint32_t>{1, 4});
  CHECK(agent.heard == std::vector<std::pair<std::size_t, bool>>{{0, true}, {1, false}, {0, true}, {1, true}, {2, true}, {3, true}});
  // The agent is told the task's shape and structure, never the actions.
  CHECK(agent.task_.num_actions == 3);
  CHECK(agent.task_.horizon == 4);
  CHECK(agent.task_.action_names == std::vector<std::string>{"a0", "a1", "a2"});
}

TEST_CASE("An agent proposing an out-of-range action is refused by the environment") {
  ChainSpec spec;
  spec.num_actions = 3;
  spec.horizon = 4;
  SyntheticChain chain(spec);
  ScriptedAgent agent(std::vector<std::vector<Action>>{{7}});
  EpisodeRunner runner([spec] { return std::make_unique<SyntheticChain>(spec); }, chain.record("chain"));
  CHECK_THROWS_AS(runner.learn(agent, "scripted"), ActionOutOfRange);
}

TEST_CASE("A demo that does not start at the environment's initial observation is refused") {
  ChainSpec spec;
  Demonstration demo = SyntheticChain(spec).record("chain");
  demo.observations[0] = {5};
  demo.source = "shifted.json";
  try {
    EpisodeRunner runner([spec] { return std::make_unique<SyntheticChain>(spec); }, demo);
    FAIL("accepted a demo with the wrong initial observation");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("shifted.json") && Catch::Contains("observations[0]") &&
                             Catch::Contains("initial observation"));
  }
}

TEST_CASE("LearnResult serialises to JSON with its counts and plan") {
  ChainSpec spec;
  spec.horizon = 10;
  const LearnResult result = plots::testing::learn_with(
      [spec] { return std::make_unique<SyntheticChain>(spec); }, SyntheticChain(spec).record("chain"), "bps", 1);
  JsonOptions with_curve;
  with_curve.with_curve = true;
  const std::string json = to_json(result, with_curve);
  CHECK_THAT(json, Catch::Contains("\"outcome\": \"learned\"") && Catch::Contains("\"episodes\": " + std::to_string(result.episodes)) &&
                       Catch::Contains("\"plan_names\"") && Catch::Contains("\"matched_per_episode\""));
  CHECK(json.find('\n') != std::string::npos);
  CHECK(!Catch::Contains("matched_per_episode").match(to_json(result)));

  // One line for JSON Lines, the same document.
  JsonOptions one_line;
  one_line.one_line = true;
  const std::string line = to_json(result, one_line);
  CHECK(line.find('\n') == std::string::npos);
  CHECK(nlohmann::json::parse(line) == nlohmann::json::parse(to_json(result)));
}

TEST_CASE("A result records its provenance: version, commit, demo hash, budget, parameters") {
  ChainSpec spec;
  spec.horizon = 10;
  const Demonstration demo = SyntheticChain(spec).record("chain");
  RunnerOptions options;
  options.max_episodes = 1234;
  EpisodeRunner runner([spec] { return std::make_unique<SyntheticChain>(spec); }, demo, options);
  PlanSearchAgent bps;
  LearnResult result = runner.learn(bps, "bps");
  result.agent_parameters = resolve_parameters({unsigned_parameter("width", 3, "")}, {{"width", "7"}}, "agent 'x'");
  const nlohmann::json json = nlohmann::json::parse(to_json(result));
  CHECK(json["plots_version"] == version());
  CHECK(json["git_commit"] == git_commit());
  CHECK(!git_commit().empty());
  CHECK(json["max_episodes"] == 1234);
  CHECK(json["agent_parameters"] == nlohmann::json{{"width", 7}});
  CHECK(json["environment_parameters"] == nlohmann::json::object());
  // A demo made in memory is hashed as the JSON it would be saved as.
  CHECK(json["demo"]["source"] == demo.source);
  CHECK(json["demo"]["sha256"] == demonstration_sha256(demo));
  CHECK(demonstration_sha256(parse_demonstration(demonstration_to_json(demo), "copy.json")) ==
        demonstration_sha256(demo));
}

TEST_CASE("The commit a result names is the one the library was built from, not the one its build was configured at") {
  // Built in a git checkout, the library must name the checkout's HEAD; a build
  // directory reused across commits used to keep naming the first one.
  const plots::testing::CommandResult git =
      plots::testing::run_command("git -C \"" PLOTS_SOURCE_DIR "\" rev-parse HEAD");
  std::string head = git.output;
  while (!head.empty() && std::isspace(static_cast<unsigned char>(head.back()))) head.pop_back();
  if (git.exit_code != 0 || head.size() != 40) {
    WARN("the source tree is not a git checkout here; nothing to compare git_commit() with");
    return;
  }
  // A build older than the checkout (a commit since the last build) names
  // the commit it was built at, so this fails until the tree is rebuilt:
  // scripts/test.sh builds before it runs ctest.
  INFO("git_commit() = " << git_commit() << ", HEAD = " << head << " (rebuild if HEAD moved since the last build)");
  CHECK(git_commit().rfind(head, 0) == 0);
}

TEST_CASE("The progress callback sees the run advance and the stop token ends it with outcome 'stopped'") {
  ChainSpec spec;
  spec.horizon = 40;
  const Demonstration demo = SyntheticChain(spec).record("chain");
  StopToken stop;
  std::vector<LearnProgress> seen;
  RunnerOptions options;
  options.progress_interval = std::chrono::milliseconds(0);  // every episode
  options.stop = &stop;
  options.on_progress = [&](const LearnProgress& progress) {
    seen.push_back(progress);
    if (progress.episodes == 5) stop.request_stop();
  };
  EpisodeRunner runner([spec] { return std::make_unique<SyntheticChain>(spec); }, demo, options);
  PlanSearchAgent bps;
  const LearnResult result = runner.learn(bps, "bps");
  CHECK(result.outcome == Outcome::stopped);
  CHECK(describe(result.outcome) == "stopped before it was learned");
  CHECK(result.episodes == 5);
  // One call per episode, and one at the end.
  REQUIRE(seen.size() == 6);
  for (std::size_t i = 0; i < 5; ++i) CHECK(seen[i].episodes == i + 1);
  CHECK(seen.back().episodes == 5);
  CHECK(seen.back().horizon == 40);
  CHECK(seen.back().longest_matched == result.plan.size());
  for (std::size_t i = 1; i < seen.size(); ++i) CHECK(seen[i].longest_matched >= seen[i - 1].longest_matched);

  // Without a stop the same run learns.
  RunnerOptions plain;
  EpisodeRunner again([spec] { return std::make_unique<SyntheticChain>(spec); }, demo, plain);
  PlanSearchAgent bps_again;
  CHECK(again.learn(bps_again, "bps").learned());
}

namespace {

// A ladder (action 1 climbs) whose step from rung 2 gives the wrong rung on
// its third call on an instance: a flake on a step an earlier episode
// matched after the same actions.
class SlipsOnThirdVisit final : public Environment {
 public:
  int num_actions() const override { return 2; }
  std::string action_name(Action a) const override { return a == 0 ? "stay" : "up"; }
  std::size_t observation_size() const override { return 1; }
  Observation reset() override {
    rung_ = 0;
    return {rung_};
  }

 protected:
  Observation apply(Action a) override {
    if (rung_ == 2 && ++visits_ == 3) return {rung_};
    rung_ += a;
    return {rung_};
  }

 private:
  int rung_ = 0;
  int visits_ = 0;
};

}  // namespace

TEST_CASE("A step that matched before and fails after the same actions is nondeterminism, with the prefix matched") {
  SlipsOnThirdVisit expert;
  const Demonstration demo = record_demonstration("slips", expert, std::vector<Action>{1, 1, 1, 1}, {});
  // Without repeated steps the agent itself replays the matched prefix.
  testing::ForwardingAgent agent(std::make_unique<PlanSearchAgent>());
  RunnerOptions options;
  options.use_snapshots = false;
  EpisodeRunner runner([] { return std::make_unique<SlipsOnThirdVisit>(); }, demo, options);
  try {
    runner.learn(agent, "bps");
    FAIL("a flaky step passed");
  } catch (const EnvironmentFailure& failure) {
    const std::string message = failure.what();
    INFO(message);
    CHECK_THAT(message, Catch::Contains("reproduced the demonstration in an earlier episode and now do not") &&
                            Catch::Contains("not deterministic"));
    // Not "0 of 4": the prefix the earlier episodes matched.
    CHECK(failure.partial().plan.size() >= 3);
    CHECK_THAT(message, Catch::Contains("longest matched prefix " + std::to_string(failure.partial().plan.size()) + " of 4"));
  }
}

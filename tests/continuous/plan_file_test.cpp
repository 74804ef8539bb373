// Continuous plan files: the plan file codec with kind "continuous" (actions
// as real vectors that read back exactly, the tolerance), version 1 files
// still read as discrete, malformed files refused naming the field, and the
// replay of a continuous plan within the tolerance, saying where it diverges.
#include <catch2/catch.hpp>

#include <functional>

#include <nlohmann/json.hpp>

#include "plots/continuous/continuous.h"
#include "plots/domains/synthetic_chain.h"
#include "support/test_support.h"

using namespace plots;
using Catch::Contains;

namespace {

// The arm's committed demo learned once by cobyla-sketch (seed 1), as
// plots-run --env arm learns it.
struct LearnedArm {
  ContinuousEnvironmentChoice environment;
  ContinuousDemonstration demo;
  ContinuousLearnResult result;
};

const LearnedArm& learned_arm() {
  static const LearnedArm learned = [] {
    const Registry& registry = builtin_with_continuous();
    const ContinuousSection& section = continuous_section(registry);
    LearnedArm arm;
    arm.environment = section.choose_environment("arm");
    arm.demo = arm.environment.demo();
    const ContinuousAgentChoice agent = section.choose_agent("cobyla-sketch");
    RunnerOptions options;
    options.seed = 1;
    ContinuousEpisodeRunner runner(arm.environment.make, arm.demo, options);
    auto learner = agent.make();
    arm.result = runner.learn(*learner, agent.name);
    arm.result.environment_parameters = arm.environment.parameters;
    arm.result.agent_parameters = agent.parameters;
    return arm;
  }();
  return learned;
}

}  // namespace

TEST_CASE("A continuous plan file reads back bit for bit, with its kind, components and tolerance") {
  const LearnedArm& arm = learned_arm();
  REQUIRE(arm.result.learned());
  const PlanFile plan = plan_file_of(arm.result, DemoOrigin::committed);
  CHECK(plan.kind == kContinuousPlan);
  CHECK(plan.environment_spec == "arm");
  CHECK(plan.action_names == std::vector<std::string>{"shoulder_speed", "elbow_speed"});
  CHECK(plan.tolerance == kArmDemoTolerance);
  CHECK(plan.environment_parameters.at("speed_limit") == ParameterValue{2.0});

  const std::string text = plan_file_json(plan);
  const nlohmann::json document = nlohmann::json::parse(text);
  CHECK(document["format_version"] == 2);
  CHECK(document["kind"] == "continuous");
  CHECK(document["tolerance"] == kArmDemoTolerance);
  CHECK(!document.contains("plan_names"));

  const PlanFile loaded = parse_plan_file(text, "arm.plan.json");
  const std::vector<ContinuousAction> actions = continuous_actions(loaded);
  REQUIRE(actions.size() == arm.result.plan.size());
  for (std::size_t t = 0; t < actions.size(); ++t) {
    INFO("step " << t);
    CHECK(actions[t] == arm.result.plan[t]);  // exact: every double reads back to itself
  }
  CHECK(loaded.tolerance == plan.tolerance);
  CHECK(plan_file_json(loaded) == text);
}

TEST_CASE("Replaying a continuous plan reproduces the demo within the tolerance, or says where it diverges") {
  const LearnedArm& arm = learned_arm();
  PlanFile plan = plan_file_of(arm.result, DemoOrigin::committed);
  auto fresh = arm.environment.make();
  const ContinuousReplayReport good = replay_continuous_plan(plan, *fresh, arm.demo);
  CHECK(good.reproduced);
  CHECK(good.matched == 34);
  CHECK(good.text() == "reproduces the demonstration: 34 of 34 steps within tolerance 0.02");

  // An elbow speed changed by 0.5 rad/s at step 7 turns the elbow by about
  // 0.5 x 1/6 s = 0.08 rad there, moving the spoon by about 0.8 m x 0.08 =
  // 0.07 m, beyond the 0.02 m tolerance: it diverges at step 7, not before.
  plan.continuous_plan[7][1] += 0.5;
  auto again = arm.environment.make();
  const ContinuousReplayReport diverged = replay_continuous_plan(plan, *again, arm.demo);
  CHECK(!diverged.reproduced);
  CHECK(diverged.matched == 7);
  CHECK(diverged.distance > plan.tolerance);
  CHECK(diverged.expected == arm.demo.observations[8]);
  CHECK(diverged.action == continuous_actions(plan)[7]);
  CHECK_THAT(diverged.text(), Contains("diverges at step 7 (action [") && Contains("after 7 matching steps: expected [") &&
                                  Contains("(tolerance 0.02)"));

  // A shorter plan matches but does not reproduce the demo.
  plan = plan_file_of(arm.result, DemoOrigin::committed);
  plan.continuous_plan.resize(20);
  auto shorter = arm.environment.make();
  const ContinuousReplayReport partial = replay_continuous_plan(plan, *shorter, arm.demo);
  CHECK(!partial.reproduced);
  CHECK(partial.matched == 20);
  CHECK_THAT(partial.text(), Contains("matches 20 steps but the plan has 20 actions and the demonstration 34"));

  // An action outside the arm's box is the file's error, before any step.
  plan = plan_file_of(arm.result, DemoOrigin::committed);
  plan.continuous_plan[3][0] = 5.0;
  auto bounded = arm.environment.make();
  CHECK_THROWS_WITH(replay_continuous_plan(plan, *bounded, arm.demo, "arm.plan.json"),
                    Contains("arm.plan.json: field 'plan[3]'") && Contains("component 0 = 5 is outside its bounds [-2, 2]"));
  // A renamed component: the environment changed since the plan was saved.
  plan = plan_file_of(arm.result, DemoOrigin::committed);
  plan.action_names[1] = "wrist_speed";
  CHECK_THROWS_WITH(replay_continuous_plan(plan, *bounded, arm.demo, "arm.plan.json"),
                    Contains("arm.plan.json: field 'action_names[1]' is 'wrist_speed'") && Contains("calls action component 1 'elbow_speed'"));
  // Each kind's replay refuses the other kind's plan.
  PlanFile discrete = plan_file_of(arm.result, DemoOrigin::committed);
  discrete.kind = kDiscretePlan;
  CHECK_THROWS_WITH(replay_continuous_plan(discrete, *bounded, arm.demo, "arm.plan.json"), Contains("holds a discrete plan"));
  SyntheticChain chain(ChainSpec{});
  CHECK_THROWS_WITH(replay_plan(plan, chain, chain.record("chain")), Contains("holds a continuous plan"));
}

TEST_CASE("check_plan_environment holds a continuous plan's parameters and components to the environment") {
  const LearnedArm& arm = learned_arm();
  const PlanFile plan = plan_file_of(arm.result, DemoOrigin::committed);
  const std::vector<std::string> components = {"shoulder_speed", "elbow_speed"};
  CHECK_NOTHROW(check_plan_environment(plan, arm.environment.parameters, components, "arm.plan.json"));
  PlanFile changed = plan;
  changed.environment_parameters["bowl_radius"] = 0.25;
  CHECK_THROWS_WITH(check_plan_environment(changed, arm.environment.parameters, components, "arm.plan.json"),
                    Contains("field 'environment_parameters.bowl_radius' is '0.25', but environment 'arm' has "
                             "bowl_radius = 0.3"));
  CHECK_THROWS_WITH(check_plan_environment(plan, arm.environment.parameters, {"shoulder_speed"}, "arm.plan.json"),
                    Contains("field 'action_names' lists 2 action components but environment 'arm' has 1 now"));
}

TEST_CASE("A malformed continuous plan file is refused, naming the file and the field") {
  const LearnedArm& arm = learned_arm();
  const nlohmann::json good = nlohmann::json::parse(plan_file_json(plan_file_of(arm.result, DemoOrigin::committed)));
  auto error_of = [&](const std::function<void(nlohmann::json&)>& change) {
    nlohmann::json document = good;
    change(document);
    try {
      parse_plan_file(document.dump(), "bad.plan.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  CHECK(error_of([](auto&) {}) == "(no error)");
  CHECK_THAT(error_of([](auto& d) { d.erase("kind"); }), Contains("bad.plan.json: field 'kind' is missing"));
  CHECK_THAT(error_of([](auto& d) { d["kind"] = "hybrid"; }),
             Contains("field 'kind' is 'hybrid'; it is discrete or continuous"));
  CHECK_THAT(error_of([](auto& d) { d.erase("tolerance"); }), Contains("field 'tolerance' is missing"));
  CHECK_THAT(error_of([](auto& d) { d["tolerance"] = 0; }), Contains("field 'tolerance' is 0; it must be positive"));
  CHECK_THAT(error_of([](auto& d) { d["tolerance"] = "small"; }), Contains("field 'tolerance' must be a number"));
  CHECK_THAT(error_of([](auto& d) { d["plan"][2] = {0.5}; }),
             Contains("field 'plan[2]' has 1 values, but 'action_names' names 2 action components"));
  CHECK_THAT(error_of([](auto& d) { d["plan"][4][1] = "fast"; }), Contains("field 'plan[4][1]' must be a number"));
  CHECK_THAT(error_of([](auto& d) { d["plan"][0] = 1; }), Contains("field 'plan[0]' must be an array"));
  CHECK_THAT(error_of([](auto& d) { d["plan_names"] = nlohmann::json::array(); }),
             Contains("field 'plan_names' is not a known field here"));
  CHECK_THAT(error_of([](auto& d) { d["format_version"] = 3; }),
             Contains("field 'format_version' is 3; this plots reads versions 1 to 2"));
  // The discrete kind refuses a tolerance; version 1 knew no kind.
  CHECK_THAT(error_of([](auto& d) { d["kind"] = "discrete"; }), Contains("field 'tolerance' is not a known field here"));
  CHECK_THAT(error_of([](auto& d) { d["format_version"] = 1; }), Contains("field 'kind' is not a known field here"));
}

TEST_CASE("A version 1 plan file is read as a discrete plan") {
  const PlanFile plan = load_plan_file(std::string(PLOTS_SOURCE_DIR) + "/tests/fuzzing/seeds/chain.plan.json");
  CHECK(plan.format_version == 1);
  CHECK(plan.kind == kDiscretePlan);
  CHECK(plan.plan.size() == 60);
  CHECK(plan.continuous_plan.empty());
  // Written again, it is a version 2 file of kind discrete that reads back the same.
  const nlohmann::json document = nlohmann::json::parse(plan_file_json(plan));
  CHECK(document["format_version"] == 2);
  CHECK(document["kind"] == "discrete");
  CHECK(!document.contains("tolerance"));
  const PlanFile again = parse_plan_file(plan_file_json(plan), "chain.plan.json");
  CHECK(again.format_version == 2);
  CHECK(again.plan == plan.plan);
}

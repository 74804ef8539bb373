// Plan files: what a learned plan is saved with, reading it back, refusing a
// malformed file, and replaying it step by step against the demo.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "plots/domains/synthetic_chain.h"
#include "support/test_support.h"

using namespace plots;
using Catch::Contains;

namespace {

struct LearnedChain {
  ChainSpec spec;
  Demonstration demo;
  LearnResult result;
};

LearnedChain learned_chain() {
  LearnedChain learned;
  learned.spec.horizon = 12;
  learned.spec.num_actions = 4;
  learned.demo = SyntheticChain(learned.spec).record("chain");
  const ChainSpec spec = learned.spec;
  learned.result = testing::learn_with([spec] { return std::make_unique<SyntheticChain>(spec); }, learned.demo, "bps", 3);
  learned.result.environment_parameters =
      Registry::builtin().choose_environment("chain(horizon=12,actions=4)").parameters;
  return learned;
}

}  // namespace

TEST_CASE("A plan file records the plan with names, the demo's hash, agent, seed and versions") {
  const LearnedChain learned = learned_chain();
  REQUIRE(learned.result.learned());
  const PlanFile plan = plan_file_of(learned.result, DemoOrigin::recorded);
  CHECK(plan.environment_spec == "chain(actions=4,horizon=12)");
  CHECK(plan.action_names == std::vector<std::string>{"a0", "a1", "a2", "a3"});
  CHECK(plan.plan == learned.result.plan);
  CHECK(plan.plan_names() == learned.result.plan_names);
  CHECK(plan.demo_sha256 == demonstration_sha256(learned.demo));
  CHECK(plan.agent_spec == "bps");
  CHECK(plan.seed == 3);
  CHECK(plan.episodes == learned.result.episodes);
  CHECK(plan.plots_version == version());

  const std::string text = plan_file_json(plan);
  const nlohmann::json document = nlohmann::json::parse(text);
  CHECK(document["format"] == "plots-plan");
  CHECK(document["format_version"] == kPlanFileFormatVersion);
  CHECK(document["environment_parameters"]["horizon"] == 12);
  CHECK(document["demo"]["origin"] == "recorded");

  // Saved atomically and read back the same.
  const std::string path = testing::scratch_path("chain.plan.json");
  save_plan_file(plan, path);
  const PlanFile loaded = load_plan_file(path);
  CHECK(plan_file_json(loaded) == text);
}

TEST_CASE("Replaying a plan says whether it reproduces the demo, or where it diverges") {
  const LearnedChain learned = learned_chain();
  PlanFile plan = plan_file_of(learned.result, DemoOrigin::recorded);
  SyntheticChain fresh(learned.spec);
  const ReplayReport good = replay_plan(plan, fresh, learned.demo);
  CHECK(good.reproduced);
  CHECK(good.matched == 12);
  CHECK(good.text(plan.plan_names()) == "reproduces the demonstration: 12 of 12 steps");

  // A wrong action at step 5 diverges there: the chain falls off (-1).
  plan.plan[5] = (plan.plan[5] + 1) % 4;
  SyntheticChain again(learned.spec);
  const ReplayReport diverged = replay_plan(plan, again, learned.demo);
  CHECK(!diverged.reproduced);
  CHECK(diverged.matched == 5);
  CHECK(diverged.expected == Observation{6});
  CHECK(diverged.reached == Observation{-1});
  CHECK_THAT(diverged.text(plan.plan_names()),
             Contains("diverges at step 5 ('" + plan.plan_names()[5] + "') after 5 matching steps: expected [6], reached [-1]"));

  // A plan shorter than the demo matches but does not reproduce it.
  plan = plan_file_of(learned.result, DemoOrigin::recorded);
  plan.plan.resize(8);
  SyntheticChain short_one(learned.spec);
  const ReplayReport partial = replay_plan(plan, short_one, learned.demo);
  CHECK(!partial.reproduced);
  CHECK_THAT(partial.text(plan.plan_names()), Contains("matches 8 steps but the plan has 8 actions and the demonstration 12"));

  // A plan saved for an environment with other actions is refused.
  plan = plan_file_of(learned.result, DemoOrigin::recorded);
  plan.action_names[2] = "jump";
  SyntheticChain renamed(learned.spec);
  CHECK_THROWS_WITH(replay_plan(plan, renamed, learned.demo), Contains("field 'action_names[2]' is 'jump' but environment") && Contains("calls action 2 'a2'"));
  plan.action_names.pop_back();
  CHECK_THROWS_WITH(replay_plan(plan, renamed, learned.demo), Contains("lists 3 actions but environment"));
}

TEST_CASE("A malformed plan file is refused, naming the file and the field") {
  const LearnedChain learned = learned_chain();
  const nlohmann::json good = nlohmann::json::parse(plan_file_json(plan_file_of(learned.result, DemoOrigin::committed)));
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
  CHECK_THROWS_WITH(parse_plan_file("{\"format\": ", "bad.plan.json"), Contains("bad.plan.json: malformed JSON"));
  CHECK_THROWS_WITH(parse_plan_file(R"({"format": "plots-plan", "format": "plots-plan"})", "bad.plan.json"),
                    Contains("bad.plan.json: field 'format' is given twice"));
  CHECK_THAT(error_of([](auto& d) { d["format"] = "plots-demo"; }), Contains("not a plots plan file"));
  CHECK_THAT(error_of([](auto& d) { d["format_version"] = 99; }), Contains("field 'format_version' is 99"));
  CHECK_THAT(error_of([](auto& d) { d.erase("plan"); }), Contains("bad.plan.json: field 'plan' is missing"));
  CHECK_THAT(error_of([](auto& d) { d["plan"][0] = 4; }), Contains("field 'plan[0]' is 4, not one of the 4 actions"));
  CHECK_THAT(error_of([](auto& d) { d["plan"][1] = "a1"; }), Contains("field 'plan[1]' must be an integer"));
  CHECK_THAT(error_of([](auto& d) { d["demo"]["origin"] = "somewhere"; }), Contains("demo.origin' is 'somewhere'"));
  CHECK_THAT(error_of([](auto& d) { d["demo"]["sha256"] = "abc"; }), Contains("not 64 lowercase hex digits"));
  CHECK_THAT(error_of([](auto& d) { d["seed"] = -1; }), Contains("field 'seed' is -1, outside the range"));
  CHECK_THAT(error_of([](auto& d) { d["seeed"] = 1; }), Contains("field 'seeed' is not a known field here"));
  CHECK_THAT(error_of([](auto& d) { d["demo"]["hash"] = "x"; }), Contains("field 'demo.hash' is not a known field"));
  CHECK_THAT(error_of([](auto& d) { d["format_version"] = 18446744073709551615ULL; }),
             Contains("field 'format_version' is 18446744073709551615, outside the range"));
  CHECK(error_of([](auto&) {}) == "(no error)");
}

TEST_CASE("A plan file's plan_names must name its plan's actions") {
  const LearnedChain learned = learned_chain();
  nlohmann::json document = nlohmann::json::parse(plan_file_json(plan_file_of(learned.result, DemoOrigin::recorded)));
  CHECK_NOTHROW(parse_plan_file(document.dump(), "chain.plan.json"));
  nlohmann::json renamed = document;
  renamed["plan_names"][2] = "a9";
  CHECK_THROWS_WITH(parse_plan_file(renamed.dump(), "chain.plan.json"),
                    Contains("chain.plan.json: field 'plan_names[2]' is 'a9', but plan[2]"));
  nlohmann::json shortened = document;
  shortened["plan_names"].erase(shortened["plan_names"].size() - 1);
  CHECK_THROWS_WITH(parse_plan_file(shortened.dump(), "chain.plan.json"),
                    Contains("field 'plan_names' has 11 names but 'plan' has 12 actions"));
}

TEST_CASE("check_plan_environment holds every parameter and action name to the environment the file names") {
  const LearnedChain learned = learned_chain();
  const PlanFile plan = plan_file_of(learned.result, DemoOrigin::recorded);
  const EnvironmentChoice chain = Registry::builtin().choose_environment(plan.environment_spec);
  SyntheticChain fresh(learned.spec);
  CHECK_NOTHROW(check_plan_environment(plan, chain.parameters, fresh, "p.json"));

  PlanFile negative = plan;
  negative.environment_parameters["horizon"] = std::int64_t{-1};
  CHECK_THROWS_WITH(check_plan_environment(negative, chain.parameters, fresh, "p.json"),
                    Contains("p.json: field 'environment_parameters.horizon' is '-1'") && Contains("horizon = 12"));
  PlanFile extra = plan;
  extra.environment_parameters["speed"] = std::uint64_t{2};
  CHECK_THROWS_WITH(check_plan_environment(extra, chain.parameters, fresh, "p.json"),
                    Contains("has no parameter 'speed'; its parameters: actions, alias_depth"));
  PlanFile missing = plan;
  missing.environment_parameters.erase("seed");
  CHECK_THROWS_WITH(check_plan_environment(missing, chain.parameters, fresh, "p.json"),
                    Contains("field 'environment_parameters' lacks 'seed'"));
  // On an environment that takes none, any parameter is refused.
  PlanFile on_island = plan;
  const EnvironmentChoice island = Registry::builtin().choose_environment("island");
  CHECK_THROWS_WITH(check_plan_environment(on_island, island.parameters, fresh, "p.json"),
                    Contains("has no parameter 'actions'; it takes none"));
  // An environment whose actions were renamed is named.
  PlanFile renamed = plan;
  renamed.action_names[3] = "jump";
  CHECK_THROWS_WITH(check_plan_environment(renamed, chain.parameters, fresh, "p.json"),
                    Contains("field 'action_names[3]' is 'jump' but environment 'chain(actions=4,horizon=12)' calls "
                             "action 3 'a3' now"));
  // Read back from its JSON, the file still agrees: JSON's unsigned whole
  // numbers match the declared types.
  CHECK_NOTHROW(check_plan_environment(parse_plan_file(plan_file_json(plan), "p.json"), chain.parameters, fresh, "p.json"));
}

// plots-run and plots-demos on a continuous environment, as a user runs them.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

#include "plots/continuous/continuous.h"
#include "support/test_support.h"

using plots::testing::run_command;
using Catch::Contains;

namespace {

const std::string kRun = PLOTS_RUN_PATH;
const std::string kDemos = PLOTS_DEMOS_PATH;

std::string write_scratch(const std::string& name, const std::string& text) {
  const std::string path = plots::testing::scratch_path(name);
  std::ofstream(path) << text;
  return path;
}

bool is_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, sizeof magic);
  return in && std::string(magic, 8) == std::string("\x89PNG\r\n\x1a\n", 8);
}

}  // namespace

TEST_CASE("plots-run learns the arm demo with cobyla-sketch by default") {
  const auto result = run_command(kRun + " --env arm --seed 2");
  CHECK(result.exit_code == 0);
  CHECK_THAT(result.output, Contains("environment  arm (H = 34, tolerance 0.02") &&
                                Contains("agent        cobyla-sketch (seed 2)") && Contains("result       learned") &&
                                Contains("plan (34 actions: shoulder_speed, elbow_speed"));
}

TEST_CASE("plots-run --env arm --json and --tolerance") {
  const auto result = run_command(kRun + " --env arm --agent cobyla --tolerance 0.05 --json");
  CHECK(result.exit_code == 0);
  CHECK_THAT(result.output, Contains("\"outcome\": \"learned\"") && Contains("\"tolerance\": 0.05") &&
                                Contains("\"agent\": \"cobyla\"") && Contains("\"plan_length\": 34"));
}

TEST_CASE("plots-run refuses bad continuous input with exit code 2") {
  auto zero = run_command(kRun + " --env arm --tolerance 0");
  CHECK(zero.exit_code == 2);
  CHECK_THAT(zero.output, Contains("--tolerance is 0") && Contains("positive finite"));

  auto not_a_number = run_command(kRun + " --env arm --tolerance nan");
  CHECK(not_a_number.exit_code == 2);

  auto discrete_agent = run_command(kRun + " --env arm --agent bps");
  CHECK(discrete_agent.exit_code == 2);
  CHECK_THAT(discrete_agent.output, Contains("'bps' is a discrete agent, not a continuous one") &&
                                        Contains("continuous agents: cobyla, cobyla-sketch"));

  // An option the agent does not take is refused, naming its parameters.
  auto hypotheses = run_command(kRun + " --env arm --hypotheses 5");
  CHECK(hypotheses.exit_code == 2);
  CHECK_THAT(hypotheses.output, Contains("agent 'cobyla-sketch' has no parameter 'hypotheses'") &&
                                    Contains("evaluations_per_step (uint, default 60)"));

  auto discrete_plot = run_command(kRun + " --env chain --plot x.png");
  CHECK(discrete_plot.exit_code == 2);
  CHECK_THAT(discrete_plot.output, Contains("apply to continuous environments (arm)") && Contains("'chain' is discrete"));

  const std::string ragged = write_scratch("arm-ragged.json",
                                           R"({"environment": "arm", "tolerance": 0.02, "observations": [[0, 1], [2]]})");
  auto bad_demo = run_command(kRun + " --env arm --demo " + ragged);
  CHECK(bad_demo.exit_code == 2);
  CHECK_THAT(bad_demo.output, Contains(ragged) && Contains("observations[1]") && Contains("has 1 values"));

  const std::string three_d = write_scratch("arm-3d.json",
                                            R"({"environment": "arm", "tolerance": 0.02, "observations": [[0, 1, 2], [2, 3, 4]]})");
  auto wrong_dimension = run_command(kRun + " --env arm --demo " + three_d);
  CHECK(wrong_dimension.exit_code == 2);
  CHECK_THAT(wrong_dimension.output, Contains("has 3 values but environment 'arm' observes 2"));

  auto unknown = run_command(kRun + " --env nowhere");
  CHECK(unknown.exit_code == 2);
  CHECK_THAT(unknown.output, Contains("unknown environment 'nowhere'") && Contains("continuous environments: arm"));
}

TEST_CASE("plots-run --env arm exits 1 on a spent budget, showing the matched prefix") {
  const auto result = run_command(kRun + " --env arm --agent cobyla --max-episodes 30");
  CHECK(result.exit_code == 1);
  CHECK_THAT(result.output, Contains("not learned within budget") && Contains("longest matched prefix"));
}

TEST_CASE("plots-run --list shows continuous environments and agents") {
  const auto result = run_command(kRun + " --list");
  CHECK(result.exit_code == 0);
  CHECK_THAT(result.output, Contains("continuous environments:") && Contains("arm") &&
                                Contains("continuous agents:") && Contains("cobyla-sketch") &&
                                Contains("max_backups (uint, default 40)"));
  // Listed as discrete agents are, through the same kind interface: with
  // what each reads of the demo.
  CHECK_THAT(result.output, Contains("cobyla-sketch    COBYLA seeded") &&
                                Contains("reads: + sketch + alignment") && Contains("reads: observations"));
  const std::string continuous = result.output.substr(result.output.find("continuous agents:"));
  CHECK_THAT(continuous, Contains("reads: + sketch + alignment"));
}

TEST_CASE("plots-run --check --env arm runs the continuous conformance checks") {
  const auto result = run_command(kRun + " --check --env arm");
  CHECK(result.exit_code == 0);
  CHECK_THAT(result.output, Contains("ok    deterministic") && Contains("ok    out-of-range actions refused") &&
                                Contains("conforms: all 10 checks passed"));
}

TEST_CASE("plots-run takes agent parameters for continuous agents too") {
  // Two evaluations per step cannot fit COBYLA's first model in two
  // dimensions, so the agent backs up to its limit and gives up (exit 1).
  const auto result = run_command(kRun + " --env arm --agent 'cobyla(evaluations_per_step=2,max_backups=3)' --json");
  CHECK(result.exit_code == 1);
  CHECK_THAT(result.output, Contains("\"outcome_id\": \"gave_up\"") && Contains("\"max_backups\": 3") &&
                                Contains("\"evaluations_per_step\": 2") && Contains("\"backtracks\": 3"));
}

TEST_CASE("plots-run --plot draws the paths, or says clearly why it cannot") {
  const std::string png = plots::testing::scratch_path("arm-paths.png");
  std::remove(png.c_str());
  const bool matplotlib = run_command("/usr/bin/python3 -c 'import matplotlib'").exit_code == 0;
  const auto result = run_command(kRun + " --env arm --agent cobyla-sketch --plot " + png);
  if (matplotlib) {
    CHECK(result.exit_code == 0);
    CHECK_THAT(result.output, Contains("figure       " + png));
    CHECK(is_png(png));
  } else {
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Contains("matplotlib"));
  }
  // The figure's data file is temporary.
  CHECK(!std::ifstream(png + ".data.json").good());

  const auto no_python = run_command("PLOTS_PYTHON=/nonexistent/python " + kRun + " --env arm --plot " + png);
  CHECK(no_python.exit_code == 2);
  CHECK_THAT(no_python.output, Contains("PLOTS_PYTHON is '/nonexistent/python'") && Contains("matplotlib"));
}

TEST_CASE("plots-demos checks and regenerates the arm demo") {
  const auto check = run_command(kDemos + " --env arm");
  CHECK(check.exit_code == 0);
  CHECK_THAT(check.output, Contains("ok") && Contains("arm.json"));

  const std::string directory = plots::testing::scratch_path("");
  const auto written = run_command(kDemos + " --write --env arm --out " + directory);
  CHECK(written.exit_code == 0);
  CHECK(plots::read_text_file(directory + "/arm.json") ==
        plots::read_text_file(std::string(PLOTS_SOURCE_DIR) + "/data/demos/arm.json"));
}

// Valid demos whose later observations are near 1e154 (squares overflow)
// or 1e308 (differences overflow): the arm cannot reach them, so learning
// ends "not learned" (exit 1) instead of an internal error from a NaN
// distance handed to COBYLA.
TEST_CASE("plots-run on a continuous demo with huge observation values ends not learned, not internal error") {
  for (const std::string huge : {"1e154", "-3e154", "1.5e308", "-1.7e308"}) {
    const std::string demo = write_scratch("huge-arm.json", R"({"environment": "arm", "tolerance": 0.02, "sketch": ["reach"], "alignment": [0],
      "observations": [[0.2531217932701111, 1.0508636236190796], [)" + huge + ", " + huge + "], [" + huge + ", 0]]}");
    for (const std::string agent : {"cobyla", "cobyla-sketch"}) {
      INFO(huge << " " << agent);
      const auto result = run_command(kRun + " --env arm --agent " + agent + " --demo " + demo + " --max-episodes 300");
      CHECK(result.exit_code == 1);
      CHECK_THAT(result.output, !Contains("internal error") && !Contains("nan"));
    }
  }
}

TEST_CASE("plots-run --plot: a path that cannot take the PNG is refused before learning") {
  const std::string folder = plots::testing::scratch_path("");
  for (const std::string& plot : {folder, folder + "figure.txt", folder + "no-such-dir/figure.png",
                                  std::string("/dev/full")}) {
    INFO(plot);
    const auto result = run_command(kRun + " --env arm --plot " + plot);
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Contains("--plot") && !Contains("Traceback") && !Contains("episodes"));
  }
}

TEST_CASE("plots-run --env 'arm(...)' learns the expert's demo for those parameters and reports the spec") {
  const auto result = run_command(kRun + " --env 'arm(speed_limit=1.5,bowl_radius=0.25)' --seed 1 --json");
  REQUIRE(result.exit_code == 0);
  const auto document = nlohmann::json::parse(result.output);
  CHECK(document["environment"] == "arm");
  CHECK(document["environment_spec"] == "arm(bowl_radius=0.25,speed_limit=1.5)");
  CHECK(document["environment_parameters"]["speed_limit"] == 1.5);
  CHECK(document["environment_parameters"]["forearm_length"] == 0.8);
  CHECK(document["demo"]["source"] == "<recorded arm expert>");
  for (const auto& action : document["plan"]) {
    CHECK(std::abs(action[0].get<double>()) <= 1.5);
    CHECK(std::abs(action[1].get<double>()) <= 1.5);
  }
  const auto refused = run_command(kRun + " --env 'arm(speed_limit=1)'");
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.output, Contains("arm(speed_limit=1): speed_limit 1 rad/s is below the expert plan's fastest"));
  const auto checked = run_command(kRun + " --check --env 'arm(forearm_length=0.85)'");
  CHECK(checked.exit_code == 0);
  CHECK_THAT(checked.output, Contains("conformance of arm(forearm_length=0.85)"));
  const auto listed = run_command(kRun + " --list");
  CHECK_THAT(listed.output, Contains("bowl_radius (real, default 0.3)"));
}

TEST_CASE("plots-run --env arm --save-plan writes a continuous plan file that --replay checks step by step") {
  const std::string plan = plots::testing::scratch_path("arm.plan.json");
  std::remove(plan.c_str());
  const auto saved = run_command(kRun + " --env 'arm(bowl_radius=0.25)' --seed 3 --tolerance 0.03 --save-plan " + plan);
  REQUIRE(saved.exit_code == 0);
  CHECK_THAT(saved.output, Contains("plan file    " + plan));
  nlohmann::json document = nlohmann::json::parse(plots::read_text_file(plan));
  CHECK(document["kind"] == "continuous");
  CHECK(document["environment"] == "arm(bowl_radius=0.25)");
  CHECK(document["tolerance"] == 0.03);
  CHECK(document["demo"]["origin"] == "recorded");
  CHECK(document["plan"].size() == 34);

  const auto replayed = run_command(kRun + " --replay " + plan);
  CHECK(replayed.exit_code == 0);
  CHECK_THAT(replayed.output, Contains("replay       reproduces the demonstration: 34 of 34 steps within tolerance 0.03"));

  // The elbow 0.5 rad/s off at step 12 (towards zero, within the bounds):
  // the spoon is about 0.07 m off there (0.5 x 1/6 s x 0.8 m), beyond 0.03;
  // exit 1, naming the step.
  const double elbow = document["plan"][12][1].get<double>();
  document["plan"][12][1] = elbow > 0 ? elbow - 0.5 : elbow + 0.5;
  const std::string tampered = write_scratch("arm-tampered.plan.json", document.dump(2));
  const auto diverged = run_command(kRun + " --replay " + tampered);
  CHECK(diverged.exit_code == 1);
  CHECK_THAT(diverged.output, Contains("diverges at step 12 (action [") && Contains("after 12 matching steps"));

  // A bad file names the field; a changed environment parameter too (exit 2).
  document["plan"][12] = {0.1};
  const std::string short_action = write_scratch("arm-short.plan.json", document.dump(2));
  const auto malformed = run_command(kRun + " --replay " + short_action);
  CHECK(malformed.exit_code == 2);
  CHECK_THAT(malformed.output, Contains(short_action + ": field 'plan[12]' has 1 values"));
  document = nlohmann::json::parse(plots::read_text_file(plan));
  document["environment_parameters"]["bowl_radius"] = 0.3;
  const std::string edited = write_scratch("arm-edited.plan.json", document.dump(2));
  const auto changed = run_command(kRun + " --replay " + edited);
  CHECK(changed.exit_code == 2);
  CHECK_THAT(changed.output, Contains("field 'environment_parameters.bowl_radius' is '0.3'"));
  // The kind is the environment's.
  document = nlohmann::json::parse(plots::read_text_file(plan));
  document["environment"] = "chain";
  const std::string other_kind = write_scratch("arm-as-chain.plan.json", document.dump(2));
  const auto mismatched = run_command(kRun + " --replay " + other_kind);
  CHECK(mismatched.exit_code == 2);
  CHECK_THAT(mismatched.output, Contains("field 'kind' is 'continuous' but environment 'chain' is discrete"));
}

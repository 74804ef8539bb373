// The tools against a user's simulator that misbehaves, signals a batch
// scheduler sends, outputs that cannot be written, and parameters or plan
// files that say something false: each is a clear message and a documented
// exit code, never a crash or a silent success.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "support/test_support.h"

using Catch::Contains;
using plots::testing::run_command;
using plots::testing::scratch_path;

namespace {

const std::string kRun = PLOTS_RUN_PATH;
const std::string kBench = PLOTS_BENCH_PATH;
const std::string kDemos = PLOTS_DEMOS_PATH;

std::string misbehaving() { return plots::testing::test_plugin("misbehaving_plugin"); }

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::size_t lines_in(const std::string& path) {
  const std::string text = read_file(path);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// `command` with its standard output on /dev/full (a disk with no space
// left) and its standard error captured.
plots::testing::CommandResult with_full_stdout(const std::string& command) {
  return run_command("( " + command + " >/dev/full )");
}

}  // namespace

TEST_CASE("a plugin factory that returns a null pointer is an environment error naming the plugin, in every tool") {
  const std::string message = "plugin '" + misbehaving() + "': environment 'null-factory': the factory returned no environment";
  const auto run = run_command(kRun + " --plugin " + misbehaving() + " --env null-factory --agent bps");
  CHECK(run.exit_code == 3);
  CHECK_THAT(run.output, Contains(message));
  const auto bench = run_command(kBench + " --plugin " + misbehaving() + " --envs null-factory --agents bps --seeds 1");
  CHECK(bench.exit_code == 3);
  CHECK_THAT(bench.output, Contains(message));
  const auto check = run_command(kRun + " --plugin " + misbehaving() + " --check --env null-factory");
  CHECK(check.exit_code == 3);
  CHECK_THAT(check.output, Contains("the factory returned no environment"));
}

TEST_CASE("a step that throws something not a std::exception is an environment error, not std::terminate") {
  const auto run = run_command(kRun + " --plugin " + misbehaving() + " --env throws-int --agent bps");
  CHECK(run.exit_code == 3);
  CHECK_THAT(run.output, Contains("environment error: episode 1, step 0") &&
                             Contains("step() threw an exception that is not a std::exception"));
  const auto bench = run_command(kBench + " --plugin " + misbehaving() + " --envs throws-int --agents bps --seeds 2");
  CHECK(bench.exit_code == 3);
  CHECK_THAT(bench.output, Contains("step() threw an exception that is not a std::exception"));
}

TEST_CASE("plots-run --list escapes the control characters of a plugin's description") {
  const auto listed = run_command(kRun + " --plugin " + misbehaving() + " --list");
  CHECK(listed.exit_code == 0);
  CHECK_THAT(listed.output, Contains("escape-description") && Contains("\\u001b[2J\\u001b]0;owned\\u0007red \\u009b31m text"));
  CHECK(listed.output.find('\x1b') == std::string::npos);
  CHECK(listed.output.find('\x07') == std::string::npos);
  CHECK(listed.output.find("\xc2\x9b") == std::string::npos);
}

TEST_CASE("SIGTERM and SIGHUP stop plots-run like Ctrl-C: the result is reported, exit 1") {
  // The policy-gradient baseline on a 1000-step chain with a budget of 10^9
  // episodes runs far longer than the two seconds after which the signal
  // arrives, and starts (records the demo, installs the handler) in a few
  // milliseconds, so a loaded machine does not deliver the signal first.
  for (const std::string signal : {"TERM", "HUP"}) {
    INFO(signal);
    const auto stopped = run_command("timeout --preserve-status -s " + signal + " 2 " + kRun +
                                     " --env 'chain(horizon=1000)' --agent pg --max-episodes 1000000000");
    CHECK(stopped.exit_code == 1);
    CHECK_THAT(stopped.output, Contains("SIG" + signal + ": stopping") &&
                                   Contains("result       stopped before it was learned"));
  }
}

TEST_CASE("plots-bench: SIGTERM keeps the finished runs, a second one ends at once and still writes them") {
  const std::string csv = scratch_path("bench_terminated.csv");
  const std::string json = scratch_path("bench_terminated.json");
  std::remove(csv.c_str());
  std::remove(json.c_str());
  // Quick runs on a short chain, then the policy-gradient baseline on a
  // 10000-step one with a budget of 10^9 episodes: far more than the two
  // seconds after which SIGTERM arrives, which stops it between two steps.
  const auto once = run_command("timeout --preserve-status -s TERM 2 " + kBench +
                                " --envs 'chain(horizon=20),chain(horizon=10000)' --agents pg --seeds 30 --jobs 1 "
                                "--max-episodes 1000000000 --csv " + csv + " --json " + json);
  CHECK(once.exit_code == 1);
  CHECK_THAT(once.output, Contains("SIGTERM: stopping") && Contains("interrupted: "));
  const nlohmann::json stopped = nlohmann::json::parse(read_file(json));
  CHECK(stopped["complete"] == false);
  CHECK(stopped["runs"].size() < 60);
  CHECK(lines_in(csv) == 1 + stopped["runs"].size());

  // Two quick runs, then one whose environment hangs inside step() (in
  // this process: --isolate off), where no stop token is read: the first
  // SIGTERM cannot end it, the second ends the benchmark at once, writing
  // the two finished runs.
  std::remove(csv.c_str());
  std::remove(json.c_str());
  const std::string script = scratch_path("terminate_twice.sh");
  std::ofstream(script) << kBench << " --plugin " << plots::testing::test_plugin("crashing_plugin")
                        << " --envs misbehaving-good,misbehaving-hang --agents bps --seeds 2 --jobs 1 --isolate off "
                        << "--csv " << csv << " --json " << json << " &\n"
                        << "pid=$!\nsleep 2\nkill -TERM $pid\nsleep 1\nkill -TERM $pid\nwait $pid\n";
  const auto twice = run_command("sh " + script);
  CHECK(twice.exit_code == 1);
  CHECK_THAT(twice.output, Contains("interrupted: 2 of 4 runs finished"));
  const nlohmann::json document = nlohmann::json::parse(read_file(json));
  CHECK(document["complete"] == false);
  CHECK(document["runs"].size() == 2);
  CHECK(lines_in(csv) == 3);
}

TEST_CASE("a standard output that cannot be written is exit 2 with a message, in every mode of every tool") {
  const std::string plan = scratch_path("full_stdout.plan.json");
  REQUIRE(run_command(kRun + " --env chain --agent bps --quiet --save-plan " + plan).exit_code == 0);
  for (const std::string& command :
       {kRun + " --env chain --agent bps --json", kRun + " --env chain --agent bps", kRun + " --list",
        kRun + " --replay " + plan, kRun + " --check --env chain", kRun + " --help",
        kBench + " --envs chain --agents bps --seeds 1", kDemos + " --env chain"}) {
    INFO(command);
    const auto result = with_full_stdout(command);
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Contains("cannot write to standard output"));
  }
}

TEST_CASE("empty output paths, empty lists and colliding outputs are refused before any run") {
  struct Case {
    std::string command;
    std::string message;
  };
  const std::string demo = scratch_path("collide-demo.json");
  std::ofstream(demo) << read_file(std::string(PLOTS_SOURCE_DIR) + "/data/demos/chain.json");
  const std::string csv = scratch_path("collide.csv");
  const std::string via_parent = scratch_path("../tmp/collide.csv");
  const std::vector<Case> cases = {
      {kRun + " --env chain --save-plan ''", "--save-plan: empty file name"},
      {kRun + " --env chain --agent ''", "--agent: empty value"},
      {kBench + " --envs ''", "--envs: empty value"},
      {kBench + " --envs chain --csv ''", "--csv: empty file name"},
      {kBench + " --envs chain --csv " + csv + " --json " + csv, "--json and --csv name the same file"},
      {kBench + " --envs chain --csv " + csv + " --jsonl " + via_parent, "--jsonl and --csv name the same file"},
      {kRun + " --env chain --demo " + demo + " --save-plan " + demo, "--save-plan and --demo name the same file"},
  };
  for (const Case& c : cases) {
    INFO(c.command);
    const auto result = run_command(c.command);
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Contains(c.message) && !Contains("runs on") && !Contains("result "));
  }
  // The demonstration the plan would have replaced is untouched.
  CHECK(read_file(demo) == read_file(std::string(PLOTS_SOURCE_DIR) + "/data/demos/chain.json"));
}

TEST_CASE("plots-demos --write on an entry that records its demo on the fly writes to --out, or refuses") {
  const std::string good = plots::testing::test_plugin("good_plugin");
  const auto refused = run_command(kDemos + " --plugin " + good + " --env plugin-counter --write");
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.output, Contains("'plugin-counter' has no committed demonstration") && Contains("--out DIR"));
  const std::string out = scratch_path("demos-out");
  std::filesystem::create_directories(out);
  std::filesystem::remove(out + "/plugin-counter.json");
  const auto written = run_command(kDemos + " --plugin " + good + " --env plugin-counter --write --out " + out);
  CHECK(written.exit_code == 0);
  CHECK_THAT(written.output, Contains("wrote " + out + "/plugin-counter.json (H = 4)"));
  CHECK(plots::load_demonstration(out + "/plugin-counter.json").horizon() == 4);
  const auto checked = run_command(kDemos + " --plugin " + good + " --env plugin-counter --out " + out);
  CHECK(checked.exit_code == 0);
  CHECK_THAT(checked.output, Contains("ok     " + out + "/plugin-counter.json"));
}

TEST_CASE("a parameter without effect, or beyond what the machine can hold, is refused before anything is built") {
  struct Case {
    std::string command;
    std::string message;
  };
  std::vector<Case> cases = {
      {kRun + " --env 'chain-sketch(horizon=10000)'", "parameter 'horizon' has no effect here"},
      {kRun + " --env 'chain(min_subtask_length=3)'", "parameter 'min_subtask_length' has no effect here"},
      {kRun + " --env 'chain(alias_depth=4)'", "parameter 'alias_depth' has no effect here"},
      {kRun + " --env 'chain(actions=100000000)'", "actions = 100000000 is more than 1000000"},
      {kBench + " --envs chain --agents bps --seeds 18446744073709551615", "--seeds: 1 environments x 1 agents"},
      {kRun + " --env arm --tolerance 5e-324", "below the smallest tolerance"},
  };
#if !defined(__SANITIZE_ADDRESS__)
  // --max-memory sets the address-space limit these are held to, which an
  // ASan build leaves unset (its shadow memory needs the address space), so
  // there they would be built and run.
  cases.push_back({kRun + " --env 'chain(horizon=100000000)' --max-memory 64", "more than the"});
  cases.push_back({kBench + " --envs chain --agents bps --seeds 1000000000 --max-memory 64", "this process can hold"});
#endif
  for (const Case& c : cases) {
    INFO(c.command);
    const auto result = run_command(c.command);
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Contains(c.message));
  }
  // With the sketch emptied, the horizon is what decides.
  const auto unsketched = run_command(kRun + " --env 'chain-sketch(sketch=,horizon=12)' --agent bps");
  CHECK(unsketched.exit_code == 0);
  CHECK_THAT(unsketched.output, Contains("H = 12"));
}

TEST_CASE("plots-run --replay checks every field of a plan file against the environment it names") {
  const std::string plan = scratch_path("strict.plan.json");
  REQUIRE(run_command(kRun + " --env 'chain(horizon=20)' --agent bps --quiet --save-plan " + plan).exit_code == 0);
  const nlohmann::json saved = nlohmann::json::parse(read_file(plan));
  REQUIRE(run_command(kRun + " --replay " + plan).exit_code == 0);
  struct Case {
    std::string name;
    nlohmann::json document;
    std::string message;
  };
  std::vector<Case> cases;
  cases.push_back({"horizon -1", saved, "field 'environment_parameters.horizon' is '-1', but environment"});
  cases.back().document["environment_parameters"]["horizon"] = -1;
  cases.push_back({"an unknown parameter", saved, "field 'environment_parameters.speed'"});
  cases.back().document["environment_parameters"]["speed"] = 3;
  cases.push_back({"a missing parameter", saved, "field 'environment_parameters' lacks 'seed'"});
  cases.back().document["environment_parameters"].erase("seed");
  cases.push_back({"parameters on an environment that takes none", saved, "has no parameter 'horizon'; it takes none"});
  cases.back().document["environment"] = "island";
  cases.back().document["environment_parameters"] = {{"horizon", 20}};
  cases.push_back({"a plan name", saved, "field 'plan_names[0]'"});
  cases.back().document["plan_names"][0] = "a99";
  cases.push_back({"an action name", saved, "field 'action_names[1]' is 'b1' but environment"});
  cases.back().document["action_names"][1] = "b1";
  cases.back().document["plan_names"] = nlohmann::json::array();
  for (const auto& action : saved["plan"]) {
    cases.back().document["plan_names"].push_back(action == 1 ? "b1" : "a" + std::to_string(action.get<int>()));
  }
  cases.push_back({"an agent parameter", saved, "field 'agent_parameters.hypotheses'"});
  cases.back().document["agent_parameters"]["hypotheses"] = 3;
  for (const Case& c : cases) {
    INFO(c.name);
    const std::string tampered = scratch_path("strict-tampered.plan.json");
    std::ofstream(tampered) << c.document.dump(2);
    const auto result = run_command(kRun + " --replay " + tampered);
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Contains(tampered) && Contains(c.message));
  }
}

TEST_CASE("plots-run --replay names a changed environment, not only a hash") {
  // A plan learned on chain(horizon=20) whose file now names chain(horizon=21):
  // its parameters agree with the spec, but the recorded demonstration differs.
  const std::string plan = scratch_path("changed.plan.json");
  REQUIRE(run_command(kRun + " --env 'chain(horizon=20)' --agent bps --quiet --save-plan " + plan).exit_code == 0);
  nlohmann::json document = nlohmann::json::parse(read_file(plan));
  document["environment"] = "chain(horizon=21)";
  document["environment_parameters"]["horizon"] = 21;
  const std::string changed = scratch_path("changed-tampered.plan.json");
  std::ofstream(changed) << document.dump(2);
  const auto result = run_command(kRun + " --replay " + changed);
  CHECK(result.exit_code == 2);
  CHECK_THAT(result.output, Contains("environment 'chain(horizon=21)' has changed since the plan was saved") &&
                                Contains("H = 21") && Contains("20 actions"));
}

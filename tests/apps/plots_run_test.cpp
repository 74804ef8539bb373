// plots-run as a user runs it: output, exit codes, and clear errors on bad input.
#include <catch2/catch.hpp>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/test_support.h"

using plots::testing::run_command;
using Catch::Contains;

namespace {
const std::string kRun = PLOTS_RUN_PATH;

std::string write_scratch(const std::string& name, const std::string& text) {
  const std::string path = plots::testing::scratch_path(name);
  std::ofstream(path) << text;
  return path;
}
}  // namespace

TEST_CASE("plots-run learns a registered demo and prints a summary") {
  const auto result = run_command(kRun + " --env chain --agent bps --seed 3");
  CHECK(result.exit_code == 0);
  CHECK_THAT(result.output, Contains("environment  chain (H = 60") && Contains("agent        bps (seed 3)") &&
                                Contains("result       learned") && Contains("episodes") && Contains("plan (60 actions)"));
}

TEST_CASE("plots-run prints at most 500 actions of a long plan and says how many more there are") {
  const auto result = run_command(kRun + " --env 'chain(horizon=2000,actions=2)' --agent bps --seed 1");
  CHECK(result.exit_code == 0);
  CHECK_THAT(result.output, Contains("plan (2000 actions)") &&
                                Contains("... and 1500 more (--save-plan FILE or --json prints them all)"));
  const auto short_plan = run_command(kRun + " --env chain --agent bps --seed 1");
  CHECK_THAT(short_plan.output, !Contains("more (--save-plan"));
}

TEST_CASE("plots-run --json prints the LearnResult") {
  const auto result = run_command(kRun + " --env chain --agent bps --json");
  CHECK(result.exit_code == 0);
  CHECK_THAT(result.output, Contains("\"outcome\": \"learned\"") && Contains("\"plan_length\": 60"));
}

TEST_CASE("plots-run exits 1 when the budget runs out, showing the matched prefix") {
  const auto result = run_command(kRun + " --env chain --agent bps --max-episodes 5");
  CHECK(result.exit_code == 1);
  CHECK_THAT(result.output, Contains("not learned within budget") && Contains("longest matched prefix"));
}

TEST_CASE("plots-run --list names environments and agents") {
  const auto result = run_command(kRun + " --list");
  CHECK(result.exit_code == 0);
  CHECK_THAT(result.output, Contains("environments:") && Contains("chain") && Contains("agents:") && Contains("bps"));
}

TEST_CASE("plots-run --help shows examples and exit codes") {
  const auto result = run_command(kRun + " --help");
  CHECK(result.exit_code == 0);
  CHECK_THAT(result.output, Contains("Examples:") && Contains("Exit codes"));
}

TEST_CASE("plots-run refuses bad input with exit code 2 and a clear message") {
  auto unknown_env = run_command(kRun + " --env nowhere");
  CHECK(unknown_env.exit_code == 2);
  CHECK_THAT(unknown_env.output, Contains("unknown environment 'nowhere'") && Contains("chain"));

  auto unknown_agent = run_command(kRun + " --env chain --agent psychic");
  CHECK(unknown_agent.exit_code == 2);
  CHECK_THAT(unknown_agent.output, Contains("unknown agent 'psychic'") && Contains("bps"));

  auto bad_flag = run_command(kRun + " --frobnicate");
  CHECK(bad_flag.exit_code == 2);

  auto bad_number = run_command(kRun + " --env chain --max-episodes lots");
  CHECK(bad_number.exit_code == 2);

  auto missing = run_command(kRun + " --env chain --demo /nonexistent/demo.json");
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.output, Contains("/nonexistent/demo.json"));

  const std::string malformed = write_scratch("malformed.json", "{\"environment\": \"chain\", ");
  auto bad_json = run_command(kRun + " --env chain --demo " + malformed);
  CHECK(bad_json.exit_code == 2);
  CHECK_THAT(bad_json.output, Contains(malformed) && Contains("malformed JSON"));

  const std::string other_env = write_scratch("other.json", R"({"environment": "gem", "observations": [[0], [1]]})");
  auto mismatch = run_command(kRun + " --env chain --demo " + other_env);
  CHECK(mismatch.exit_code == 2);
  CHECK_THAT(mismatch.output, Contains("'environment' is 'gem' but --env is 'chain'"));

  const std::string shifted = write_scratch("shifted.json", R"({"environment": "chain", "observations": [[4], [5]]})");
  auto wrong_start = run_command(kRun + " --env chain --demo " + shifted);
  CHECK(wrong_start.exit_code == 2);
  CHECK_THAT(wrong_start.output, Contains("not the initial observation"));
}

TEST_CASE("plots-run reports a demo no plan reproduces with exit code 1") {
  // The chain never returns to observation 0 after the first step.
  const std::string impossible = write_scratch("impossible.json", R"({"environment": "chain", "observations": [[0], [0]]})");
  const auto result = run_command(kRun + " --env chain --demo " + impossible);
  CHECK(result.exit_code == 1);
  CHECK_THAT(result.output, Contains("no plan reproduces this demonstration"));
}

TEST_CASE("plots-run takes environment and agent parameters, and refuses those that do not apply") {
  const auto chain = run_command(kRun + " --env 'chain(horizon=500,actions=3)' --agent bps --json");
  CHECK(chain.exit_code == 0);
  CHECK_THAT(chain.output, Contains("\"horizon\": 500") && Contains("\"plan_length\": 500") &&
                               Contains("\"environment_parameters\": {") && Contains("\"actions\": 3") &&
                               Contains("<recorded chain(actions=3,horizon=500) expert>"));

  const auto sketch = run_command(kRun + " --env island --agent 'sketch(hypotheses=3)' --json");
  CHECK(sketch.exit_code == 0);
  CHECK_THAT(sketch.output, Contains("\"agent_parameters\": {\n    \"hypotheses\": 3"));
  const auto flag = run_command(kRun + " --env island --agent sketch --hypotheses 3 --json");
  CHECK(flag.exit_code == 0);
  CHECK_THAT(flag.output, Contains("\"hypotheses\": 3"));

  const auto not_applicable = run_command(kRun + " --env chain --agent bps --hypotheses 5");
  CHECK(not_applicable.exit_code == 2);
  CHECK_THAT(not_applicable.output, Contains("agent 'bps' has no parameter 'hypotheses'; valid parameters: none"));
  const auto bad_key = run_command(kRun + " --env 'chain(horizn=5)'");
  CHECK(bad_key.exit_code == 2);
  CHECK_THAT(bad_key.output, Contains("environment 'chain' has no parameter 'horizn'") &&
                                 Contains("horizon (uint, default 60)"));
  const auto bad_value = run_command(kRun + " --env 'chain(horizon=-3)'");
  CHECK(bad_value.exit_code == 2);
  CHECK_THAT(bad_value.output, Contains("must be a non-negative whole number, got '-3'"));
  const auto none = run_command(kRun + " --env 'island(size=3)'");
  CHECK(none.exit_code == 2);
  CHECK_THAT(none.output, Contains("environment 'island' takes no parameters"));
}

TEST_CASE("plots-run --list shows every entry's parameters with types and defaults") {
  const auto result = run_command(kRun + " --list");
  CHECK(result.exit_code == 0);
  CHECK_THAT(result.output, Contains("horizon (uint, default 60)") && Contains("alias_every (uint, default 10)") &&
                                Contains("sketch (string, default b1.b2.b1.b3.b1.b2.b1.b3.b1.b2)") &&
                                Contains("hypotheses (uint, default 8)"));
}

TEST_CASE("plots-run --jsonl prints the result on one line") {
  const auto result = run_command(kRun + " --env chain --agent bps --jsonl");
  CHECK(result.exit_code == 0);
  REQUIRE(!result.output.empty());
  CHECK(result.output.find('\n') == result.output.size() - 1);
  const nlohmann::json document = nlohmann::json::parse(result.output);
  CHECK(document["outcome_id"] == "learned");
  CHECK(document["demo"]["sha256"].get<std::string>().size() == 64);
  CHECK(document["max_episodes"] == 100000);
  CHECK(run_command(kRun + " --env chain --json --jsonl").exit_code == 2);
}

TEST_CASE("plots-run --save-plan writes a plan file that --replay checks step by step") {
  const std::string plan = plots::testing::scratch_path("island.plan.json");
  std::remove(plan.c_str());
  const auto saved = run_command(kRun + " --env island --agent sketch --seed 4 --save-plan " + plan);
  REQUIRE(saved.exit_code == 0);
  CHECK_THAT(saved.output, Contains("plan file    " + plan));
  nlohmann::json document = nlohmann::json::parse(plots::read_text_file(plan));
  CHECK(document["environment"] == "island");
  CHECK(document["agent"] == "sketch");
  CHECK(document["seed"] == 4);
  CHECK(document["demo"]["origin"] == "committed");
  CHECK(document["plan"].size() == 67);
  CHECK(document["plan_names"][0] == document["action_names"][document["plan"][0].get<int>()]);

  const auto replayed = run_command(kRun + " --replay " + plan);
  CHECK(replayed.exit_code == 0);
  CHECK_THAT(replayed.output, Contains("replay       reproduces the demonstration: 67 of 67 steps"));

  // One wrong action: the replay says where it diverges, exit 1.
  const int first = document["plan"][10].get<int>();
  document["plan"][10] = (first + 1) % 5;
  document["plan_names"][10] = document["action_names"][(first + 1) % 5];  // kept consistent: else refused, exit 2
  const std::string tampered = write_scratch("island-tampered.plan.json", document.dump(2));
  const auto diverged = run_command(kRun + " --replay " + tampered);
  CHECK(diverged.exit_code == 1);
  CHECK_THAT(diverged.output, Contains("diverges at step 10"));

  // A malformed plan file is a usage error naming the file.
  const std::string broken = write_scratch("broken.plan.json", R"({"format": "plots-plan", "format_version": 1})");
  const auto malformed = run_command(kRun + " --replay " + broken);
  CHECK(malformed.exit_code == 2);
  CHECK_THAT(malformed.output, Contains(broken + ": field 'environment' is missing"));

  // Nothing is saved for a run that did not learn.
  const std::string unsaved = plots::testing::scratch_path("unsaved.plan.json");
  std::remove(unsaved.c_str());
  const auto budget = run_command(kRun + " --env chain --agent bps --max-episodes 3 --save-plan " + unsaved);
  CHECK(budget.exit_code == 1);
  CHECK_THAT(budget.output, Contains("nothing saved"));
  CHECK(!std::ifstream(unsaved).good());
}

TEST_CASE("plots-run --replay refuses a plan whose demonstration changed (SHA-256 mismatch)") {
  const std::string demo = plots::testing::scratch_path("chain-copy.json");
  const std::string committed = plots::read_text_file(std::string(PLOTS_SOURCE_DIR) + "/data/demos/chain.json");
  write_scratch("chain-copy.json", committed);
  const std::string plan = plots::testing::scratch_path("chain-copy.plan.json");
  REQUIRE(run_command(kRun + " --env chain --demo " + demo + " --save-plan " + plan).exit_code == 0);
  CHECK(nlohmann::json::parse(plots::read_text_file(plan))["demo"]["origin"] == "file");
  CHECK(run_command(kRun + " --replay " + plan).exit_code == 0);
  // The same observations, written differently: another file, another hash.
  write_scratch("chain-copy.json", committed + "\n");
  const auto changed = run_command(kRun + " --replay " + plan);
  CHECK(changed.exit_code == 2);
  CHECK_THAT(changed.output, Contains("SHA-256") && Contains(demo) && Contains("the demonstration is not the same"));
}

TEST_CASE("plots-run --check passes a sound environment and names the check a broken one fails (exit 3)") {
  const auto island = run_command(kRun + " --check --env island");
  CHECK(island.exit_code == 0);
  CHECK_THAT(island.output, Contains("ok    deterministic") && Contains("conforms: all 12 checks passed"));
  const auto chain = run_command(kRun + " --check --env 'chain(horizon=200,alias_every=7)'");
  CHECK(chain.exit_code == 0);

  const auto broken = run_command(kRun + " --plugin " + plots::testing::test_plugin("broken_plugin") +
                                  " --check --env leaky-reset");
  CHECK(broken.exit_code == 3);
  CHECK_THAT(broken.output, Contains("FAIL  reset restores the initial state") &&
                                Contains("check 'reset restores the initial state' failed") &&
                                Contains("reset() leaves state behind"));
}

TEST_CASE("plots-run --plugin adds a plugin's entries, a bad plugin is a usage error naming it") {
  const std::string good = plots::testing::test_plugin("good_plugin");
  const auto learned = run_command(kRun + " --plugin " + good + " --env plugin-counter --agent plugin-bps");
  CHECK(learned.exit_code == 0);
  CHECK_THAT(learned.output, Contains("environment  plugin-counter (H = 4") && Contains("result       learned"));
  const auto listed = run_command(kRun + " --plugin " + good + " --list");
  CHECK_THAT(listed.output, Contains("plugin-counter") && Contains("plugin-bps"));

  const auto missing = run_command(kRun + " --plugin /nonexistent/libtea.so --list");
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.output, Contains("plugin '/nonexistent/libtea.so': no such file"));
  const std::string not_a_plugin = plots::testing::test_plugin("not_a_plugin");
  const auto wrong = run_command(kRun + " --plugin " + not_a_plugin + " --list");
  CHECK(wrong.exit_code == 2);
  CHECK_THAT(wrong.output, Contains(not_a_plugin) && Contains("not a plots plugin"));
  const auto abi = run_command(kRun + " --plugin " + plots::testing::test_plugin("wrong_abi_plugin") + " --list");
  CHECK(abi.exit_code == 2);
  CHECK_THAT(abi.output, Contains("plugin ABI version"));
  const auto clash = run_command(kRun + " --plugin " + plots::testing::test_plugin("duplicate_plugin") + " --list");
  CHECK(clash.exit_code == 2);
  CHECK_THAT(clash.output, Contains("agent 'bps' is registered twice"));
}

TEST_CASE("plots-run shows progress on a terminal, and Ctrl-C stops learning with exit 1") {
  // `script` gives plots-run a terminal; the policy-gradient baseline does
  // not learn a 100000-step chain within a budget of 10^9 episodes, so it is
  // still running after the second after which one SIGINT arrives (timeout
  // --foreground sends it to plots-run alone, as one Ctrl-C would). The
  // search agents and RMax+, linear in H, could be done first.
  const std::string interrupt = "timeout --foreground --preserve-status -s INT 1 ";
  const std::string long_chain = " --env 'chain(horizon=100000)' --agent pg --max-episodes 1000000000";
  const auto stopped = run_command("script -qec \"" + interrupt + kRun + long_chain + "\" /dev/null");
  CHECK(stopped.exit_code == 1);
  CHECK_THAT(stopped.output, Contains("episodes, ") && Contains("longest match ") && Contains("of 100000 steps,"));
  CHECK_THAT(stopped.output, Contains("result       stopped before it was learned"));
  // Without a terminal there is no progress line.
  const auto quiet = run_command(interrupt + kRun + long_chain);
  CHECK(quiet.exit_code == 1);
  CHECK(!Contains("of 100000 steps,").match(quiet.output));
}

TEST_CASE("plots-run refuses bad numbers in plain words, without DBL_MAX") {
  for (const std::string& flags : {std::string("--seed -1"), std::string("--max-episodes 99999999999999999999"),
                                   std::string("--max-episodes 0"), std::string("--seed 1.5"),
                                   std::string("--max-episodes 18446744073709551616")}) {
    INFO(flags);
    const auto result = run_command(kRun + " --env chain --agent bps " + flags);
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Contains(flags.substr(0, flags.find(' '))) && !Contains("1.79769") && !Contains("e+308"));
  }
  // The largest seed is a seed.
  CHECK(run_command(kRun + " --env chain --agent bps --quiet --seed 18446744073709551615").exit_code == 0);
}

TEST_CASE("plots-run: an option the chosen mode does not read is a usage error") {
  const auto list = run_command(kRun + " --list --env nosuch");
  CHECK(list.exit_code == 2);
  CHECK_THAT(list.output, Contains("--env does not apply to --list"));
  const auto check = run_command(kRun + " --check --env chain --agent bps");
  CHECK(check.exit_code == 2);
  CHECK_THAT(check.output, Contains("--agent does not apply to --check"));
  const auto replay = run_command(kRun + " --replay x.plan.json --seed 3");
  CHECK(replay.exit_code == 2);
  CHECK_THAT(replay.output, Contains("--seed does not apply to --replay"));
  const auto isolate = run_command(kRun + " --env arm --isolate on");
  CHECK(isolate.exit_code == 2);
  CHECK_THAT(isolate.output, Contains("--isolate does not apply to learning continuous environment 'arm'"));
  const auto empty_demo = run_command(kRun + " --env chain --demo ''");
  CHECK(empty_demo.exit_code == 2);
  CHECK_THAT(empty_demo.output, Contains("--demo: empty file name"));
}

TEST_CASE("plots-run: a refused option is told every option the mode reads") {
  // The lists as plots-run gave them when each mode kept a hand-written
  // one; the options now declare their modes, and the lists must not change.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--list --env x", "--env does not apply to --list (it reads --list, --plugin, --max-memory)"},
      {"--replay x.plan.json --seed 3",
       "--seed does not apply to --replay (it reads --replay, --demo, --quiet, --plugin, --max-memory)"},
      {"--check --env chain --agent bps",
       "--agent does not apply to --check (it reads --check, --env, --demo, --quiet, --plugin, --max-memory, "
       "--isolate, --step-timeout)"},
      {"--check --env arm --isolate on",
       "--isolate does not apply to --check of continuous environment 'arm' (it reads --check, --env, --demo, "
       "--quiet, --plugin, --max-memory)"},
      {"--env chain --agent bps --isolate on",
       "--isolate does not apply to learning discrete environment 'chain' (it reads --env, --agent, --seed, "
       "--max-episodes, --demo, --hypotheses, --json, --jsonl, --render, --quiet, --plugin, --max-memory, "
       "--save-plan)"},
      {"--env arm --isolate on",
       "--isolate does not apply to learning continuous environment 'arm' (it reads --env, --agent, --seed, "
       "--max-episodes, --demo, --hypotheses, --json, --jsonl, --render, --quiet, --plugin, --max-memory, "
       "--save-plan, --tolerance, --plot)"},
      {"--check --env chain --plot a.png", "--tolerance and --plot apply to continuous environments (arm); 'chain' is discrete"},
  };
  for (const auto& [flags, message] : cases) {
    INFO(flags);
    const auto result = run_command(kRun + " " + flags);
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Contains(message));
  }
}

TEST_CASE("plots-run: every option declares the modes that read it") {
  // An option added without its modes is an internal error (exit 3) when
  // given; each option --help lists, given to --list (which reads only
  // --plugin and --max-memory besides itself), must be refused by name.
  const auto help = run_command(kRun + " --help");
  REQUIRE(help.exit_code == 0);
  const std::set<std::string> read_by_list = {"--list", "--plugin", "--max-memory"};
  const std::map<std::string, std::string> values = {{"--isolate", "on"}};
  std::istringstream lines(help.output);
  std::size_t tried = 0;
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string flag;
    std::string type;
    words >> flag >> type;
    if (flag.rfind("--", 0) != 0 || read_by_list.count(flag)) continue;
    // "--seed UINT [1]" takes a value; "--json  print ..." does not.
    const bool takes_value = !type.empty() && std::isupper(static_cast<unsigned char>(type[0]));
    const std::string value = values.count(flag) ? values.at(flag) : "1";
    INFO(flag);
    const auto result = run_command(kRun + " --list " + flag + (takes_value ? " " + value : ""));
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Contains(flag + " does not apply to --list"));
    ++tried;
  }
  CHECK(tried >= 15);
}

TEST_CASE("plots-run: input paths that are not regular files are refused at once, naming them") {
  // Under `timeout`: a FIFO or /dev/zero once hung or filled memory.
  const std::string fifo = plots::testing::scratch_path("run-demo-fifo");
  std::remove(fifo.c_str());
  REQUIRE(run_command("mkfifo " + fifo).exit_code == 0);
  for (const std::string& path : {fifo, std::string("/dev/zero"), std::string("/dev/urandom"),
                                  std::string(PLOTS_TEST_TMP_DIR)}) {
    INFO(path);
    const auto result = run_command("timeout 60 " + kRun + " --env chain --demo " + path);
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Contains(path) && Contains("not a regular file"));
  }
}

TEST_CASE("plots-run: a task file whose recipes are /dev/zero does not hang --list, a name clash names the file") {
  namespace fs = std::filesystem;
  const fs::path data = plots::testing::scratch_path("run-data-dir");
  fs::remove_all(data);
  fs::create_directories(data / "craft" / "tasks");
  fs::copy(fs::path(PLOTS_SOURCE_DIR) / "data" / "demos", data / "demos");
  std::ofstream(data / "craft" / "tasks" / "zero.json")
      << R"({"description": "z", "recipes": "/dev/zero", "map": [], "start": {}, "expert": []})";
  const std::string env = "PLOTS_DATA_DIR=" + data.string() + " timeout 60 ";
  const auto listed = run_command(env + kRun + " --list");
  CHECK(listed.exit_code == 0);
  CHECK_THAT(listed.output, Contains("zero") && Contains("/dev/zero") && Contains("character device"));
  CHECK(run_command(env + kRun + " --env zero").exit_code == 2);

  // A task file named like a built-in environment: exit 2 naming it, not 3.
  fs::copy_file(fs::path(PLOTS_SOURCE_DIR) / "data" / "craft" / "tasks" / "island.json",
                data / "craft" / "tasks" / "chain.json");
  fs::copy_file(fs::path(PLOTS_SOURCE_DIR) / "data" / "craft" / "recipes.json", data / "craft" / "recipes.json");
  const auto clash = run_command(env + kRun + " --list");
  CHECK(clash.exit_code == 2);
  CHECK_THAT(clash.output, Contains((data / "craft" / "tasks" / "chain.json").string()) && Contains("rename the file"));
}

// The memory limit is not applied in a sanitizer build (its shadow memory
// needs the whole address space), so there is nothing to check there.
#if !defined(__SANITIZE_ADDRESS__)
TEST_CASE("plots-run --max-memory: a run that needs more stops with 'out of memory', exit 1") {
  // 4 MB of JSON holding a million observations: about 150 MiB once parsed.
  std::string text = "{\"environment\": \"chain\", \"observations\": [[0]";
  for (int i = 0; i < 1000000; ++i) text += ",[0]";
  const std::string demo = write_scratch("run-big-demo.json", text + "]}");
  const auto result = run_command(kRun + " --env chain --demo " + demo + " --max-memory 120 --quiet");
  CHECK(result.exit_code == 1);
  CHECK_THAT(result.output, Contains("out of memory") && Contains("120 MiB (--max-memory)") && !Contains("terminate"));
  // Limits at which the parsed document is freed with the limit reached:
  // nlohmann's destructor used to fail to allocate its work list there and
  // end in std::terminate (150-170 MiB for this demo); JsonDocument frees
  // it without allocating.
  for (const char* limit : {"140", "150", "160", "170", "180"}) {
    INFO("--max-memory " << limit);
    const auto near = run_command(kRun + " --env chain --demo " + demo + " --max-memory " + limit + " --quiet");
    CHECK(near.exit_code == 1);
    CHECK_THAT(near.output, Contains("out of memory") && !Contains("terminate"));
  }
  const auto refused = run_command(kRun + " --env chain --max-memory -5");
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.output, Contains("--max-memory"));
}
#endif

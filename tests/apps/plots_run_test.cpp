// plots-run as a user runs it: output, exit codes, and clear errors on bad input.
#include <catch2/catch.hpp>

#include <fstream>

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

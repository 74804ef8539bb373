// plots-bench as a user runs it, on small configurations: its table, CSV and
// JSON tell the same story, its results do not depend on --jobs, its plot is
// a PNG, and bad arguments get a clear message and exit code 2.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "support/test_support.h"

using Catch::Contains;
using plots::testing::run_command;
using plots::testing::scratch_path;

namespace {

const std::string kBench = PLOTS_BENCH_PATH;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(read_file(path));
  std::string line;
  while (std::getline(lines, line)) {
    std::vector<std::string> cells;
    std::istringstream fields(line);
    std::string cell;
    while (std::getline(fields, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

// The CSV without its last column (wall_seconds, the one column that
// depends on the machine's load rather than the seed).
std::string deterministic_part(const std::string& path) {
  std::string kept;
  for (const auto& row : read_csv(path)) {
    for (std::size_t c = 0; c + 1 < row.size(); ++c) kept += row[c] + ",";
    kept += "\n";
  }
  return kept;
}

std::string fixed1(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", value);
  return text;
}

// The table line of one environment and agent.
std::string table_row(const std::string& output, const std::string& environment, const std::string& agent) {
  std::istringstream lines(output);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string first, second;
    words >> first >> second;
    if (first == environment && second == agent) return line;
  }
  return "";
}

}  // namespace

TEST_CASE("plots-bench: the table, the CSV and the JSON agree") {
  const std::string csv = scratch_path("bench_agree.csv");
  const std::string json = scratch_path("bench_agree.json");
  const auto result =
      run_command(kBench + " --envs chain --agents bps,rmax --seeds 3 --jobs 2 --csv " + csv + " --json " + json);
  REQUIRE(result.exit_code == 0);
  CHECK_THAT(result.output, Contains("1 environments (chain) x 2 agents (bps, rmax) x 3 seeds = 6 runs") &&
                                Contains("episodes (mean ± sd)") && Contains("paper") && Contains("total wall time"));

  const auto rows = read_csv(csv);
  REQUIRE(rows.size() == 7);
  CHECK(rows[0] == std::vector<std::string>{"environment", "agent", "seed", "outcome", "episodes", "steps",
                                            "backtracks", "plan_length", "horizon", "error", "wall_seconds"});
  const nlohmann::json document = nlohmann::json::parse(read_file(json));
  REQUIRE(document["runs"].size() == 6);
  REQUIRE(document["summary"].size() == 2);

  std::map<std::string, std::vector<double>> episodes_by_agent;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto& row = rows[r];
    const auto& run = document["runs"][r - 1];
    CHECK(row[0] == "chain");
    CHECK(run["environment"] == row[0]);
    CHECK(run["agent"] == row[1]);
    CHECK(std::to_string(run["seed"].get<std::uint64_t>()) == row[2]);
    CHECK(run["outcome"] == row[3]);
    CHECK(std::to_string(run["episodes"].get<std::uint64_t>()) == row[4]);
    CHECK(std::to_string(run["steps"].get<std::uint64_t>()) == row[5]);
    CHECK(row[3] == "learned");
    CHECK(row[7] == "60");
    episodes_by_agent[row[1]].push_back(std::stod(row[4]));
  }
  for (const auto& entry : document["summary"]) {
    const std::string agent = entry["agent"];
    const auto& episodes = episodes_by_agent.at(agent);
    double mean = 0;
    for (double e : episodes) mean += e / static_cast<double>(episodes.size());
    INFO(agent);
    CHECK(entry["runs"] == 3);
    CHECK(entry["learned"] == 3);
    CHECK(entry["success_rate"] == 1.0);
    CHECK(entry["episodes_mean"].get<double>() == Approx(mean));
    CHECK(entry["paper_episodes"].is_null());  // the chain has no Table 1 row
    const std::string row = table_row(result.output, "chain", agent);
    CHECK_THAT(row, Contains("3/3") && Contains(fixed1(mean) + " ± " + fixed1(entry["episodes_sd"].get<double>())));
  }
  // RMax+ on this chain: at most 1 + H(k-1) = 241 episodes (see the baselines' tests).
  for (double e : episodes_by_agent.at("rmax")) CHECK(e <= 241);
}

TEST_CASE("plots-bench: 1 and 4 jobs give the same CSV, wall time aside") {
  const std::string one = scratch_path("bench_jobs1.csv");
  const std::string four = scratch_path("bench_jobs4.csv");
  const std::string configuration = " --envs chain,chain-aliased --agents bps,rmax,ucb --seeds 4 --csv ";
  REQUIRE(run_command(kBench + configuration + one + " --jobs 1").exit_code == 0);
  REQUIRE(run_command(kBench + configuration + four + " --jobs 4").exit_code == 0);
  CHECK(read_csv(one).size() == 1 + 2 * 3 * 4);
  CHECK(deterministic_part(one) == deterministic_part(four));
}

TEST_CASE("plots-bench: the policy-gradient baselines give the same CSV on 1 and 2 jobs") {
  // Their randomness (weights, sampling, minibatches, GAIL's expert draws)
  // comes only from each run's seeded generator, so the thread a run lands
  // on changes nothing. Short budgets: the runs need not learn to compare.
  const std::string one = scratch_path("bench_neural_jobs1.csv");
  const std::string two = scratch_path("bench_neural_jobs2.csv");
  const std::string configuration =
      " --envs 'chain(horizon=6)',chain-sketch --agents gail,pg,modular --seeds 3 --max-episodes 150 --csv ";
  REQUIRE(run_command(kBench + configuration + one + " --jobs 1").exit_code == 0);
  REQUIRE(run_command(kBench + configuration + two + " --jobs 2").exit_code == 0);
  // modular needs a sketch: not run on the plain chain.
  CHECK(read_csv(one).size() == 1 + 3 * 3 + 2 * 3);
  CHECK(deterministic_part(one) == deterministic_part(two));
}

TEST_CASE("plots-bench prints the headline when a run holds plan-search and policy-gradient agents") {
  const auto both = run_command(kBench + " --envs 'chain(horizon=5)' --agents bps,pg --seeds 2 --max-episodes 2000");
  REQUIRE(both.exit_code == 0);
  CHECK_THAT(both.output, Contains("headline chain(horizon=5), reading observations only: best plan-search agent bps ") &&
                              Contains("best policy-gradient baseline pg ") && Contains("x fewer episodes"));
  const auto one_family = run_command(kBench + " --envs 'chain(horizon=5)' --agents bps,rmax --seeds 1");
  REQUIRE(one_family.exit_code == 0);
  CHECK_THAT(one_family.output, !Contains("headline"));
  // sketch reads the sketch, pg does not: no headline compares them.
  const auto levels = run_command(kBench + " --envs chain-sketch --agents sketch,pg --seeds 1 --max-episodes 200");
  REQUIRE(levels.exit_code == 0);
  CHECK_THAT(levels.output, !Contains("headline") && !Contains("best chain-sketch"));
}

TEST_CASE("plots-bench groups each environment's agents by what they read and divides by B_p") {
  const auto result = run_command(kBench + " --envs chain-sketch --agents oracle,bps,sketch,sketch-paper --seeds 2");
  REQUIRE(result.exit_code == 0);
  const std::string bps = table_row(result.output, "chain-sketch", "bps");
  const std::string sketch = table_row(result.output, "chain-sketch", "sketch");
  const std::string oracle = table_row(result.output, "chain-sketch", "oracle");
  CHECK_THAT(bps, Contains("observations"));
  CHECK_THAT(sketch, Contains("+ sketch"));
  CHECK_THAT(oracle, Contains("+ sketch + alignment"));
  // Listed by level, whatever order --agents gave.
  CHECK(result.output.find(bps) < result.output.find(sketch));
  CHECK(result.output.find(sketch) < result.output.find(oracle));
  CHECK_THAT(result.output, Contains("B_p = 1 + U_p (k - 1) / 2"));
  CHECK_THAT(result.output, Contains("best chain-sketch, reading observations + sketch: "));
  CHECK_THAT(result.output, !Contains("best chain-sketch, reading observations only"));  // bps alone
}

TEST_CASE("plots-bench: the paper's figure is shown beside ours and budgets are reported honestly") {
  // One episode cannot learn a 60-step chain: every run is censored, shown
  // as a lower bound with '+'.
  const std::string csv = scratch_path("bench_budget.csv");
  const auto result = run_command(kBench + " --envs chain --agents rmax --seeds 2 --max-episodes 1 --csv " + csv);
  REQUIRE(result.exit_code == 0);
  CHECK_THAT(table_row(result.output, "chain", "rmax"), Contains("0/2") && Contains("1.0+ ± 0.0"));
  CHECK_THAT(result.output, Contains("mean is a lower bound"));
  CHECK(read_csv(csv)[1][3] == "budget_exhausted");

  // Where a paper environment is registered, its Table 1 figure appears.
  const plots::Registry& registry = plots::Registry::builtin();
  const auto names = registry.environment_names();
  if (std::find(names.begin(), names.end(), "island") != names.end()) {
    const auto island = run_command(kBench + " --envs island --agents rmax --seeds 1 --max-episodes 1");
    REQUIRE(island.exit_code == 0);
    CHECK_THAT(table_row(island.output, "island", "rmax"), Contains("265"));
  }
}

TEST_CASE("plots-bench: by default, the environments with a Table 1 row, in the paper's order") {
  const auto result = run_command(kBench + " --agents bps --seeds 1 --max-episodes 1");
  REQUIRE(result.exit_code == 0);
  const plots::Registry& registry = plots::Registry::builtin();
  for (const std::string& name : registry.environment_names()) {
    INFO(name);
    CHECK(table_row(result.output, name, "bps").empty() == !registry.environment(name).table1.has_value());
  }
  CHECK_THAT(result.output, Contains("4 environments (island, gem, piano, cpr)"));
  // 'all' adds the rest, the fixtures included.
  const auto all = run_command(kBench + " --envs all --agents bps --seeds 1 --max-episodes 1");
  REQUIRE(all.exit_code == 0);
  CHECK(!table_row(all.output, "chain-sketch", "bps").empty());
}

TEST_CASE("plots-bench: specs with parameters, JSON Lines, and n/a decided from the agents' needs") {
  const std::string csv = scratch_path("bench_specs.csv");
  const std::string jsonl = scratch_path("bench_specs.jsonl");
  const auto result = run_command(kBench + " --envs 'chain(horizon=30,actions=3),chain-sketch(seed=4)' --agents "
                                  "bps,'sketch(hypotheses=2)' --seeds 2 --csv " + csv + " --jsonl " + jsonl);
  REQUIRE(result.exit_code == 0);
  CHECK_THAT(result.output, Contains("2 environments (chain(horizon=30,actions=3), chain-sketch(seed=4)) x 2 agents"));
  CHECK_THAT(table_row(result.output, "chain(horizon=30,actions=3)", "bps"), Contains("30") && Contains("2/2"));
  // The chain has no sketch: PLOTS-Sketch does not apply, and is not run.
  CHECK_THAT(table_row(result.output, "chain(horizon=30,actions=3)", "sketch(hypotheses=2)"), Contains("n/a"));
  CHECK_THAT(result.output, Contains("n/a: sketch(hypotheses=2) on chain(horizon=30,actions=3): agent 'sketch' cannot "
                                     "learn this demo: <recorded chain(actions=3,horizon=30) expert> has no sketch"));
  CHECK_THAT(table_row(result.output, "chain-sketch(seed=4)", "sketch(hypotheses=2)"), Contains("2/2"));
  const auto rows = read_csv(csv);
  REQUIRE(rows.size() == 1 + 3 * 2);
  CHECK(rows[1][0] == "\"chain(horizon=30");  // a spec with a comma is quoted
  std::istringstream lines(read_file(jsonl));
  std::string line;
  std::size_t count = 0;
  while (std::getline(lines, line)) {
    const nlohmann::json run = nlohmann::json::parse(line);
    CHECK(run.contains("plots_version"));
    CHECK(run["demo"]["sha256"].get<std::string>().size() == 64);
    ++count;
  }
  CHECK(count == 6);
}

TEST_CASE("plots-bench runs a plugin's environments and agents") {
  const auto result = run_command(kBench + " --plugin " + plots::testing::test_plugin("good_plugin") +
                                  " --envs plugin-counter --agents bps,plugin-bps --seeds 3");
  REQUIRE(result.exit_code == 0);
  CHECK_THAT(table_row(result.output, "plugin-counter", "plugin-bps"), Contains("3/3"));
  const auto missing = run_command(kBench + " --plugin /nonexistent/libx.so --envs chain");
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.output, Contains("plugin '/nonexistent/libx.so': no such file"));
}

TEST_CASE("plots-bench: Ctrl-C keeps the finished runs, marked incomplete, and exits 1") {
  // RMax+ learns a 100000-step chain in 400000 episodes (a fifth of a CPU
  // second or more a run), so 50 runs take far longer than the second after
  // which SIGINT arrives.
  const std::string csv = scratch_path("bench_interrupted.csv");
  const std::string json = scratch_path("bench_interrupted.json");
  std::remove(csv.c_str());
  const auto result = run_command("timeout --foreground --preserve-status -s INT 1 " + kBench +
                                  " --envs 'chain(horizon=100000)' --agents rmax --seeds 50 --max-episodes 1000000 --jobs 1 --csv " + csv +
                                  " --json " + json);
  CHECK(result.exit_code == 1);
  CHECK_THAT(result.output, Contains("interrupted: "));
  const nlohmann::json document = nlohmann::json::parse(read_file(json));
  CHECK(document["complete"] == false);
  CHECK(document["runs"].size() < 50);
  CHECK(read_csv(csv).size() == 1 + document["runs"].size());
}

TEST_CASE("plots-bench: --plot draws a PNG and keeps the curve data") {
  const std::string png = scratch_path("bench_curves.png");
  const std::string curves = scratch_path("bench_curves.curves.json");
  std::remove(png.c_str());
  std::remove(curves.c_str());
  const auto result = run_command(kBench + " --envs chain --agents bps,rmax --seeds 3 --plot " + png);
  REQUIRE(result.exit_code == 0);
  const std::string image = read_file(png);
  REQUIRE(image.size() > 8);
  CHECK(image.substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
  const nlohmann::json data = nlohmann::json::parse(read_file(curves));
  REQUIRE(data["environments"].size() == 1);
  const auto& panel = data["environments"][0];
  CHECK(panel["name"] == "chain");
  REQUIRE(panel["agents"].size() == 2);
  for (const auto& agent : panel["agents"]) {
    const auto& mean = agent["mean"];
    REQUIRE(mean.size() == data["episodes"].size());
    // A running maximum: never falls, and every run learned, so it ends at 1.
    for (std::size_t i = 1; i < mean.size(); ++i) CHECK(mean[i].get<double>() >= mean[i - 1].get<double>());
    CHECK(mean.back().get<double>() == Approx(1.0));
  }
}

TEST_CASE("plots-bench: --plot without matplotlib fails up front with a clear message") {
  // /bin/false stands for an interpreter that cannot import matplotlib.
  const auto result = run_command("PLOTS_PYTHON=/bin/false " + kBench + " --envs chain --agents bps --seeds 1 --plot " +
                                  scratch_path("never.png"));
  CHECK(result.exit_code == 2);
  CHECK_THAT(result.output, Contains("needs Python 3 with matplotlib") && Contains("/bin/false") &&
                                Contains("python3-matplotlib") && !Contains("runs on"));
}

TEST_CASE("plots-bench --help shows examples and exit codes") {
  const auto result = run_command(kBench + " --help");
  CHECK(result.exit_code == 0);
  CHECK_THAT(result.output, Contains("Examples:") && Contains("Exit codes") && Contains("--jobs"));
}

TEST_CASE("plots-bench refuses bad arguments with exit code 2 and a clear message") {
  struct Case {
    std::string arguments;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"--envs nowhere", "unknown environment 'nowhere'"},
      {"--envs chain --agents psychic", "unknown agent 'psychic'"},
      {"--envs chain,chain", "'chain' is listed twice"},
      {"--envs chain,,chain-aliased", "empty name"},
      {"--envs chain --seeds 0", "--seeds"},
      {"--envs chain --seeds lots", "--seeds"},
      {"--envs chain --jobs 0", "--jobs"},
      {"--envs chain --max-episodes -3", "--max-episodes"},
      {"--envs chain --plot curves.svg", "must name a .png file"},
      {"--envs chain --curves c.json", "only used with --plot"},
      {"--envs chain --csv /nonexistent/dir/runs.csv", "directory '/nonexistent/dir' does not exist"},
      {"--envs 'chain(horizn=3)'", "environment 'chain' has no parameter 'horizn'"},
      {"--envs chain --agents 'bps(hypotheses=3)'", "agent 'bps' has no parameter 'hypotheses'"},
      {"--envs chain --jsonl /nonexistent/dir/runs.jsonl", "does not exist"},
      {"--frobnicate", "frobnicate"},
  };
  for (const Case& c : cases) {
    INFO(c.arguments);
    const auto result = run_command(kBench + " " + c.arguments);
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Contains(c.message));
  }
}

TEST_CASE("plots-bench: an output that cannot be written is refused before any run, and a device is never replaced") {
  struct stat before {};
  REQUIRE(stat("/dev/full", &before) == 0);
  for (const std::string& flags : {std::string("--csv /dev/full"), std::string("--json /dev/null"),
                                   std::string("--jsonl ") + plots::testing::scratch_path("missing-dir/runs.jsonl"),
                                   std::string("--csv ") + plots::testing::scratch_path("")}) {
    INFO(flags);
    const auto result = run_command(kBench + " --envs chain --agents bps --seeds 1 " + flags);
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Contains(flags.substr(0, flags.find(' '))) && !Contains("runs on"));
  }
  struct stat after {};
  REQUIRE(stat("/dev/full", &after) == 0);
  CHECK(S_ISCHR(after.st_mode));
  CHECK(after.st_rdev == before.st_rdev);
}

// The benchmark engine: jobs, the pure per-run function and the thread pool
// agree run for run; summaries are the statistics of the records; a pair the
// metadata rules out is "not applicable" without running; specs with
// parameters are jobs like any other.
#include <catch2/catch.hpp>

#include <cmath>

#include <nlohmann/json.hpp>

#include "plots/benchmark.h"
#include "support/test_support.h"

using namespace plots;
using Catch::Contains;

namespace {

bool same_run(const RunRecord& a, const RunRecord& b) {
  return a.job.environment == b.job.environment && a.job.agent == b.job.agent && a.job.seed == b.job.seed &&
         a.ran == b.ran && a.outcome == b.outcome && a.episodes == b.episodes && a.steps == b.steps &&
         a.backtracks == b.backtracks && a.plan_length == b.plan_length && a.horizon == b.horizon &&
         a.curve == b.curve && a.demo_sha256 == b.demo_sha256;
}

}  // namespace

TEST_CASE("Jobs are environments x agents x seeds, environment-major") {
  const auto jobs = benchmark_jobs({"chain", "gem"}, {"bps", "rmax"}, 5, 3);
  REQUIRE(jobs.size() == 12);
  CHECK(jobs[0].environment == "chain");
  CHECK(jobs[0].agent == "bps");
  CHECK(jobs[0].seed == 5);
  CHECK(jobs[2].seed == 7);
  CHECK(jobs[3].agent == "rmax");
  CHECK(jobs[6].environment == "gem");
  CHECK_THROWS_AS(benchmark_jobs({"chain"}, {"bps"}, UINT64_MAX, 2), InputError);
}

TEST_CASE("The thread pool's records equal the pure per-run function's, on any thread count") {
  const Registry& registry = Registry::builtin();
  const auto jobs = benchmark_jobs({"chain-aliased", "chain(horizon=30,actions=3)"}, {"bps", "ucb"}, 1, 4);
  BenchmarkOptions options;
  options.max_episodes = 2000;
  options.record_curves = true;
  const std::vector<RunRecord> one = run_benchmark(registry, jobs, options, 1);
  const std::vector<RunRecord> three = run_benchmark(registry, jobs, options, 3);
  REQUIRE(one.size() == jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    INFO(jobs[i].environment << " " << jobs[i].agent << " seed " << jobs[i].seed);
    CHECK(one[i].ran);
    CHECK(same_run(one[i], three[i]));
    CHECK(same_run(one[i], run_benchmark_job(registry, jobs[i], options)));
    CHECK(one[i].curve.size() == curve_grid(options.max_episodes).size());
  }
  // The parameterised chain ran with its own horizon.
  CHECK(one.back().horizon == 30);
  CHECK(one.back().environment == "chain");
}

TEST_CASE("Summaries are the mean, sample sd, success and censoring of the records") {
  const Registry& registry = Registry::builtin();
  const auto jobs = benchmark_jobs({"chain"}, {"bps"}, 1, 5);
  BenchmarkOptions options;
  const std::vector<RunRecord> records = run_benchmark(registry, jobs, options, 2);
  const std::vector<PairSummary> summaries = summarize(records);
  REQUIRE(summaries.size() == 1);
  const PairSummary& pair = summaries[0];
  double mean = 0;
  for (const RunRecord& run : records) mean += static_cast<double>(run.episodes) / 5.0;
  double squares = 0;
  for (const RunRecord& run : records) squares += std::pow(static_cast<double>(run.episodes) - mean, 2);
  CHECK(pair.runs == 5);
  CHECK(pair.learned == 5);
  CHECK(!pair.censored);
  CHECK(pair.episodes_mean == Approx(mean));
  CHECK(pair.episodes_sd == Approx(std::sqrt(squares / 4.0)));
  CHECK(pair.horizon == 60);
  CHECK(!pair.paper);  // the chain has no Table 1 row

  // A budget of one episode censors every run.
  options.max_episodes = 1;
  const PairSummary cut = summarize(run_benchmark(registry, jobs, options, 2))[0];
  CHECK(cut.censored);
  CHECK(cut.learned == 0);
  CHECK(cut.episodes_mean == 1.0);
  CHECK_THAT(benchmark_table(Registry::builtin(), {cut}), Contains("1.0+ ± 0.0") && Contains("mean is a lower bound"));
  CHECK(!cut.information_bound);  // the plain chain's demo has no alignment
}

TEST_CASE("An agent whose needs the demo lacks is not applicable, decided from metadata without running") {
  const Registry& registry = Registry::builtin();
  const RunRecord record = run_benchmark_job(registry, BenchmarkJob{"chain", "oracle", 1}, BenchmarkOptions{});
  CHECK(!record.ran);
  REQUIRE(record.not_applicable);
  CHECK_THAT(*record.not_applicable, Contains("agent 'oracle' cannot learn this demo") && Contains("has no sketch"));
  CHECK(record.episodes == 0);
  const PairSummary pair = summarize({record})[0];
  CHECK(pair.not_applicable);
  CHECK_THAT(benchmark_table(Registry::builtin(), {pair}), Contains("n/a (see below)") && Contains("n/a: oracle on chain"));
  // The paper's figure comes with the record, from the environment's metadata.
  const RunRecord island = run_benchmark_job(registry, BenchmarkJob{"island", "rmax", 1}, BenchmarkOptions{});
  REQUIRE(island.paper);
  CHECK(island.paper->episodes == 265);
}

TEST_CASE("Default choices come from metadata: Table 1 rows and columns") {
  const Registry& registry = Registry::builtin();
  CHECK(paper_environments(registry) == std::vector<std::string>{"island", "gem", "piano", "cpr"});
  const auto all = all_environments(registry);
  CHECK(std::vector<std::string>(all.begin(), all.begin() + 4) == paper_environments(registry));
  CHECK(all.size() == registry.environment_names().size());
  CHECK(benchmark_agents(registry) ==
        std::vector<std::string>{"sketch", "sketch-paper", "nosketch", "bps", "oracle", "rmax", "ucb"});
}

TEST_CASE("Spec lists split on commas outside parentheses") {
  CHECK(split_specs("chain(horizon=9,actions=3),gem", "--envs") ==
        std::vector<std::string>{"chain(horizon=9,actions=3)", "gem"});
  CHECK(split_specs("bps", "--agents") == std::vector<std::string>{"bps"});
  CHECK_THROWS_WITH(split_specs("bps,,rmax", "--agents"), Contains("--agents: empty name"));
  CHECK_THROWS_WITH(split_specs("bps,bps", "--agents"), Contains("'bps' is listed twice"));
  CHECK_THROWS_WITH(split_specs("", "--agents"), Contains("empty name"));
}

TEST_CASE("The CSV quotes specs with commas, the JSON records provenance, JSON Lines are one run a line") {
  const Registry& registry = Registry::builtin();
  const auto jobs = benchmark_jobs({"chain(horizon=20,actions=3)"}, {"bps"}, 1, 2);
  const std::vector<RunRecord> records = run_benchmark(registry, jobs, BenchmarkOptions{}, 1);
  const std::string csv = runs_csv(records);
  CHECK_THAT(csv, Contains("\"chain(horizon=20,actions=3)\",bps,1,learned,"));

  BenchmarkSetting setting;
  setting.environments = {"chain(horizon=20,actions=3)"};
  setting.agents = {"bps"};
  setting.seeds = 2;
  const nlohmann::json document = nlohmann::json::parse(benchmark_json(setting, summarize(records), records));
  CHECK(document["plots_version"] == version());
  CHECK(document["git_commit"] == git_commit());
  CHECK(document["complete"] == true);
  const nlohmann::json& environment = document["environments"]["chain(horizon=20,actions=3)"];
  CHECK(environment["name"] == "chain");
  CHECK(environment["parameters"]["horizon"] == 20);
  CHECK(environment["parameters"]["alias_every"] == 0);  // defaults are recorded too
  CHECK(environment["demo"]["sha256"] == records[0].demo_sha256);
  CHECK(document["agents"]["bps"]["parameters"] == nlohmann::json::object());
  CHECK(document["runs"].size() == 2);

  const std::string line = run_record_json_line(records[1], 30000);
  CHECK(line.back() == '\n');
  CHECK(line.find('\n') == line.size() - 1);
  const nlohmann::json run = nlohmann::json::parse(line);
  CHECK(run["seed"] == 2);
  CHECK(run["max_episodes"] == 30000);
  CHECK(run["demo"]["source"] == "<recorded chain(actions=3,horizon=20) expert>");
  CHECK(run["environment_parameters"]["actions"] == 3);
}

TEST_CASE("A stop request leaves unstarted jobs unrun and returns the finished ones") {
  const Registry& registry = Registry::builtin();
  const auto jobs = benchmark_jobs({"chain"}, {"bps"}, 1, 50);
  StopToken stop;
  stop.request_stop();
  const std::vector<RunRecord> records = run_benchmark(registry, jobs, BenchmarkOptions{}, 2, {}, &stop);
  REQUIRE(records.size() == 50);
  for (const RunRecord& record : records) {
    CHECK(!record.ran);
    CHECK(record.job.seed >= 1);
  }
  CHECK(summarize(records)[0].runs == 0);
}

TEST_CASE("The headline compares the best plan-search and policy-gradient agents per environment and information level") {
  const Registry& registry = Registry::builtin();
  auto pair = [](const std::string& environment, const std::string& agent, double mean, bool censored) {
    PairSummary summary;
    summary.environment = environment;
    summary.agent = agent;
    summary.runs = 10;
    summary.learned = censored ? 5 : 10;
    summary.censored = censored;
    summary.episodes_mean = mean;
    return summary;
  };
  PairSummary not_run = pair("gem", "sketch", 1, false);
  not_run.not_applicable = "no sketch";
  const std::vector<PairSummary> summaries = {
      pair("island", "sketch", 90, false),     pair("island", "bps", 140, false),
      pair("island", "rmax", 60, false),       // model-based: in neither family
      pair("island", "gail", 18000, false),    pair("island", "pg(learning_rate=0.003)", 27000, true),
      pair("gem", "bps", 44, false),           pair("gem", "pg", 30000, true),
      not_run,                                 pair("cpr", "sketch", 300, false),  // no policy-gradient agent
  };
  const std::string lines = headline_lines(registry, summaries);
  // sketch reads the sketch, which gail and pg are not given: the headline
  // on island is bps's. Among the agents reading observations only, rmax
  // (model-based, in neither family) is the best agent.
  CHECK(lines ==
        "headline island, reading observations only: best plan-search agent bps 140.0 episodes, best policy-gradient "
        "baseline gail 18000.0: 129x fewer episodes\n"
        "headline gem, reading observations only: best plan-search agent bps 44.0 episodes, best policy-gradient "
        "baseline pg 30000.0+: at least 682x fewer episodes\n"
        "best island, reading observations only: rmax 60.0 episodes, next bps 140.0\n"
        "best gem, reading observations only: bps 44.0 episodes, next pg 30000.0+\n");
  CHECK(headline_lines(registry, {pair("island", "sketch", 90, false)}).empty());
  // sketch and oracle read different parts of the demo: never compared.
  CHECK(headline_lines(registry, {pair("island", "sketch", 90, false), pair("island", "oracle", 70, false)}).empty());
  CHECK(headline_lines(registry, {pair("island", "sketch", 90, false), pair("island", "sketch-paper", 70, false)}) ==
        "best island, reading observations + sketch: sketch-paper 70.0 episodes, next sketch 90.0\n");
  // auto without the alignment source is the sketch agents' peer.
  CHECK(headline_lines(registry, {pair("island", "sketch", 90, false),
                                  pair("island", "auto(sources=sketch.repeats.memory)", 80, false)}) ==
        "best island, reading observations + sketch: auto(sources=sketch.repeats.memory) 80.0 episodes, next sketch "
        "90.0\n");
}

TEST_CASE("B_p counts the steps no earlier instance of the same subtask shows") {
  SketchAnnotation structure;
  // a b a c over H = 12: one step before the first element, a = [1, 3),
  // b = [3, 6), a again [6, 8), c = [8, 12). Unseen: 1 + 2 + 3 + 0 + 4 = 10.
  structure.sketch = std::vector<std::string>{"a", "b", "a", "c"};
  structure.alignment = std::vector<std::size_t>{1, 3, 6, 8};
  CHECK(*information_bound(structure, 12, 5) == Approx(1.0 + 10 * 4 / 2.0));
  // A later instance longer than the first adds what it has beyond: a = [6, 9).
  structure.alignment = std::vector<std::size_t>{1, 3, 6, 9};
  CHECK(*information_bound(structure, 12, 5) == Approx(1.0 + (1 + 2 + 3 + 1 + 3) * 2.0));
  structure.alignment.reset();
  CHECK(!information_bound(structure, 12, 5));
  // CPR: a check of 2 steps and five cycles of 39, k = 23: 1 + 41 * 11.
  const Demonstration cpr = Registry::builtin().default_demo("cpr");
  CHECK(*information_bound(cpr.structure, cpr.horizon(), 23) == Approx(452.0));
}

// Isolation: a run whose environment segfaults, aborts, throws 42 or hangs
// is that run's record with what happened and where, and the benchmark
// completes every other run; a run that breaks the contract in-process is
// a record too; isolated runs give the same records as in-process ones;
// plots-bench and plots-run --check isolate a plugin's environments by
// default.
#include <catch2/catch.hpp>

#include <csignal>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "plots/benchmark.h"
#include "plots/conformance.h"
#include "plots/isolation.h"
#include "support/misbehaving_environments.h"
#include "support/test_support.h"

using namespace plots;
using Catch::Contains;

namespace {

Registry misbehaving_registry() {
  Registry registry = Registry::builtin();
  testing::add_misbehaving_environments(registry);
  return registry;
}

const RunRecord& record_of(const std::vector<RunRecord>& records, const std::string& environment, std::uint64_t seed) {
  for (const RunRecord& record : records) {
    if (record.job.environment == environment && record.job.seed == seed) return record;
  }
  FAIL("no record of " << environment << " seed " << seed);
  return records.front();
}

bool same_run(const RunRecord& a, const RunRecord& b) {
  return a.job.environment == b.job.environment && a.job.agent == b.job.agent && a.job.seed == b.job.seed &&
         a.ran == b.ran && a.outcome == b.outcome && a.episodes == b.episodes && a.steps == b.steps &&
         a.simulator_steps == b.simulator_steps && a.backtracks == b.backtracks && a.plan_length == b.plan_length &&
         a.horizon == b.horizon && a.curve == b.curve && a.demo_sha256 == b.demo_sha256 && a.error == b.error &&
         a.not_applicable == b.not_applicable;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

const std::string kPlugin = std::string(PLOTS_TEST_PLUGIN_DIR) + "/libcrashing_plugin.so";

}  // namespace

TEST_CASE("An isolated run's crash, abort, throw 42 or hang is its record, and the good runs complete") {
  const Registry registry = misbehaving_registry();
  BenchmarkOptions options;
  options.max_episodes = 200;
  options.isolate_all = true;
  options.isolation.step_timeout_seconds = 0.5;
  const auto jobs = benchmark_jobs({"misbehaving-good", "misbehaving-segfault", "misbehaving-abort",
                                    "misbehaving-throw", "misbehaving-hang"},
                                   {"bps"}, 1, 2);
  const std::vector<RunRecord> records = run_benchmark(registry, jobs, options, 2);
  REQUIRE(records.size() == jobs.size());
  for (std::uint64_t seed : {1, 2}) {
    const RunRecord& good = record_of(records, "misbehaving-good", seed);
    CHECK(good.ran);
    CHECK_FALSE(good.error);
    CHECK(good.outcome == Outcome::learned);

    // The ladder strikes on the step from rung 2: after the actions [1 1].
    // (Catch matchers cannot be kept in a variable: a combined one holds
    // its parts by reference.)
    const std::string where = "step 2, after the actions [1 1] (taking action ";
    const RunRecord& segfault = record_of(records, "misbehaving-segfault", seed);
    REQUIRE(segfault.error);
    CHECK_THAT(*segfault.error, Contains("killed by SIGSEGV in step() of episode") && Contains(where) && Contains("while learning"));
    const RunRecord& aborted = record_of(records, "misbehaving-abort", seed);
    REQUIRE(aborted.error);
    CHECK_THAT(*aborted.error, Contains("killed by SIGABRT in step() of episode") && Contains(where) && Contains("while learning"));
    const RunRecord& hung = record_of(records, "misbehaving-hang", seed);
    REQUIRE(hung.error);
    CHECK_THAT(*hung.error, Contains("hung: a step() call ran longer than the step time limit of 0.5 s") && Contains(where));
    // throw 42 is caught by the runner itself: a contract error with the counts so far.
    const RunRecord& thrown = record_of(records, "misbehaving-throw", seed);
    REQUIRE(thrown.error);
    CHECK_THAT(*thrown.error, Contains("threw an exception that is not a std::exception") &&
                                  Contains("step 2, after the actions [1 1], taking action ") &&
                                  Contains("longest matched prefix 2 of 4"));
    CHECK(thrown.episodes > 0);
  }
  const std::vector<PairSummary> summaries = summarize(records);
  for (const PairSummary& pair : summaries) {
    if (pair.environment == "misbehaving-good") {
      CHECK(pair.runs == 2);
      CHECK(pair.failed == 0);
    } else {
      CHECK(pair.runs == 0);
      CHECK(pair.failed == 2);
    }
  }
  CHECK_THAT(benchmark_table(registry, summaries), Contains("error: 2 runs of bps on misbehaving-segfault failed"));
  const std::string csv = runs_csv(records);
  CHECK_THAT(csv, Contains("misbehaving-segfault,bps,1,error,") && Contains("killed by SIGSEGV") &&
                      Contains("misbehaving-good,bps,1,learned,"));
}

TEST_CASE("A run that breaks the contract in-process is its record, the other runs complete") {
  const Registry registry = misbehaving_registry();
  BenchmarkOptions options;
  options.max_episodes = 200;
  const auto jobs = benchmark_jobs({"misbehaving-flaky", "misbehaving-throw", "chain"}, {"bps"}, 1, 2);
  // One thread: the flaky ladder slips on every other call in the process.
  const std::vector<RunRecord> records = run_benchmark(registry, jobs, options, 1);
  for (std::uint64_t seed : {1, 2}) {
    const RunRecord& flaky = record_of(records, "misbehaving-flaky", seed);
    REQUIRE(flaky.error);
    CHECK_THAT(*flaky.error, Contains("not deterministic"));
    CHECK(flaky.ran);
    const RunRecord& thrown = record_of(records, "misbehaving-throw", seed);
    REQUIRE(thrown.error);
    CHECK_THAT(*thrown.error, Contains("not a std::exception"));
    const RunRecord& chain = record_of(records, "chain", seed);
    CHECK(chain.outcome == Outcome::learned);
    CHECK_FALSE(chain.error);
  }
  nlohmann::json document = nlohmann::json::parse(benchmark_json({}, summarize(records), records));
  std::size_t errors = 0;
  for (const auto& run : document["runs"]) errors += run["outcome"] == "error" && run.contains("error");
  CHECK(errors == 4);
}

TEST_CASE("Isolated runs give the same records as in-process runs") {
  const Registry& registry = Registry::builtin();
  BenchmarkOptions in_process;
  in_process.max_episodes = 3000;
  in_process.record_curves = true;
  BenchmarkOptions isolated = in_process;
  isolated.isolate_all = true;
  const auto jobs = benchmark_jobs({"chain", "island", "piano"}, {"bps", "sketch", "rmax"}, 1, 3);
  const auto here = run_benchmark(registry, jobs, in_process, 2);
  const auto there = run_benchmark(registry, jobs, isolated, 2);
  REQUIRE(here.size() == there.size());
  for (std::size_t i = 0; i < here.size(); ++i) {
    INFO(here[i].job.environment << " " << here[i].job.agent << " seed " << here[i].job.seed);
    CHECK(same_run(here[i], there[i]));
    CHECK((here[i].episodes > 0 || here[i].not_applicable));
  }
}

TEST_CASE("run_isolated returns the work's answer, and names the signal and the last call when it dies") {
  const IsolatedResult answered = run_isolated([](IsolationContext&) { return std::string("forty-two"); });
  CHECK(answered.completed);
  CHECK(answered.answer == "forty-two");

  const IsolatedResult died = run_isolated([](IsolationContext& context) {
    context.send_progress("half way");
    context.watch().stage("testing");
    context.watch().entering("step()", 7, 1, 3);
    context.watch().left();
    context.watch().entering("step()", 7, 2, 5);
    std::raise(SIGSEGV);
    return std::string();
  });
  CHECK_FALSE(died.completed);
  CHECK(died.signal == SIGSEGV);
  CHECK(died.progress == "half way");
  REQUIRE(died.position);
  CHECK(died.position->actions.size() == 3);  // step 0's unknown, then 3, then 5
  CHECK_THAT(died.failure, Contains("killed by SIGSEGV in step() of episode 7, step 2") &&
                               Contains("(taking action 5), while testing"));

  const IsolatedResult thrown = run_isolated([](IsolationContext&) -> std::string { throw 42; });
  CHECK_FALSE(thrown.completed);
  CHECK(thrown.failure == "threw an exception that is not a std::exception");

  // Time between calls is not limited: only a call that does not return.
  IsolationOptions quick;
  quick.step_timeout_seconds = 0.2;
  const IsolatedResult thinking = run_isolated(
      [](IsolationContext& context) {
        context.watch().entering("step()", 1, 0, 0);
        context.watch().left();
        std::this_thread::sleep_for(std::chrono::milliseconds(600));
        return std::string("done");
      },
      quick);
  CHECK(thinking.completed);
}

TEST_CASE("The watched factory counts episodes by reset and steps from it") {
  struct Recorder final : EnvironmentWatch {
    std::vector<std::string> calls;
    void stage(const std::string&) noexcept override {}
    void entering(const char* call, std::uint64_t episode, std::size_t step, std::optional<Action> action) noexcept override {
      calls.push_back(std::string(call) + " " + std::to_string(episode) + ":" + std::to_string(step) +
                      (action ? "=" + std::to_string(*action) : ""));
    }
    void left() noexcept override {}
  } recorder;
  auto make = watch_environment([] { return std::make_unique<testing::MisbehavingLadder>(testing::Misbehaviour::none); },
                                recorder);
  auto first = make();
  auto second = make();
  first->reset();
  first->step(1);
  second->reset();
  second->step(0);
  second->step(1);
  CHECK(recorder.calls == std::vector<std::string>{"reset() 1:0", "step() 1:0=1", "reset() 2:0", "step() 2:0=0",
                                                   "step() 2:1=1"});
}

TEST_CASE("plots-bench isolates a plugin's environments by default and writes every run") {
  const std::string csv = testing::scratch_path("isolated_bench.csv");
  const std::string json = testing::scratch_path("isolated_bench.json");
  const auto result = testing::run_command(std::string(PLOTS_BENCH_PATH) + " --plugin " + kPlugin +
                                           " --envs misbehaving-good,misbehaving-segfault,misbehaving-abort,"
                                           "misbehaving-throw,misbehaving-hang --agents bps --seeds 2 --jobs 2"
                                           " --step-timeout 0.5 --max-episodes 200 --csv " +
                                           csv + " --json " + json);
  CHECK(result.exit_code == 3);
  CHECK_THAT(result.output, Contains("error: 2 runs of bps on misbehaving-segfault failed") &&
                                Contains("environment error: 8 runs failed"));
  const std::string rows = read_text(csv);
  CHECK_THAT(rows, Contains("misbehaving-good,bps,1,learned,") && Contains("misbehaving-good,bps,2,learned,") &&
                       Contains("misbehaving-segfault,bps,2,error,") && Contains("killed by SIGABRT") &&
                       Contains("hung: a step() call ran longer"));
  const nlohmann::json document = nlohmann::json::parse(read_text(json));
  CHECK(document["runs"].size() == 10);

  // --isolate off: the plugin's crash would take plots-bench down; only the
  // in-process errors remain rows.
  const auto off = testing::run_command(std::string(PLOTS_BENCH_PATH) + " --plugin " + kPlugin +
                                        " --envs misbehaving-good,misbehaving-throw --agents bps --seeds 1"
                                        " --isolate off --max-episodes 200 --csv " + csv);
  CHECK(off.exit_code == 3);
  CHECK_THAT(read_text(csv), Contains("misbehaving-good,bps,1,learned,") && Contains("misbehaving-throw,bps,1,error,"));
}

TEST_CASE("plots-run --check isolates a plugin's environment and names the check it died in") {
  const auto segfault =
      testing::run_command(std::string(PLOTS_RUN_PATH) + " --check --plugin " + kPlugin + " --env misbehaving-segfault");
  CHECK(segfault.exit_code == 3);
  CHECK_THAT(segfault.output, Contains("killed by SIGSEGV in step() of episode") && Contains("after the actions [1 1]"));
  const auto hang = testing::run_command(std::string(PLOTS_RUN_PATH) + " --check --plugin " + kPlugin +
                                         " --env misbehaving-hang --step-timeout 0.3");
  CHECK(hang.exit_code == 3);
  CHECK_THAT(hang.output, Contains("hung: a step() call ran longer than the step time limit of 0.3 s"));
  const auto good =
      testing::run_command(std::string(PLOTS_RUN_PATH) + " --check --plugin " + kPlugin + " --env misbehaving-good");
  CHECK(good.exit_code == 0);
  CHECK_THAT(good.output, Contains("conforms"));
}

TEST_CASE("check_environment_isolated reports the check a crash ended, after those that finished") {
  const auto make = [] { return std::make_unique<testing::MisbehavingLadder>(testing::Misbehaviour::abort); };
  testing::MisbehavingLadder expert(testing::Misbehaviour::none);
  const Demonstration demo = record_demonstration("abort", expert, std::vector<Action>{1, 1, 1, 1}, {});
  const ConformanceReport report = check_environment_isolated(make, &demo);
  REQUIRE_FALSE(report.passed());
  const ConformanceCheck& last = report.checks.back();
  CHECK_FALSE(last.passed);
  CHECK_THAT(last.problem, Contains("killed by SIGABRT in step() of episode") && Contains("while " + last.name));
  CHECK(report.checks.front().name == "builds");
  CHECK(report.checks.front().passed);
}

// plots::learn, the kind interface under it, and the benchmark engine over
// it: a run through the front door is the run the kind's own runner gives,
// for either kind, and the continuous kind benchmarks like any other.
#include <catch2/catch.hpp>

#include "plots/benchmark.h"
#include "plots/continuous/continuous.h"
#include "plots/continuous/learn.h"
#include "plots/continuous/registry.h"
#include "plots/learn.h"

using namespace plots;
using Catch::Contains;

namespace {

LearnRequest request_for(const std::string& environment, const std::string& agent, std::uint64_t seed) {
  LearnRequest request;
  request.environment = environment;
  request.agent = agent;
  request.runner.seed = seed;
  request.runner.record_curve = false;
  return request;
}

ContinuousLearnResult arm_run_by_hand(const Registry& registry, const std::string& agent, std::uint64_t seed) {
  const ContinuousSection& section = continuous_section(registry);
  RunnerOptions options;
  options.seed = seed;
  options.record_curve = false;
  ContinuousEpisodeRunner runner(section.environment("arm").make, section.default_demo("arm"), options);
  auto learner = section.choose_agent(agent).make();
  return runner.learn(*learner, agent);
}

}  // namespace

TEST_CASE("plots::learn gives a discrete run what the EpisodeRunner gives it") {
  const Registry& registry = builtin_with_continuous();
  const std::unique_ptr<LearnedRun> run = learn(registry, request_for("island", "sketch", 3));
  REQUIRE(run->kind() == Registry::kDiscrete);
  const auto& discrete = dynamic_cast<const DiscreteRun&>(*run);

  const EnvironmentChoice island = registry.choose_environment("island");
  RunnerOptions options;
  options.seed = 3;
  options.record_curve = false;
  EpisodeRunner runner(island.make, island.demo(), options);
  auto sketch = registry.choose_agent("sketch").make();
  const LearnResult by_hand = runner.learn(*sketch, "sketch");

  CHECK(discrete.result.outcome == by_hand.outcome);
  CHECK(discrete.result.episodes == by_hand.episodes);
  CHECK(discrete.result.steps == by_hand.steps);
  CHECK(discrete.result.plan == by_hand.plan);
  CHECK(run->plan_length() == by_hand.plan.size());
  CHECK(run->episodes_per_step().empty());
  CHECK(discrete.demo_origin == DemoOrigin::committed);
  CHECK_THAT(run->summary(), Contains("environment  island (H = 67"));
}

TEST_CASE("plots::learn runs a continuous environment through the continuous section's kind") {
  const Registry& registry = builtin_with_continuous();
  for (const std::string agent : {"cobyla", "cobyla-sketch"}) {
    const std::unique_ptr<LearnedRun> run = learn(registry, request_for("arm", agent, 2));
    REQUIRE(run->kind() == ContinuousSection::kKind);
    const ContinuousLearnResult by_hand = arm_run_by_hand(registry, agent, 2);
    const auto& continuous = dynamic_cast<const ContinuousRun&>(*run);
    CHECK(continuous.result.learned());
    CHECK(continuous.result.episodes == by_hand.episodes);
    CHECK(continuous.result.steps == by_hand.steps);
    CHECK(run->episodes_per_step() == by_hand.episodes_per_step);
    CHECK(run->report().agent == agent);
  }
}

TEST_CASE("plots::learn chooses the demo's default agent of the environment's kind") {
  const Registry& registry = builtin_with_continuous();
  CHECK(learn(registry, request_for("island", "", 1))->report().agent == "sketch");
  CHECK(learn(registry, request_for("arm", "", 1))->report().agent == "cobyla-sketch");
}

TEST_CASE("plots::learn refuses what the environment's kind cannot take, naming it") {
  const Registry& registry = builtin_with_continuous();
  LearnRequest with_tolerance = request_for("island", "sketch", 1);
  with_tolerance.tolerance = 0.1;
  CHECK_THROWS_AS(learn(registry, with_tolerance), InputError);
  CHECK_THROWS_WITH(learn(registry, with_tolerance), Contains("is discrete"));
  CHECK_THROWS_WITH(learn(registry, request_for("arm", "sketch", 1)), Contains("not a continuous one"));
  CHECK_THROWS_WITH(learn(registry, request_for("island", "cobyla", 1)), Contains("cobyla"));
  CHECK_THROWS_WITH(learn(registry, request_for("nowhere", "", 1)), Contains("unknown environment 'nowhere'"));
  LearnRequest other_demo = request_for("arm", "cobyla", 1);
  other_demo.demo_file = std::string(PLOTS_SOURCE_DIR) + "/data/demos/island.json";
  CHECK_THROWS_AS(learn(registry, other_demo), InputError);
}

TEST_CASE("The kinds a registry learns: the discrete one, and each section's") {
  std::vector<std::string> names;
  for (const EnvironmentKind* kind : learning_kinds(builtin_with_continuous())) names.push_back(kind->name());
  CHECK(names == std::vector<std::string>{"discrete", "continuous"});
  CHECK(learning_kinds(Registry::builtin()).size() == 1);
  const std::vector<ListedEntry> agents = continuous_kind().agents(builtin_with_continuous());
  REQUIRE(agents.size() == 2);
  CHECK(agents[1].name == "cobyla-sketch");
  CHECK(agents[1].reads == DemonstrationUse::alignment);  // what it needs, and so what it reads
}

TEST_CASE("The benchmark engine runs the arm like any environment, and marks agents of another kind") {
  const Registry& registry = builtin_with_continuous();
  const std::vector<BenchmarkJob> jobs = benchmark_jobs({"arm"}, {"cobyla", "cobyla-sketch", "sketch"}, 1, 2);
  BenchmarkOptions options;
  const std::vector<RunRecord> records = run_benchmark(registry, jobs, options, 2);
  REQUIRE(records.size() == 6);
  for (const RunRecord& record : records) {
    if (record.job.agent == "sketch") {
      CHECK_FALSE(record.ran);
      REQUIRE(record.not_applicable);
      CHECK_THAT(*record.not_applicable, Contains("discrete agent"));
      continue;
    }
    const ContinuousLearnResult by_hand = arm_run_by_hand(registry, record.job.agent, record.job.seed);
    CHECK(record.ran);
    CHECK(record.outcome == by_hand.outcome);
    CHECK(record.episodes == by_hand.episodes);
    CHECK(record.steps == by_hand.steps);
    CHECK(record.backtracks == by_hand.backtracks);
    CHECK(record.plan_length == by_hand.plan.size());
    CHECK(record.episodes_per_step == by_hand.episodes_per_step);
    CHECK_FALSE(record.information_bound);  // real-valued actions: no B_p
  }
  // The table groups the agents by what they read, as for a discrete environment.
  const std::string table = benchmark_table(registry, summarize(records));
  CHECK_THAT(table, Contains("cobyla-sketch  + sketch + alignment"));
}

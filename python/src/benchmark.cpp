// The benchmark engine from Python, under plots.bench (python/plots/sweep.py):
// the jobs of a benchmark in plots-bench's order, one job where it is called
// (an executor's worker), or many on the library's thread pool.
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "bindings.h"
#include "plots/benchmark.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace plots::python {

namespace {

std::string record_line(const RunRecord& record, std::uint64_t max_episodes) {
  return run_record_json_line(record, max_episodes);
}

// The records' JSON lines (or, for a run that did not happen, nullopt and
// the reason), in job order.
using RecordOutcome = std::pair<std::optional<std::string>, std::optional<std::string>>;

RecordOutcome record_outcome(const RunRecord& record, std::uint64_t max_episodes) {
  if (!record.ran) return {std::nullopt, record.not_applicable.value_or("not run")};
  return {record_line(record, max_episodes), std::nullopt};
}

RecordOutcome bench_job(const std::string& environment, const std::string& agent, std::uint64_t seed,
                        std::uint64_t max_episodes) {
  BenchmarkOptions options;
  options.max_episodes = max_episodes;
  const BenchmarkJob job{environment, agent, seed};
  RunRecord record = [&] {
    nb::gil_scoped_release release;
    return run_benchmark_job(module_registry(), job, options);
  }();
  return record_outcome(record, max_episodes);
}

std::vector<RecordOutcome> bench_jobs(const std::vector<std::tuple<std::string, std::string, std::uint64_t>>& jobs,
                                      std::uint64_t max_episodes, unsigned threads) {
  BenchmarkOptions options;
  options.max_episodes = max_episodes;
  std::vector<BenchmarkJob> list;
  for (const auto& [environment, agent, seed] : jobs) list.push_back({environment, agent, seed});
  std::vector<RunRecord> records;
  {
    nb::gil_scoped_release release;
    records = run_benchmark(module_registry(), list, options, threads);
  }
  std::vector<RecordOutcome> outcomes;
  for (const RunRecord& record : records) outcomes.push_back(record_outcome(record, max_episodes));
  return outcomes;
}

}  // namespace

void init_benchmark(nb::module_& m) {
  m.def(
      "benchmark_jobs",
      [](const std::vector<std::string>& environments, const std::vector<std::string>& agents,
         std::uint64_t first_seed, std::uint64_t seeds) {
        std::vector<std::tuple<std::string, std::string, std::uint64_t>> jobs;
        for (const BenchmarkJob& job : benchmark_jobs(environments, agents, first_seed, seeds)) {
          jobs.emplace_back(job.environment, job.agent, job.seed);
        }
        return jobs;
      },
      "environments"_a, "agents"_a, "first_seed"_a, "seeds"_a,
      "The (environment, agent, seed) jobs of a benchmark, environment-major, as plots-bench orders them.");
  m.def("bench_job", &bench_job, "environment"_a, "agent"_a, "seed"_a, "max_episodes"_a,
        "Runs one benchmark job; returns (JSON line as plots-bench --jsonl writes it, None) or (None, why it did "
        "not run).");
  m.def("bench_jobs", &bench_jobs, "jobs"_a, "max_episodes"_a, "threads"_a,
        "Runs benchmark jobs on the library's thread pool, GIL released; results in job order.");
  m.def("paper_environments", [] { return paper_environments(module_registry()); },
        "Environments with a row in the paper's Table 1, in row order.");
  m.def("benchmark_agents", [] { return benchmark_agents(module_registry()); },
        "Every discrete agent, the paper's columns first.");
  m.def("split_specs", &split_specs, "text"_a, "what"_a = "specs");
}

}  // namespace plots::python

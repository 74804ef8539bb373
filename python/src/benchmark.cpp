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

// A record's JSON line, or for a run that did not happen, nullopt and the
// reason it did not apply (nullopt too for a job stopped before it ran).
using RecordOutcome = std::pair<std::optional<std::string>, std::optional<std::string>>;

RecordOutcome record_outcome(const RunRecord& record, std::uint64_t max_episodes) {
  if (!record.ran) return {std::nullopt, record.not_applicable};
  return {record_line(record, max_episodes), std::nullopt};
}

RecordOutcome bench_job(const std::string& environment, const std::string& agent, std::uint64_t seed,
                        std::uint64_t max_episodes) {
  const ForgettingKeptPythonError forgetting;  // a Python component's exception is the record's error
  BenchmarkOptions options;
  options.max_episodes = max_episodes;
  const BenchmarkJob job{environment, agent, seed};
  RunRecord record = [&] {
    nb::gil_scoped_release release;
    return run_benchmark_job(module_registry(), job, options);
  }();
  return record_outcome(record, max_episodes);
}

// Runs the jobs on the engine's threads with the GIL released. The engine's
// progress callback (on this thread, every 200 ms) takes the GIL to call
// `progress(finished, total)` and to look for a pending signal: Ctrl-C (or
// an exception `progress` raises) stops the engine from starting more jobs.
// Returns the outcomes in job order (a job never run: neither a line nor a
// reason) and the exception that stopped the benchmark, or None.
std::pair<std::vector<RecordOutcome>, nb::object> bench_jobs(
    const std::vector<std::tuple<std::string, std::string, std::uint64_t>>& jobs, std::uint64_t max_episodes,
    unsigned threads, const nb::object& progress) {
  const ForgettingKeptPythonError forgetting;
  BenchmarkOptions options;
  options.max_episodes = max_episodes;
  std::vector<BenchmarkJob> list;
  for (const auto& [environment, agent, seed] : jobs) list.push_back({environment, agent, seed});
  StopToken stop;
  std::optional<nb::python_error> raised;
  auto on_progress = [&](std::size_t finished, std::size_t total) {
    nb::gil_scoped_acquire gil;
    if (raised) return;
    try {
      if (!progress.is_none()) progress(finished, total);
      if (PyErr_CheckSignals() != 0) throw nb::python_error();
    } catch (nb::python_error& error) {
      raised.emplace(std::move(error));
      stop.request_stop();
    }
  };
  std::vector<RunRecord> records;
  {
    nb::gil_scoped_release release;
    records = run_benchmark(module_registry(), list, options, threads, on_progress, &stop);
  }
  std::vector<RecordOutcome> outcomes;
  for (const RunRecord& record : records) outcomes.push_back(record_outcome(record, max_episodes));
  nb::object exception = raised ? nb::borrow(raised->value()) : nb::none();
  return {std::move(outcomes), exception};
}

Outcome outcome_of(const std::string& id) {
  for (Outcome outcome : {Outcome::learned, Outcome::budget_exhausted, Outcome::no_plan_exists, Outcome::gave_up,
                          Outcome::stopped, Outcome::memory_limit}) {
    if (outcome_id(outcome) == id) return outcome;
  }
  throw InputError("rows: outcome '" + id + "' is not one plots.bench writes");
}

// plots-bench's table (and headline lines) of rows plots.bench returned,
// from any executor: each row becomes the engine's record again, its
// provenance (Table 1's figure, B_p) from the registry as the engine finds
// it, its counts from the row.
std::string bench_table(const nb::list& rows) {
  std::vector<RunRecord> records;
  for (nb::handle item : rows) {
    if (!nb::isinstance<nb::dict>(item) || !nb::cast<nb::dict>(item).contains("environment_spec")) {
      throw InputError("rows: " + nb::cast<std::string>(nb::repr(item)) + " is not a row plots.bench returned");
    }
    const nb::dict row = nb::cast<nb::dict>(item);
    const BenchmarkJob job{nb::cast<std::string>(row["environment_spec"]), nb::cast<std::string>(row["agent_spec"]),
                           nb::cast<std::uint64_t>(row["seed"])};
    RunRecord record = job_record(module_registry(), job);
    const std::string outcome = nb::cast<std::string>(row["outcome"]);
    if (outcome == "not_applicable") {
      record.not_applicable = nb::cast<std::string>(row["not_applicable"]);
    } else {
      record.ran = true;
      if (outcome == "error") {
        record.error = row.contains("error") ? nb::cast<std::string>(row["error"]) : std::string("error");
      } else {
        record.outcome = outcome_of(outcome);
      }
      record.episodes = nb::cast<std::uint64_t>(row["episodes"]);
      record.steps = nb::cast<std::uint64_t>(row["steps"]);
      record.wall_seconds = nb::cast<double>(row["wall_seconds"]);
    }
    records.push_back(std::move(record));
  }
  const std::vector<PairSummary> summaries = summarize(records);
  return benchmark_table(module_registry(), summaries) + headline_lines(module_registry(), summaries);
}

}  // namespace

void init_benchmark(nb::module_& m) {
  m.def("bench_table", &bench_table, "rows"_a,
        "plots-bench's table of plots.bench's rows: within each environment the agents grouped by what they read "
        "of the demonstration, with the headline lines.");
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
  m.def("bench_jobs", &bench_jobs, "jobs"_a, "max_episodes"_a, "threads"_a, "progress"_a = nb::none(),
        "Runs benchmark jobs on the library's thread pool, GIL released; returns the outcomes in job order (a "
        "job that never ran: (None, None)) and the exception (KeyboardInterrupt, or one progress(finished, "
        "total) raised) that stopped it, or None.");
  m.def("paper_environments", [] { return paper_environments(module_registry()); },
        "Environments with a row in the paper's Table 1, in row order.");
  m.def("benchmark_agents", [] { return benchmark_agents(module_registry()); },
        "Every discrete agent, the paper's columns first.");
  m.def("split_specs", &split_specs, "text"_a, "what"_a = "specs");
}

}  // namespace plots::python

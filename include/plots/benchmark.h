// The benchmark engine behind plots-bench (the paper's Table 1), usable on
// any Registry. A benchmark is a list of jobs (environment spec x agent spec
// x seed); each job is one learning run whose record depends on the job
// alone, never on the thread or the machine that ran it (wall time aside),
// so jobs can be mapped over any executor: run_benchmark's thread pool, or
// one's own (run_benchmark_job is a pure function of the registry and the
// job). summarize() turns records into one summary per (environment, agent)
// pair: mean and sample standard deviation of episodes, success rate,
// censoring (runs cut by the budget make the mean a lower bound), learning
// curves. The writers give the table plots-bench prints, its CSV, JSON and
// JSON Lines, and the curve data its plot script draws.
//
// A run whose environment breaks its contract (it throws, is found
// nondeterministic) is that run's record with `error` set; the benchmark
// goes on with the others. Jobs of the environments named in
// BenchmarkOptions::isolated run each in a child process
// (plots/isolation.h), so that one whose environment crashes, aborts or
// hangs is such a record too instead of the end of the benchmark. The
// records are the same with and without isolation (wall time aside).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "plots/export.h"
#include "plots/isolation.h"
#include "plots/registry.h"
#include "plots/run_report.h"

namespace plots {

// The paper's budget, plots-bench's default.
inline constexpr std::uint64_t kPaperBudget = 30000;

struct PLOTS_API BenchmarkJob {
  std::string environment;  // an environment spec, NAME or NAME(key=value,...)
  std::string agent;        // an agent spec
  std::uint64_t seed = 1;
};

struct RunRecord;

struct PLOTS_API BenchmarkOptions {
  std::uint64_t max_episodes = kPaperBudget;
  // Sample each run's learning curve at curve_grid(max_episodes).
  bool record_curves = false;
  // Overrides every demo's tolerance, for environments of a kind that
  // matches within one (continuous); given to another kind it is an
  // InputError.
  std::optional<double> tolerance;
  // Passed to every run's RunnerOptions::max_memory_bytes (0: no limit).
  std::uint64_t max_memory_bytes = RunnerOptions::kDefaultMaxMemoryBytes;
  // Called with each record as its run ends (from the thread that ran it;
  // calls may overlap), so a caller can keep what is finished while the
  // others run: plots-bench writes it when a second Ctrl-C ends it at once.
  std::function<void(std::size_t job_index, const RunRecord& record)> on_finished;

  // Environments (registered names) whose jobs each run in a child
  // process; isolate_all isolates every one. plots-bench isolates the
  // plugins' environments by default.
  std::set<std::string> isolated;
  bool isolate_all = false;
  IsolationOptions isolation;  // the step time limit of isolated jobs

  bool isolates(const std::string& environment) const { return isolate_all || isolated.count(environment) > 0; }
};

// What one job gave. `ran` is false when the agent does not apply to the
// demo (then `not_applicable` says why) or the job was never run (stopped).
struct PLOTS_API RunRecord {
  BenchmarkJob job;
  std::string environment;        // the registered names
  std::string agent;
  Parameters environment_parameters;  // every value, for the provenance
  Parameters agent_parameters;
  std::size_t horizon = 0;
  std::optional<PaperFigure> paper;  // the environment's Table 1 figure for this agent
  std::optional<double> information_bound;  // B_p of the demo (information_bound()), if it has an alignment
  std::string demo_source;
  std::string demo_sha256;

  bool ran = false;
  std::optional<std::string> not_applicable;
  Outcome outcome = Outcome::budget_exhausted;
  std::uint64_t episodes = 0;
  std::uint64_t steps = 0;
  std::uint64_t simulator_steps = 0;  // RunReport::simulator_steps: the compute, beside the paper's count
  long long backtracks = 0;
  std::size_t plan_length = 0;
  double wall_seconds = 0.0;
  // LearnedRun::episodes_per_step(): for a kind whose runner counts them
  // (the continuous one), the episodes each step's search took; empty for
  // the others. In the JSON and JSON Lines, not in the CSV.
  std::vector<std::uint64_t> episodes_per_step;
  // The fraction of the procedure learned after each grid point's episodes
  // (only with record_curves).
  std::vector<float> curve;
  // The run broke the environment contract, or its child process died or
  // hung: what happened and where. `ran` is true, `outcome` is
  // budget_exhausted and the counts are those up to the failure (zero when
  // the child died: its counts died with it).
  std::optional<std::string> error;
};

// The jobs of environments x agents x seeds first_seed .. first_seed +
// seeds - 1, environment-major. Throws InputError if the seeds overflow.
PLOTS_API std::vector<BenchmarkJob> benchmark_jobs(const std::vector<std::string>& environments,
                                         const std::vector<std::string>& agents, std::uint64_t first_seed,
                                         std::uint64_t seeds);

// Runs one job (in a child process when options.isolates its environment).
// Throws InputError for a bad spec or demo; an agent that does not apply is
// a record with `not_applicable`, a broken contract one with `error`.
PLOTS_API RunRecord run_benchmark_job(const Registry& registry, const BenchmarkJob& job, const BenchmarkOptions& options);

// The record of `job` before it runs: its provenance (names, parameters,
// demo, Table 1's figure, B_p), as run_benchmark_job starts it. For records
// rebuilt from what a run reported elsewhere (plots.bench's rows, which a
// worker process made), whose counts the caller fills in.
PLOTS_API RunRecord job_record(const Registry& registry, const BenchmarkJob& job);

// Where a benchmark run stands, for a progress display.
using BenchmarkProgress = std::function<void(std::size_t finished, std::size_t total)>;

// Runs every job on `threads` threads (each environment's demo is loaded
// once, up front, so a bad demo fails before anything runs) and returns the
// records in job order. The records equal run_benchmark_job's for the same
// jobs. `progress` is called from the calling thread about every 200 ms;
// when `stop` is requested, the runs in progress end between two steps
// (their stop token is `stop`), they and the unstarted jobs are left with
// ran = false, and the finished ones are returned. A run that breaks the environment
// contract is a record with `error`; any other exception a run throws (an
// internal error) stops the others and is rethrown.
PLOTS_API std::vector<RunRecord> run_benchmark(const Registry& registry, const std::vector<BenchmarkJob>& jobs,
                                     const BenchmarkOptions& options, unsigned threads,
                                     const BenchmarkProgress& progress = {}, const StopToken* stop = nullptr);

// One (environment, agent) pair over its seeds.
struct PLOTS_API PairSummary {
  std::string environment;  // specs, as in the jobs
  std::string agent;
  std::size_t horizon = 0;
  std::optional<PaperFigure> paper;
  std::optional<double> information_bound;  // B_p, as in RunRecord
  std::optional<std::string> not_applicable;
  std::size_t runs = 0;
  std::size_t learned = 0;
  std::size_t failed = 0;  // runs with an error, left out of the means
  std::optional<std::string> first_error;  // the first failed run's, "seed N: ..."
  bool censored = false;  // some run hit the budget: the mean is a lower bound
  double episodes_mean = 0, episodes_sd = 0, steps_mean = 0, wall_mean = 0;
  std::uint64_t episodes_max = 0;
  // Learning curves over the seeds: mean and the 25th..75th percentile band.
  std::vector<double> curve_mean, curve_lower, curve_upper;
};

// The information bound B_p = 1 + U_p (k - 1) / 2 of a procedure p of
// `horizon` actions with `num_actions` (k) actions, from its true alignment:
// U_p is the number of steps no earlier instance of the same subtask shows
// (the steps before the first element, each subtask's first instance, and
// what a later instance has beyond its first's length). An agent that has
// not yet seen a step's action can only try untried actions, (k - 1) / 2
// failures in expectation over a uniformly drawn action, each an episode, so
// no agent beats B_p in expectation over random first instances. nullopt
// without an alignment.
PLOTS_API std::optional<double> information_bound(const SketchAnnotation& structure, std::size_t horizon, int num_actions);

// One summary per pair, in the order the pairs first appear in `records`;
// records that did not run count only towards `not_applicable`.
PLOTS_API std::vector<PairSummary> summarize(const std::vector<RunRecord>& records);

// --- learning curves ---
// Episode counts at which curves are sampled: about 200 points spaced evenly
// on a log scale from 1 to the budget.
PLOTS_API std::vector<std::uint64_t> curve_grid(std::uint64_t budget);
// The fraction of the procedure learned after e episodes: the longest
// prefix any of the first e episodes matched, over H.
PLOTS_API std::vector<float> sample_curve(const std::vector<std::uint32_t>& matched_per_episode, std::size_t horizon,
                                const std::vector<std::uint64_t>& grid);

// --- choosing what to run ---
// Environments with a Table 1 row, in the paper's row order.
PLOTS_API std::vector<std::string> paper_environments(const Registry& registry);
// Every discrete environment: the paper's rows first, then the rest by name.
PLOTS_API std::vector<std::string> all_environments(const Registry& registry);
// Every discrete agent benchmarked by default: the paper's columns first,
// then the rest by name.
PLOTS_API std::vector<std::string> benchmark_agents(const Registry& registry);
// A comma-separated list of specs, where commas inside a spec's parentheses
// belong to the spec: "chain(horizon=9,actions=3),gem". Throws InputError
// naming `flag` for an empty item or one given twice.
PLOTS_API std::vector<std::string> split_specs(const std::string& text, const std::string& flag);

// --- writing results ---
// The table plots-bench prints, with the footnotes (censoring, n/a reasons):
// within each environment the agents grouped by what they read of the demo
// (DemonstrationUse, from `registry`), and episodes / B_p where the demo has
// an alignment.
PLOTS_API std::string benchmark_table(const Registry& registry, const std::vector<PairSummary>& summaries);

// The paper's headline, one line per environment and information level
// (DemonstrationUse) where the summaries hold both a plan-search agent and a
// policy-gradient one of that level (AgentFamily, read from `registry`): the
// best of each by mean episodes, and how many times fewer episodes the plan
// search needed; then, per environment and level with two or more agents,
// the best agent of that level. Agents that read more of the demo are never
// compared with ones that read less. Empty when nothing qualifies.
PLOTS_API std::string headline_lines(const Registry& registry, const std::vector<PairSummary>& summaries);

// One CSV row per run that ran; every column but the last (wall_seconds)
// depends only on the job. A failed run's outcome is "error" and its
// `error` column says what happened (empty for the others).
PLOTS_API std::string runs_csv(const std::vector<RunRecord>& records);

// What a benchmark's JSON records besides the runs.
struct PLOTS_API BenchmarkSetting {
  std::vector<std::string> environments;
  std::vector<std::string> agents;
  std::uint64_t seeds = 0;
  std::uint64_t first_seed = 1;
  std::uint64_t max_episodes = kPaperBudget;
  unsigned threads = 1;
  std::string command;   // the command line, for the record
  double total_wall_seconds = 0.0;
  bool complete = true;  // false when the run was interrupted
};

// The configuration, the machine, provenance (plots version and commit; for
// each environment spec its parameters and demo source and hash; for each
// agent spec its parameters), the summaries and every run.
PLOTS_API std::string benchmark_json(const BenchmarkSetting& setting, const std::vector<PairSummary>& summaries,
                           const std::vector<RunRecord>& records);

// One run as one line of JSON (for JSON Lines), with its provenance.
PLOTS_API std::string run_record_json_line(const RunRecord& record, std::uint64_t max_episodes);

// The data scripts/plot_curves.py draws: the grid and each pair's curves.
PLOTS_API std::string curves_json(const std::vector<PairSummary>& summaries, const std::vector<std::uint64_t>& grid,
                        std::uint64_t seeds, std::uint64_t max_episodes);

}  // namespace plots

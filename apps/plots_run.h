// plots-run's parts: the options every mode reads, and what a kind's own
// flags write after a run, which lives in the kind's own file
// (plots_run_continuous.cpp for --plot and a continuous --save-plan and
// --replay).
#pragma once

#include <cstdint>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "cli_common.h"
#include "plots/conformance.h"
#include "plots/learn.h"
#include "plots/plan_file.h"
#include "plots/registry.h"
#include "plots/run_report.h"

namespace CLI {
class App;
}

namespace plots::cli {

struct RunOptions {
  std::string environment = "island";
  std::string agent;  // empty: the default for the demo (plots::default_agent_for)
  bool agent_given = false;
  std::uint64_t seed = 1;
  std::uint64_t max_episodes = 100000;
  std::uint64_t max_memory_mebibytes = 0;  // --max-memory (0: no limit)
  std::string demo_file;
  std::vector<std::pair<std::string, std::string>> agent_arguments;  // from --hypotheses
  bool json = false;
  bool json_line = false;
  bool render = false;
  bool quiet = false;
  std::string save_plan;
  IsolationChoice isolation;  // --check of a discrete environment
  // Continuous environments only.
  bool tolerance_given = false;
  double tolerance = 0.0;
  std::string plot_file;
};

// Runner options from the command line, with progress on a terminal and
// Ctrl-C as a stop request through `stop`.
RunnerOptions runner_options(const RunOptions& options, TerminalProgress& progress, const StopToken& stop);

// Prints a --check report (unless --quiet); kLearned when every check
// passed, else kInternalError, naming the first failure on stderr.
int print_conformance(const RunOptions& options, const std::string& environment, const std::string& demo_source,
                      const ConformanceReport& report);

// --save-plan: writes `plan` when `result` learned the procedure (saying so
// unless the output is JSON or quiet), else notes on stderr that nothing was
// saved.
void save_learned_plan(const RunOptions& options, const RunReport& result, const PlanFile& plan);

// JSON of a result as --json or --jsonl asks.
JsonOptions json_options(const RunOptions& options);

// What a kind's own flags write after its run (--save-plan, --plot): made
// before the run, so that a path that cannot be written fails first.
using RunOutputs = std::function<void(const LearnedRun& run)>;

// --plot and --save-plan of a continuous environment's run.
RunOutputs continuous_outputs(const RunOptions& options);

// --replay of a continuous plan file (`plan`, read from `path`).
int replay_continuous(const std::string& path, const PlanFile& plan, const RunOptions& options,
                      const Registry& registry);

}  // namespace plots::cli

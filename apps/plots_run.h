// plots-run's parts: the options every mode reads, and the modes that live
// in their own files (continuous environments).
#pragma once

#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include "cli_common.h"
#include "plots/conformance.h"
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

// The report lines both kinds print: agent, result, episodes, steps,
// backtracks, wall time.
void print_report_lines(const RunReport& report);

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

// Learns a continuous environment's demo (--tolerance and --plot apply).
int run_continuous(const RunOptions& options, const Registry& registry);

// --check on a continuous environment.
int check_continuous(const RunOptions& options, const Registry& registry);

// --replay of a continuous plan file (`plan`, read from `path`).
int replay_continuous(const std::string& path, const PlanFile& plan, const RunOptions& options,
                      const Registry& registry);

// Prints a result of either kind as the options ask: JSON, JSON Lines or
// `print_summary`, then with --render the initial state and the state the
// plan reaches, drawn on a fresh environment of its own (never the runner's).
template <class Result, class Factory, class Summary>
void print_result(const RunOptions& options, const Result& result, const Factory& make_environment,
                  const Summary& print_summary) {
  if (options.quiet) return;
  if (options.json || options.json_line) {
    std::cout << to_json(result, json_options(options)) << "\n";
  } else {
    print_summary(result);
  }
  if (!options.render) return;
  auto view = make_environment();
  view->reset();
  std::cout << "\ninitial state:\n" << view->render();
  for (const auto& action : result.plan) view->step(action);
  std::cout << "\nafter the " << (result.learned() ? "plan" : "matched prefix") << ":\n" << view->render();
}

}  // namespace plots::cli

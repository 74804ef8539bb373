// What the discrete and the continuous runner share: the options of a
// learning run (budget, seed, learning curve, a progress callback and a stop
// token), its outcome, and the report every run gives whatever its kind —
// the counts the paper's metric rests on (episodes = resets, environment
// steps), the agent's own counters, and the provenance a result needs to be
// reproduced (the demo's source and content hash, the budget, the seed, the
// environment's and agent's parameters). Each runner's result extends
// RunReport with what is particular to its kind (the plan).
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "plots/agent.h"
#include "plots/export.h"
#include "plots/parameters.h"

namespace plots {

enum class Outcome {
  learned,            // a plan reproducing the whole demonstration was found and verified
  budget_exhausted,   // not learned within the episode budget
  no_plan_exists,     // the agent exhausted the search space: no plan reproduces the demo
  gave_up,            // the agent stopped searching (e.g. its back-up limit) without reproducing the demo
  stopped,            // the stop token was set (e.g. Ctrl-C) before the demo was learned
  memory_limit,       // the process's resident memory passed RunnerOptions::max_memory_bytes
};

// "learned", "not learned within budget", "no plan reproduces this
// demonstration", "not learned: the agent gave up", "stopped before it was
// learned", "stopped: the memory limit was reached": for people.
PLOTS_API std::string describe(Outcome outcome);

// "learned", "budget_exhausted", "no_plan_exists", "gave_up", "stopped",
// "memory_limit": for CSV and JSON.
PLOTS_API std::string outcome_id(Outcome outcome);

// Asks a running learn() to end after the current episode (with outcome
// `stopped`). Safe to set from another thread or a signal handler.
class PLOTS_API StopToken {
 public:
  void request_stop() noexcept { stop_.store(true, std::memory_order_relaxed); }
  bool stop_requested() const noexcept { return stop_.load(std::memory_order_relaxed); }

 private:
  std::atomic<bool> stop_{false};
};

// Where a learning run stands, for a progress display.
struct PLOTS_API LearnProgress {
  std::uint64_t episodes = 0;
  std::uint64_t steps = 0;
  std::size_t longest_matched = 0;  // the longest prefix of the demo any episode reproduced
  std::size_t horizon = 0;
  double wall_seconds = 0.0;
};

struct PLOTS_API RunnerOptions {
  std::uint64_t max_episodes = 100000;
  std::uint64_t seed = 1;
  // Record matched steps per episode (for learning curves). Costs 4 bytes an
  // episode.
  bool record_curve = true;
  // Called on the learning thread after an episode, at most once every
  // `progress_interval` (after every episode when it is zero), and once more
  // when the run ends. It must not throw.
  std::function<void(const LearnProgress&)> on_progress;
  std::chrono::milliseconds progress_interval{250};
  // When set and requested, learn() returns after the current episode with
  // outcome `stopped`. The token must outlive the run.
  const StopToken* stop = nullptr;
  // Start episodes from a snapshot of the matched prefix when both the
  // environment (Environment::supports_snapshots) and the agent
  // (Agent::repeated_steps) allow it. Changes no count the paper's metric
  // rests on (episodes, steps), only the simulator work (simulator_steps).
  // The continuous runner has no snapshots (docs/continuous.md).
  bool use_snapshots = true;
  // The discrete run stops with outcome `memory_limit` once the process's
  // resident memory exceeds this (checked between episodes, at most every
  // 50 ms; on systems without /proc/self/statm it is not checked). 0 = no
  // limit. The whole process counts, so runs sharing a process share it.
  std::uint64_t max_memory_bytes = kDefaultMaxMemoryBytes;
  static constexpr std::uint64_t kDefaultMaxMemoryBytes = 4ull << 30;  // 4 GiB
};

struct PLOTS_API RunReport {
  Outcome outcome = Outcome::budget_exhausted;
  std::string environment;  // the demo's environment name
  std::string agent;        // the agent's label, as given to learn()
  std::uint64_t seed = 0;
  std::uint64_t max_episodes = 0;  // the budget
  std::size_t horizon = 0;
  std::uint64_t episodes = 0;   // resets
  // Environment steps the episodes took, each episode counted from reset
  // as a robot would live it: the matched prefix it repeats is counted
  // whether it was replayed or restored from a snapshot.
  std::uint64_t steps = 0;
  // Steps the simulator actually executed: replays of prefixes that could
  // not be restored from a snapshot, new steps, and the replays that verify
  // a learned plan or confirm a "no plan" verdict. Compute, not the paper's
  // metric.
  std::uint64_t simulator_steps = 0;
  long long backtracks = 0;     // as reported by the agent ("backtracks")
  AgentStats agent_stats;
  double wall_seconds = 0.0;
  // matched_per_episode[e] = number of consecutive demonstrated steps that
  // episode e reproduced. The learning curve is its running maximum.
  std::vector<std::uint32_t> matched_per_episode;

  // Provenance. The runner fills the demo's; whoever chose the environment
  // and agent by spec (the tools, the benchmark engine) fills the parameters.
  std::string demo_source;   // the demo file's path, or how it was made ("<recorded chain expert>")
  std::string demo_sha256;   // of the file's bytes, or of its stored JSON when made in memory
  Parameters environment_parameters;
  Parameters agent_parameters;

  bool learned() const { return outcome == Outcome::learned; }
};

// How a result is written as JSON: indented over many lines for people, or
// on one line (JSON Lines) for tools that read a stream of results.
struct PLOTS_API JsonOptions {
  bool with_curve = false;  // include matched_per_episode
  bool one_line = false;
};

}  // namespace plots

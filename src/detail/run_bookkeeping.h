// Internal: the accounting both runners (discrete and continuous) do around
// their episode loops, in one place: the report's labels and provenance, the
// learning curve, the progress callback and its throttle, the stop token, and
// the closing figures (agent counters, backtracks, wall time).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "plots/run_report.h"

namespace plots::detail {

class RunBookkeeping {
 public:
  // Fills `report`'s labels and provenance and starts the clock.
  RunBookkeeping(RunReport& report, const RunnerOptions& options, std::string environment, std::string agent,
                 std::size_t horizon, std::string demo_source, std::string demo_sha256);

  bool stop_requested() const { return options_.stop && options_.stop->stop_requested(); }

  // Whether the process's resident memory is above options.max_memory_bytes,
  // read at most every 50 ms (between episodes; cheap the rest of the time:
  // the clock itself is read only after kEpisodesPerClockRead episodes or
  // kStepsPerClockRead counted steps since it last was, since on a domain
  // of short episodes reading it every time was about a tenth of the run).
  // The throttle is inline: the runner asks before every episode.
  bool memory_limit_reached() {
    if (options_.max_memory_bytes == 0) return false;
    if (report_.episodes - episodes_at_clock_read_ < kEpisodesPerClockRead &&
        report_.steps - steps_at_clock_read_ < kStepsPerClockRead) {
      return false;
    }
    return memory_check_due();
  }

  // An episode (already counted in report.episodes and report.steps) ended
  // having matched `matched` steps; `longest` is the longest prefix matched
  // so far. Without a curve or a progress callback it does nothing, inline.
  void episode_ended(std::size_t matched, std::size_t longest) {
    if (options_.record_curve || options_.on_progress) record_episode(matched, longest);
  }

  // Fills the closing figures from the agent's counters and reports progress
  // a last time.
  void finish(AgentStats agent_stats, std::size_t longest);

 private:
  bool memory_check_due();  // reads the clock, and the memory at most every 50 ms
  void record_episode(std::size_t matched, std::size_t longest);
  double elapsed() const;
  void report_progress(std::size_t longest);

  RunReport& report_;
  const RunnerOptions& options_;
  std::chrono::steady_clock::time_point started_;
  std::chrono::steady_clock::time_point last_progress_;
  std::chrono::steady_clock::time_point last_memory_check_;
  static constexpr std::uint64_t kEpisodesPerClockRead = 32;
  static constexpr std::uint64_t kStepsPerClockRead = 8192;
  std::uint64_t episodes_at_clock_read_ = 0;
  std::uint64_t steps_at_clock_read_ = 0;
};

// The process's resident memory in bytes (from /proc/self/statm), or 0 where
// the system does not say.
std::uint64_t resident_memory_bytes();

// The fields every result's JSON has, whatever its kind: labels, counts,
// provenance (with the plots version and commit), the curve if asked.
nlohmann::json run_report_json(const RunReport& report, const JsonOptions& options);

// `document` as JSON text, indented or on one line.
std::string dump(const nlohmann::json& document, const JsonOptions& options);

// Every parameter's value, typed.
nlohmann::json parameters_json(const Parameters& parameters);

}  // namespace plots::detail

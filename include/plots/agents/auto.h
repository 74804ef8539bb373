// PLOTS-Auto: the agent a user picks without knowing which
// source of structure suits the task. It stays Backtracking Procedure
// Search (complete; the EpisodeRunner counts its episodes) and, at every
// frontier step, asks every source of suggestions the other agents use: the
// sketch hypotheses (from an assigned subtask, or optimistic) when the demo
// has a sketch, the plan's repeated action sequences (always), the oracle
// alignment when the demo gives one, and TransitionMemory
// (plots/internal/transition_memory.h), what the
// simulator already answered in this run. It follows the action whose
// source has been right most often in this run (the posterior mean of a
// Beta(1, 1) prior updated by each source's hits and misses), and tries
// uniformly when no source beats a uniform guess. The memory only orders,
// never prunes: an action it expects to fail is tried later, not never.
// docs/agents.md ("PLOTS-Auto") gives the rule and its reasoning.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "plots/agents/nosketch.h"
#include "plots/agents/oracle.h"
#include "plots/agents/sketch_hypotheses.h"
#include "plots/export.h"
#include "plots/internal/transition_memory.h"
#include "plots/plan_search.h"

namespace plots {

// One source of suggestions and the evidence about it in this run.
struct PLOTS_API SuggestionSource {
  long long suggested = 0;  // suggestions whose rightness is known
  long long matched = 0;    // of those, right
  // The posterior mean of its hit rate under a Beta(1, 1) prior.
  double hit_rate() const { return (1.0 + static_cast<double>(matched)) / (2.0 + static_cast<double>(suggested)); }
};

// The `auto` agent's exploration strategy. It needs observations, which
// ExplorationStrategy does not carry, so PlotsAutoAgent hands them over
// through see() and heard().
class PLOTS_API PlotsAuto final : public ExplorationStrategy {
 public:
  // In the order that breaks ties between equally trusted sources (only
  // before the evidence separates them): the exact-looking ones first.
  enum Source : std::size_t { transition, alignment, assignment, repeats, revisit, optimistic, kSources };
  static const char* source_name(std::size_t source);

  // The sources can be switched off in groups (to measure what each adds):
  // the sketch hypotheses (assignment and optimistic), the alignment, the
  // repeated subsequences, and the memory (transition and revisit, and its
  // "will fail" ordering).
  enum Group : unsigned { sketch_group = 1u, alignment_group = 2u, repeats_group = 4u, memory_group = 8u };
  static constexpr unsigned kAllGroups = sketch_group | alignment_group | repeats_group | memory_group;
  // Parses "all" or group names (sketch, alignment, repeats, memory)
  // separated by '.'; throws InputError naming `owner` and the bad name.
  static unsigned parse_groups(const std::string& text, const std::string& owner);

  // active_hypotheses 0 means the tracker's default.
  explicit PlotsAuto(std::size_t active_hypotheses = 0, unsigned groups = kAllGroups);

  // Uses the sketch and the alignment when the demo has them; throws
  // InputError (naming task.demo_source) only for a malformed alignment.
  void start(const Task& task) override;
  std::optional<Action> suggest(const std::vector<Action>& plan, const std::vector<bool>& failed, Rng& rng) override;
  void on_extend(const std::vector<Action>& plan) override;
  void on_backtrack(const std::vector<Action>& plan) override;
  // Per source S: suggestions_S and suggestions_S_matched; memory_pairs,
  // memory_aliased_pairs; memory_fail_predictions and _right (the "will
  // fail" predictions whose action was tried, and those that did fail).
  void add_stats(AgentStats& stats) const override;

  // The observation before acting at `step`, and the outcome of acting.
  // `frontier` says the step extends the plan (not a replay of it).
  void see(std::size_t step, const Observation& observation);
  void heard(std::size_t step, Action action, const Observation& next, bool matched, bool frontier);

  const SuggestionSource& source(std::size_t index) const { return sources_[index]; }
  const TransitionMemory& memory() const { return memory_; }

 private:
  // Each source's suggestion at the current frontier, from the last suggest().
  struct Pending {
    std::size_t step = 0;
    bool valid = false;
    std::array<std::optional<Action>, kSources> action;
    TransitionMemory::Prediction tried_prediction = TransitionMemory::Prediction::unknown;
  };

  std::size_t active_hypotheses_;
  unsigned groups_;
  std::optional<SketchHypothesisTracker> tracker_;
  RepeatedSubsequences subsequences_;
  std::optional<OracleAlignment> alignment_;
  TransitionMemory memory_;
  std::array<SuggestionSource, kSources> sources_{};
  SuggestionSource fail_predictions_;  // the memory's "will fail", judged when tried
  Pending pending_;
};

// The `auto` agent: plan search with PlotsAuto, which it feeds the
// observations the search itself ignores. Everything else is
// PlanSearchAgent's.
class PLOTS_API PlotsAutoAgent final : public Agent {
 public:
  explicit PlotsAutoAgent(std::size_t active_hypotheses = 0, unsigned groups = PlotsAuto::kAllGroups);

  void start(const Task& task) override;
  bool begin_episode() override { return search_.begin_episode(); }
  Action propose(std::size_t step, const Observation& observation, Rng& rng) override;
  void observe(std::size_t step, Action action, const Observation& next, bool matched) override;
  // The search's matched prefix. Skipping those steps changes nothing: the
  // strategy would only hear again what it heard when they first matched
  // (the memory records each step's outcome once; a replay repeats it), and
  // it sees the observation of the first step it is asked about.
  std::size_t repeated_steps() override { return search_.repeated_steps(); }
  AgentStats stats() const override { return search_.stats(); }

  const PlotsAuto& strategy() const { return *strategy_; }
  const std::vector<Action>& plan() const { return search_.plan(); }

 private:
  explicit PlotsAutoAgent(std::unique_ptr<PlotsAuto> strategy);

  PlotsAuto* strategy_;  // owned by search_
  PlanSearchAgent search_;
};

}  // namespace plots

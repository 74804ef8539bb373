// PLOTS-NoSketch (the paper's section "Exploration using Sequence
// Substructure"): exploration guided by the repeated action sequences of the
// matched plan itself, without a sketch. RepeatedSubsequences keeps every
// action sequence that has occurred at least twice (non-overlapping) in the
// plan, with its repeat count; after each extension it adds or updates only
// the sequences that end at the new plan end, since the others were counted
// when they ended. To suggest, the hypothesised subtasks are consulted by
// repeat count; a subtask the plan's end is aligned inside (the plan ends
// with a non-empty proper beginning of it) predicts the action that
// continues it. PlotsNoSketch wraps
// this as the `nosketch` agent's ExplorationStrategy.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "plots/export.h"
#include "plots/plan_search.h"

namespace plots {

class PLOTS_API RepeatedSubsequences {
 public:
  // A hypothesised subtask: an action sequence seen `repeats` times.
  struct Subtask {
    std::vector<Action> actions;
    std::size_t repeats = 0;
    std::size_t found_at = 0;  // plan length when it was first seen repeating
    // The action it predicts for step plan().size(): the one that follows
    // the longest non-empty proper beginning of it that the plan ends with;
    // nullopt when the plan's end is not aligned inside it.
    std::optional<Action> prediction;
  };

  RepeatedSubsequences();
  ~RepeatedSubsequences();
  RepeatedSubsequences(RepeatedSubsequences&&) noexcept;
  RepeatedSubsequences& operator=(RepeatedSubsequences&&) noexcept;

  // The plan grew by `action`: count every sequence ending at the new end
  // that also occurs earlier without overlapping it.
  void extend(Action action);
  // The plan lost its last action; counts return to what they were at this
  // length. Requires a non-empty plan.
  void backtrack();

  const std::vector<Action>& plan() const;

  // The hypothesised subtasks in the order they are consulted: more
  // repeats first, then longer, then found earlier.
  std::vector<Subtask> subtasks() const;
  std::size_t size() const;

  // The first prediction, in that order, not marked in `failed` (indexed by
  // action; may be empty), or nullopt.
  std::optional<Action> suggest(const std::vector<bool>& failed) const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// The `nosketch` agent's exploration strategy.
class PLOTS_API PlotsNoSketch final : public ExplorationStrategy {
 public:
  void start(const Task& task) override;
  std::optional<Action> suggest(const std::vector<Action>& plan, const std::vector<bool>& failed, Rng& rng) override;
  void on_extend(const std::vector<Action>& plan) override;
  void on_backtrack(const std::vector<Action>& plan) override;
  // subtasks_hypothesised: live hypothesised subtasks at the end;
  // subtasks_peak: the most at once.
  void add_stats(AgentStats& stats) const override;

  const RepeatedSubsequences& subsequences() const { return subsequences_; }

 private:
  RepeatedSubsequences subsequences_;
  std::size_t peak_ = 0;
};

}  // namespace plots

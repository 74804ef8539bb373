// Backtracking Procedure Search (BPS, the paper's section "Procedure
// Imitation As Structured Search"). The search keeps the matched prefix of
// the plan and, for every depth, the actions that failed there. At the
// frontier it tries an untried action; a match extends the plan, a mismatch
// ends the episode; when every action has failed at a depth it backtracks
// one step and marks the action there as failed. The domain is
// deterministic, so a failed (prefix, action) pair is never tried again and
// the search is complete: if a plan exists, it is found.
//
// Which untried action to try first is the only thing the PLOTS agents
// change; they plug in an ExplorationStrategy and keep this search, its
// backtracking and its accounting.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "plots/agent.h"
#include "plots/export.h"

namespace plots {

// Chooses which action to try first at the frontier of the plan search.
class PLOTS_API ExplorationStrategy {
 public:
  virtual ~ExplorationStrategy() = default;

  // Called once with the task; may throw InputError if it needs a sketch or
  // an alignment the demo lacks.
  virtual void start(const Task& /*task*/) {}

  // A preferred action for the step at index plan.size(), or nullopt for no
  // preference (the search then picks uniformly among untried actions).
  // failed[a] is true for actions that already failed after this prefix; a
  // suggestion among them is ignored.
  virtual std::optional<Action> suggest(const std::vector<Action>& plan,
                                        const std::vector<bool>& failed, Rng& rng) = 0;

  // The plan grew by one matched action (plan.back()).
  virtual void on_extend(const std::vector<Action>& /*plan*/) {}

  // The plan shrank by one: the search backtracked out of a dead end.
  virtual void on_backtrack(const std::vector<Action>& /*plan*/) {}

  // Adds the strategy's own counters to the agent's.
  virtual void add_stats(AgentStats& /*stats*/) const {}
};

class PLOTS_API PlanSearchAgent final : public Agent {
 public:
  // Without a strategy this is plain BPS: uniform among untried actions.
  explicit PlanSearchAgent(std::unique_ptr<ExplorationStrategy> strategy = nullptr);

  void start(const Task& task) override;
  bool begin_episode() override;
  Action propose(std::size_t step, const Observation& observation, Rng& rng) override;
  void observe(std::size_t step, Action action, const Observation& next, bool matched) override;
  // The matched prefix: it is what the previous episode matched, less what
  // the search backtracked out of.
  std::size_t repeated_steps() override { return plan_.size(); }
  AgentStats stats() const override;

  // The matched prefix the search currently stands on.
  const std::vector<Action>& plan() const { return plan_; }

 private:
  // Unwinds dead ends: while every action at the frontier has failed, drop
  // the last plan element and mark it failed one level up. Returns false if
  // the root itself is exhausted.
  bool backtrack_exhausted_frontier();

  std::unique_ptr<ExplorationStrategy> strategy_;
  int num_actions_ = 0;
  std::size_t horizon_ = 0;
  std::vector<Action> plan_;
  // failed_[d][a]: action a failed after the prefix plan_[0..d). Only depths
  // up to plan_.size() are meaningful.
  std::vector<std::vector<bool>> failed_;
  std::vector<Action> untried_;  // scratch for propose()
  bool exhausted_ = false;
  long long backtracks_ = 0;
  long long suggestions_followed_ = 0;
};

}  // namespace plots

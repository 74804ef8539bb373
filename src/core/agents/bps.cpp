// Backtracking Procedure Search: the plan search every PLOTS agent extends
// (plots/plan_search.h), and its registration as the `bps` agent (uniform
// among untried actions).
#include "plots/plan_search.h"

#include <algorithm>
#include <string>

#include "plots/registry.h"

namespace plots {

PlanSearchAgent::PlanSearchAgent(std::unique_ptr<ExplorationStrategy> strategy) : strategy_(std::move(strategy)) {}

void PlanSearchAgent::start(const Task& task) {
  if (task.num_actions <= 0) throw InputError("plan search: the environment has no actions");
  num_actions_ = task.num_actions;
  horizon_ = task.horizon;
  plan_.clear();
  plan_.reserve(horizon_);
  failed_.assign(horizon_ + 1, std::vector<bool>(static_cast<std::size_t>(num_actions_), false));
  exhausted_ = false;
  backtracks_ = 0;
  suggestions_followed_ = 0;
  if (strategy_) strategy_->start(task);
}

bool PlanSearchAgent::begin_episode() { return !exhausted_; }

Action PlanSearchAgent::propose(std::size_t step, const Observation& /*observation*/, Rng& rng) {
  if (step < plan_.size()) return plan_[step];  // replay the matched prefix

  const std::vector<bool>& failed = failed_[plan_.size()];
  if (strategy_) {
    const std::optional<Action> suggestion = strategy_->suggest(plan_, failed, rng);
    if (suggestion && *suggestion >= 0 && *suggestion < num_actions_ && !failed[static_cast<std::size_t>(*suggestion)]) {
      ++suggestions_followed_;
      return *suggestion;
    }
  }
  untried_.clear();
  for (Action a = 0; a < num_actions_; ++a) {
    if (!failed[static_cast<std::size_t>(a)]) untried_.push_back(a);
  }
  // backtrack_exhausted_frontier() guarantees the frontier has an untried action.
  return untried_[uniform_index(rng, untried_.size())];
}

void PlanSearchAgent::observe(std::size_t step, Action action, const Observation& /*next*/, bool matched) {
  if (step < plan_.size()) {
    if (!matched) {
      throw EnvironmentContractError("plan search: replaying the matched prefix diverged at step " +
                                     std::to_string(step) + "; the environment is not deterministic");
    }
    return;
  }
  if (matched) {
    plan_.push_back(action);
    std::fill(failed_[plan_.size()].begin(), failed_[plan_.size()].end(), false);
    if (strategy_) strategy_->on_extend(plan_);
    return;
  }
  failed_[plan_.size()][static_cast<std::size_t>(action)] = true;
  exhausted_ = !backtrack_exhausted_frontier();
}

bool PlanSearchAgent::backtrack_exhausted_frontier() {
  auto all_failed = [](const std::vector<bool>& failed) {
    return std::all_of(failed.begin(), failed.end(), [](bool f) { return f; });
  };
  while (all_failed(failed_[plan_.size()])) {
    if (plan_.empty()) return false;
    const Action dead_end = plan_.back();
    plan_.pop_back();
    failed_[plan_.size()][static_cast<std::size_t>(dead_end)] = true;
    ++backtracks_;
    if (strategy_) strategy_->on_backtrack(plan_);
  }
  return true;
}

AgentStats PlanSearchAgent::stats() const {
  AgentStats stats{{"backtracks", backtracks_}, {"suggestions_followed", suggestions_followed_}};
  if (strategy_) strategy_->add_stats(stats);
  return stats;
}

namespace registrars {

void register_bps_agent(Registry& registry) {
  registry.add(AgentEntry{"bps",
                          "Backtracking Procedure Search: uniform among untried actions, backtracks at dead ends",
                          [](const Parameters&) { return std::make_unique<PlanSearchAgent>(); },
                          /*parameters=*/{}, /*needs=*/{}, /*table1_column=*/3,
                          /*benchmarked_by_default=*/true, AgentFamily::plan_search});
}

}  // namespace registrars

}  // namespace plots

// Long sketched procedures for the scale benchmarks (plots-microbench's
// sketch_* families and plots-scale): a synthetic chain whose correct actions
// are the concatenation of a random sketch of `labels` repeating subtasks of
// 2 to 6 actions, cut at the first sketch element that reaches the wanted
// horizon, so H lands within one subtask of it (the 544-step chain of
// tests/core/agents/sketch_hypotheses_test.cpp is built the same way, with
// its own seeds). Also a strategy wrapper that times
// the exploration strategy alone, to separate an agent's own cost from the
// runner's replay of the matched prefix.
#pragma once

#include <time.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "plots/domains/synthetic_chain.h"
#include "plots/plan_search.h"
#include "plots/rng.h"

namespace plots::bench {

// A sketched chain of about `horizon` actions (at least that many, at most
// one subtask more) over `labels` subtask labels and `actions` actions;
// `seed` draws the sketch and the subtasks' actions.
inline ChainSpec sketch_chain(std::size_t horizon, std::size_t labels = 8, std::uint64_t seed = 1, int actions = 5) {
  ChainSpec spec;
  spec.num_actions = actions;
  spec.seed = seed;
  spec.min_subtask_length = 2;
  spec.max_subtask_length = 6;
  Rng sketch_rng = make_rng(seed, 0x736b);
  // Every label before the cut: labels + horizon / min_subtask_length
  // elements always reach the horizon.
  const std::size_t elements = labels + horizon / spec.min_subtask_length + 1;
  for (std::size_t k = 0; k < elements; ++k) spec.sketch.push_back("s" + std::to_string(uniform_index(sketch_rng, labels)));
  // A label's actions are drawn at its first occurrence, so cutting the
  // sketch keeps every subtask's actions as long as no label is cut away.
  const SyntheticChain uncut(spec);
  const std::vector<std::size_t>& starts = *uncut.structure().alignment;
  std::size_t cut = 1;
  while (cut < starts.size() && starts[cut] < horizon) ++cut;
  std::vector<std::string> seen;
  for (std::size_t k = 0; k < spec.sketch.size() && seen.size() < labels; ++k) {
    if (std::find(seen.begin(), seen.end(), spec.sketch[k]) == seen.end()) {
      seen.push_back(spec.sketch[k]);
      cut = std::max(cut, k + 1);
    }
  }
  spec.sketch.resize(cut);
  return spec;
}

// CPU time of the calling thread, in seconds.
inline double thread_cpu_seconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

// Forwards to `inner` and adds up the CPU time spent in it. The search calls
// a strategy only at the frontier and on extensions and backtracks, never on
// replayed steps, so the clock reads cost nothing measurable.
class TimedStrategy final : public ExplorationStrategy {
 public:
  TimedStrategy(std::unique_ptr<ExplorationStrategy> inner, double& seconds) : inner_(std::move(inner)), seconds_(seconds) {}

  void start(const Task& task) override {
    const double begin = thread_cpu_seconds();
    inner_->start(task);
    seconds_ += thread_cpu_seconds() - begin;
  }
  std::optional<Action> suggest(const std::vector<Action>& plan, const std::vector<bool>& failed, Rng& rng) override {
    const double begin = thread_cpu_seconds();
    std::optional<Action> action = inner_->suggest(plan, failed, rng);
    seconds_ += thread_cpu_seconds() - begin;
    return action;
  }
  void on_extend(const std::vector<Action>& plan) override {
    const double begin = thread_cpu_seconds();
    inner_->on_extend(plan);
    seconds_ += thread_cpu_seconds() - begin;
  }
  void on_backtrack(const std::vector<Action>& plan) override {
    const double begin = thread_cpu_seconds();
    inner_->on_backtrack(plan);
    seconds_ += thread_cpu_seconds() - begin;
  }
  void add_stats(AgentStats& stats) const override { inner_->add_stats(stats); }

 private:
  std::unique_ptr<ExplorationStrategy> inner_;
  double& seconds_;
};

}  // namespace plots::bench

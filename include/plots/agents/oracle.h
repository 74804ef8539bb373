// BPSOSA, BPS with the oracle sketch alignment (the paper's experiments):
// the agent is told the sketch and where every sketch element starts, so it
// need not hypothesise alignments, only learn what each subtask's actions
// are. Once a label's first instance has been learned, a later instance of
// that label suggests, at each of its steps, the action the first instance
// took at the same offset (then those of other earlier instances, if that
// one already failed there). The search itself stays BPS, so a wrong
// alignment slows the agent down but cannot stop it learning.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "plots/export.h"
#include "plots/plan_search.h"

namespace plots {

class PLOTS_API OracleAlignment final : public ExplorationStrategy {
 public:
  // Throws InputError, naming task.demo_source, unless the demo has a
  // sketch with an alignment.
  void start(const Task& task) override;
  std::optional<Action> suggest(const std::vector<Action>& plan, const std::vector<bool>& failed, Rng& rng) override;

 private:
  std::vector<std::size_t> element_start_;    // alignment; element i covers [start_i, start_{i+1})
  std::vector<std::size_t> element_length_;
  // The earlier instances of element i are instances_[label_of_[i]][0 ..
  // ordinal_[i]), first first: O(L) memory rather than a list per element.
  std::vector<std::size_t> label_of_;
  std::vector<std::size_t> ordinal_;
  std::vector<std::vector<std::size_t>> instances_;  // by label: its elements, ascending
};

}  // namespace plots

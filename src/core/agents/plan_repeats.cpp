#include "plots/agents/plan_repeats.h"

#include <cassert>

namespace plots {

void PlanRepeatIndex::push(Action action) {
  plan_.push_back(action);
  const std::size_t y = plan_.size();
  const std::vector<std::uint32_t>& previous = rows_[y - 1];
  std::vector<std::uint32_t> row(y + 1, 0);
  // The common suffix of p[0..x) and p[0..y) extends the one of p[0..x-1)
  // and p[0..y-1) exactly when their last actions agree.
  for (std::size_t x = 1; x < y; ++x) {
    if (plan_[x - 1] == action) row[x] = previous[x - 1] + 1;
  }
  row[y] = static_cast<std::uint32_t>(y);
  rows_.push_back(std::move(row));
}

void PlanRepeatIndex::pop() {
  assert(!plan_.empty());
  plan_.pop_back();
  rows_.pop_back();
}

void PlanRepeatIndex::clear() {
  plan_.clear();
  rows_.assign(1, std::vector<std::uint32_t>{0});
}

}  // namespace plots

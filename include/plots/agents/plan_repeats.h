// The matched plan together with an index of where it repeats itself, shared
// by the agents that look for repeated subtasks (PLOTS-Sketch and
// PLOTS-NoSketch). Both ask the same question many times per step: "does the
// action sequence p[x..x+l) equal p[y..y+l)?". The index answers it in O(1)
// from a table of common-suffix lengths that grows by one row, in O(size), per
// plan extension and shrinks by one row per backtrack, so it follows the plan
// search exactly. Memory is O(H^2) entries for a plan of H actions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "plots/environment.h"

namespace plots {

class PlanRepeatIndex {
 public:
  // The plan grew by `action`.
  void push(Action action);
  // The plan lost its last action. Requires size() > 0.
  void pop();
  void clear();

  std::size_t size() const { return plan_.size(); }
  bool empty() const { return plan_.empty(); }
  Action operator[](std::size_t position) const { return plan_[position]; }
  const std::vector<Action>& plan() const { return plan_; }

  // Length of the longest common suffix of the prefixes p[0..x) and
  // p[0..y); x, y <= size(). common_suffix(x, x) == x.
  std::size_t common_suffix(std::size_t x, std::size_t y) const {
    return x <= y ? rows_[y][x] : rows_[x][y];
  }

  // Whether p[x..x+length) == p[y..y+length); both ranges lie in the plan.
  bool same(std::size_t x, std::size_t y, std::size_t length) const {
    return common_suffix(x + length, y + length) >= length;
  }

 private:
  std::vector<Action> plan_;
  // rows_[y][x] = common_suffix(x, y) for x <= y; rows_[0] = {0}.
  std::vector<std::vector<std::uint32_t>> rows_{{0}};
};

}  // namespace plots

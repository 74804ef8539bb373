#include "sketch_lengths.h"

#include <algorithm>
#include <limits>
#include <numeric>

namespace plots::detail {

void LengthSystem::clear() {
  at_least_.clear();
  total_.clear();
  first_term_.clear();
  terms_.clear();
}

std::uint32_t LengthSystem::add_unknown(std::int64_t at_least) {
  at_least_.push_back(std::max<std::int64_t>(1, at_least));
  return static_cast<std::uint32_t>(at_least_.size() - 1);
}

void LengthSystem::add_equation(std::int64_t total) {
  total_.push_back(total);
  first_term_.push_back(static_cast<std::uint32_t>(terms_.size()));
}

void LengthSystem::add_term(std::uint32_t unknown, std::int64_t coefficient) {
  terms_.emplace_back(unknown, coefficient);
}

LengthAnswer LengthSystem::solve(std::size_t node_budget) {
  const std::size_t equations = total_.size();
  const std::size_t unknowns = at_least_.size();
  auto end_of = [&](std::size_t e) { return e + 1 < equations ? first_term_[e + 1] : terms_.size(); };
  budget_ = node_budget;
  nodes_ = 0;
  out_of_budget_ = false;

  // Shift to y_u = x_u - at_least[u] >= 0.
  rest_.assign(total_.begin(), total_.end());
  uses_.assign(unknowns, 0);
  largest_.assign(unknowns, 0);
  for (std::size_t e = 0; e < equations; ++e) {
    for (std::size_t t = first_term_[e]; t < end_of(e); ++t) {
      const auto [unknown, coefficient] = terms_[t];
      rest_[e] -= coefficient * at_least_[unknown];
      ++uses_[unknown];
      largest_[unknown] = std::max(largest_[unknown], coefficient);
    }
    if (rest_[e] < 0) return LengthAnswer::unsolvable;
  }
  // Search order: unknowns in most equations first, then those with the
  // largest coefficient (fewest values to try).
  order_.clear();
  for (std::uint32_t u = 0; u < unknowns; ++u) {
    if (uses_[u] > 0) order_.push_back(u);
  }
  std::sort(order_.begin(), order_.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (uses_[a] != uses_[b]) return uses_[a] > uses_[b];
    if (largest_[a] != largest_[b]) return largest_[a] > largest_[b];
    return a < b;
  });
  place_of_.assign(unknowns, 0);
  for (std::size_t p = 0; p < order_.size(); ++p) place_of_[order_[p]] = static_cast<std::uint32_t>(p);

  // Each equation's terms in place order, the gcd of each suffix, and its
  // last place; then every term grouped by place.
  sorted_.resize(terms_.size());
  open_gcd_.resize(terms_.size() + equations);
  last_place_.assign(equations, 0);
  first_of_place_.assign(order_.size() + 1, 0);
  for (std::size_t e = 0; e < equations; ++e) {
    const std::size_t begin = first_term_[e];
    const std::size_t end = end_of(e);
    for (std::size_t t = begin; t < end; ++t) sorted_[t] = {place_of_[terms_[t].first], terms_[t].second};
    std::sort(sorted_.begin() + static_cast<std::ptrdiff_t>(begin), sorted_.begin() + static_cast<std::ptrdiff_t>(end));
    std::int64_t* gcd = &open_gcd_[begin + e];
    gcd[end - begin] = 0;
    for (std::size_t i = end - begin; i-- > 0;) gcd[i] = std::gcd(gcd[i + 1], sorted_[begin + i].second);
    if (gcd[0] == 0 ? rest_[e] != 0 : rest_[e] % gcd[0] != 0) return LengthAnswer::unsolvable;
    if (end > begin) last_place_[e] = sorted_[end - 1].first;
    for (std::size_t t = begin; t < end; ++t) ++first_of_place_[sorted_[t].first + 1];
  }
  for (std::size_t p = 0; p < order_.size(); ++p) first_of_place_[p + 1] += first_of_place_[p];
  by_place_.resize(terms_.size());
  next_slot_.assign(first_of_place_.begin(), first_of_place_.end() - 1);
  for (std::size_t e = 0; e < equations; ++e) {
    const std::size_t begin = first_term_[e];
    for (std::size_t t = begin; t < end_of(e); ++t) {
      by_place_[next_slot_[sorted_[t].first]++] =
          Term{static_cast<std::uint32_t>(e), sorted_[t].second, static_cast<std::uint32_t>(t - begin)};
    }
  }

  if (search(0)) return LengthAnswer::solvable;
  return out_of_budget_ ? LengthAnswer::undecided : LengthAnswer::unsolvable;
}

bool LengthSystem::search(std::size_t place) {
  if (place == order_.size()) return true;  // every equation's last term checked it to zero
  const Term* begin = by_place_.data() + first_of_place_[place];
  const Term* end = by_place_.data() + first_of_place_[place + 1];
  std::int64_t high = std::numeric_limits<std::int64_t>::max();
  std::int64_t forced = -1;
  for (const Term* term = begin; term != end; ++term) {
    const std::int64_t rest = rest_[term->equation];
    high = std::min(high, rest / term->coefficient);
    if (last_place_[term->equation] == place) {
      if (rest % term->coefficient != 0) return false;
      const std::int64_t value = rest / term->coefficient;
      if (forced >= 0 && forced != value) return false;
      forced = value;
    }
  }
  const std::int64_t low = forced >= 0 ? forced : 0;
  if (forced >= 0) high = std::min(high, forced);
  for (std::int64_t y = low; y <= high; ++y) {
    if (++nodes_ > budget_) {
      out_of_budget_ = true;
      return false;
    }
    bool consistent = true;
    for (const Term* term = begin; term != end; ++term) {
      std::int64_t& rest = rest_[term->equation];
      rest -= term->coefficient * y;
      const std::int64_t gcd = open_gcd_[first_term_[term->equation] + term->equation + term->index + 1];
      if (gcd == 0 ? rest != 0 : rest % gcd != 0) consistent = false;
    }
    const bool found = consistent && search(place + 1);
    for (const Term* term = begin; term != end; ++term) rest_[term->equation] += term->coefficient * y;
    if (found) return true;
    if (out_of_budget_) return false;
  }
  return false;
}

}  // namespace plots::detail

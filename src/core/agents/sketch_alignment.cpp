#include "sketch_alignment.h"

#include <algorithm>
#include <map>

namespace plots::detail {

SketchLabels::SketchLabels(const std::vector<std::string>& sketch) {
  std::map<std::string, std::uint32_t> ids;
  for (const std::string& label : sketch) {
    auto [it, fresh] = ids.try_emplace(label, static_cast<std::uint32_t>(names.size()));
    if (fresh) names.push_back(label);
    of_element.push_back(it->second);
  }
  next_occurrence.assign(of_element.size(), length());
  std::vector<std::uint32_t> last_seen(names.size(), kNone);
  for (std::uint32_t i = length(); i-- > 0;) {
    if (last_seen[of_element[i]] != kNone) next_occurrence[i] = last_seen[of_element[i]];
    last_seen[of_element[i]] = i;
  }
}

AlignmentFitter::AlignmentFitter(const SketchLabels& sketch, const PlanRepeatIndex& plan,
                                 const std::vector<std::uint64_t>& position_stamp, std::size_t horizon)
    : sketch_(sketch), plan_(plan), position_stamp_(position_stamp), horizon_(horizon) {}

std::size_t AlignmentFitter::min_length(const std::vector<Span>& assignment, std::uint32_t from,
                                        std::uint32_t to) const {
  std::size_t total = 0;
  for (std::uint32_t i = from; i < to; ++i) {
    const Span& span = assignment[sketch_.of_element[i]];
    total += span.assigned() ? span.length : 1;
  }
  return total;
}

Tiling AlignmentFitter::tile(const std::vector<Span>& assignment, std::uint32_t from, std::uint32_t to,
                             std::size_t x0, std::size_t x1) const {
  Tiling result;
  if (x1 < x0) return result;
  const std::size_t length = x1 - x0;
  std::size_t unassigned = 0;
  std::size_t fixed = 0;
  std::uint32_t free_element = kNone;
  for (std::uint32_t i = from; i < to; ++i) {
    const Span& span = assignment[sketch_.of_element[i]];
    if (span.assigned()) {
      fixed += span.length;
    } else {
      ++unassigned;
      free_element = i;
    }
  }
  if (unassigned == 0) {
    if (length != fixed) return result;
    std::size_t position = x0;
    for (std::uint32_t i = from; i < to; ++i) {
      const Span& span = assignment[sketch_.of_element[i]];
      if (!plan_.same(span.start, position, span.length)) return result;
      position += span.length;
    }
    result.feasible = true;
    return result;
  }
  if (unassigned == 1) {
    // Every position is forced: assigned elements before the free one
    // line up from the left end, those after it from the right end.
    if (length < fixed + 1) return result;
    std::size_t left = x0;
    for (std::uint32_t i = from; i < free_element; ++i) {
      const Span& span = assignment[sketch_.of_element[i]];
      if (!plan_.same(span.start, left, span.length)) return result;
      left += span.length;
    }
    std::size_t right = x1;
    for (std::uint32_t i = to; i-- > free_element + 1;) {
      const Span& span = assignment[sketch_.of_element[i]];
      right -= span.length;
      if (!plan_.same(span.start, right, span.length)) return result;
    }
    result.feasible = true;
    result.free_element = free_element;
    result.free_span = Span{static_cast<std::uint32_t>(left), static_cast<std::uint32_t>(right - left)};
    return result;
  }
  if (fixed == 0) {
    result.feasible = length >= unassigned;
    return result;
  }
  // Several unassigned elements between assigned ones: reachability over
  // positions, O((to - from) * length).
  std::vector<char> reach(length + 1, 0);
  reach[0] = 1;
  for (std::uint32_t i = from; i < to; ++i) {
    const Span& span = assignment[sketch_.of_element[i]];
    std::vector<char> next(length + 1, 0);
    if (span.assigned()) {
      for (std::size_t x = 0; x + span.length <= length; ++x) {
        if (reach[x] && plan_.same(span.start, x0 + x, span.length)) next[x + span.length] = 1;
      }
    } else {
      std::size_t first = length + 1;
      for (std::size_t x = 0; x <= length; ++x) {
        if (reach[x]) {
          first = x;
          break;
        }
      }
      for (std::size_t x = first + 1; x <= length; ++x) next[x] = 1;
    }
    reach.swap(next);
  }
  result.feasible = reach[length] != 0;
  return result;
}

bool AlignmentFitter::walk_assigned(const std::vector<Span>& assignment, std::uint32_t& element, std::size_t& start,
                                    std::size_t n) const {
  std::uint32_t j = element;
  std::size_t s = start;
  while (j < sketch_.length()) {
    const Span& span = assignment[sketch_.of_element[j]];
    if (!span.assigned()) break;
    if (s + span.length <= n) {
      if (!plan_.same(span.start, s, span.length)) return false;
      s += span.length;
      ++j;
      continue;
    }
    const std::size_t progress = n - s;
    if (progress > 0 && !plan_.same(span.start, s, progress)) return false;
    break;
  }
  if (j == sketch_.length() && s != n) return false;  // the sketch is used up but the plan goes on
  element = j;
  start = s;
  return true;
}

bool AlignmentFitter::fits_horizon(const std::vector<Span>& assignment, std::uint32_t element, std::size_t start,
                                   std::size_t n, HorizonWitness& witness) const {
  const std::uint32_t j = element;
  const std::size_t s = start;
  const std::uint32_t length = sketch_.length();
  if (j == length) return s == n;
  auto span_of = [&](std::uint32_t i) -> const Span& { return assignment[sketch_.of_element[i]]; };
  // min_after[i]: fewest actions elements [i, L) need.
  std::vector<std::size_t> min_after(length + 1 - j, 0);
  for (std::uint32_t i = length; i-- > j;) {
    const Span& span = span_of(i);
    min_after[i - j] = min_after[i + 1 - j] + (span.assigned() ? span.length : 1);
  }
  // Can element i, starting at x, run past the plan's end and the rest
  // still fit?
  auto ends_in_future = [&](std::uint32_t i, std::size_t x) {
    const Span& span = span_of(i);
    const std::size_t rest = min_after[i + 1 - j];
    if (!span.assigned()) return std::max(n, x + 1) + rest <= horizon_;
    if (x + span.length <= n) return false;  // it ends inside the plan: not this case
    if (x < n && !plan_.same(span.start, x, n - x)) return false;
    return x + span.length + rest <= horizon_;
  };
  if (ends_in_future(j, s)) return true;  // the common case, O(L)
  if (span_of(j).assigned()) return false;  // its alignment is pinned
  auto stamp_before = [&](std::size_t x) { return x > s ? position_stamp_[x - 1] : 0; };
  if (witness.anchor == j && witness.start <= n && witness.stamp == stamp_before(witness.start) &&
      ends_in_future(witness.element, witness.start)) {
    return true;
  }
  auto found = [&](std::uint32_t i, std::size_t x) {
    witness.anchor = j;
    witness.element = i;
    witness.start = static_cast<std::uint32_t>(x);
    witness.stamp = stamp_before(x);
    return true;
  };
  // The open stretch may already hold several elements: reachability of
  // "elements [j, i) cover [s, x)" over x in [s, n], as bitsets over the
  // offset x - s. An unassigned element extends reach to everything past
  // its lowest point; an assigned one shifts reach by its length where its
  // sequence matches (the match positions are computed once per label).
  // O(|B| (n - s) + (L - j)(n - s) / 64).
  const std::size_t width = n - s + 1;
  const std::size_t words = (width + 63) / 64;
  std::vector<std::uint64_t> reach(words, 0);
  std::vector<std::uint64_t> next(words, 0);
  reach[0] = 1;
  std::vector<std::vector<std::uint64_t>> matches(sketch_.names.size());
  auto bit = [](const std::vector<std::uint64_t>& bits, std::size_t x) { return (bits[x / 64] >> (x % 64)) & 1u; };
  auto lowest = [&](const std::vector<std::uint64_t>& bits) {
    for (std::size_t w = 0; w < words; ++w) {
      if (bits[w]) return w * 64 + static_cast<std::size_t>(__builtin_ctzll(bits[w]));
    }
    return width;
  };
  for (std::uint32_t i = j; i < length; ++i) {
    const Span& span = span_of(i);
    const std::size_t first = lowest(reach);
    if (first >= width) return false;
    std::fill(next.begin(), next.end(), 0);
    if (!span.assigned()) {
      // Its cheapest completion starts it as early as possible.
      if (ends_in_future(i, s + first)) return found(i, s + first);
      for (std::size_t x = first + 1; x < width; ++x) {
        if (x % 64 == 0 && x + 64 <= width) {
          std::fill(next.begin() + static_cast<std::ptrdiff_t>(x / 64), next.end(), ~0ull);
          break;
        }
        next[x / 64] |= 1ull << (x % 64);
      }
      if (width % 64 != 0) next[words - 1] &= (1ull << (width % 64)) - 1;
    } else {
      const std::size_t len = span.length;
      // Started within the last `len` positions, it runs past the plan's end.
      for (std::size_t x = width > len ? width - len : 0; x < width; ++x) {
        if (bit(reach, x) && ends_in_future(i, s + x)) return found(i, s + x);
      }
      std::vector<std::uint64_t>& match = matches[sketch_.of_element[i]];
      if (match.empty()) {
        match.assign(words, 0);
        for (std::size_t x = 0; x + len < width; ++x) {
          if (plan_.same(span.start, s + x, len)) match[x / 64] |= 1ull << (x % 64);
        }
      }
      // next = (reach & match) << len, dropping bits past the plan's end.
      const std::size_t word_shift = len / 64;
      const std::size_t bit_shift = len % 64;
      for (std::size_t w = words; w-- > word_shift;) {
        const std::size_t from = w - word_shift;
        std::uint64_t value = (reach[from] & match[from]) << bit_shift;
        if (bit_shift != 0 && from > 0) value |= (reach[from - 1] & match[from - 1]) >> (64 - bit_shift);
        next[w] = value;
      }
      if (width % 64 != 0) next[words - 1] &= (1ull << (width % 64)) - 1;
    }
    reach.swap(next);
  }
  return bit(reach, n - s) != 0;  // the whole sketch done exactly at the plan's end
}

}  // namespace plots::detail

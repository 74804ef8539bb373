#include "sketch_alignment.h"

#include <algorithm>
#include <cassert>
#include <map>

namespace plots::detail {

SketchLabels::SketchLabels(const std::vector<std::string>& sketch) {
  std::map<std::string, std::uint32_t> ids;
  for (const std::string& label : sketch) {
    auto [it, fresh] = ids.try_emplace(label, static_cast<std::uint32_t>(names.size()));
    if (fresh) names.push_back(label);
    of_element.push_back(it->second);
  }
  occurrences.assign(names.size(), {});
  for (std::uint32_t i = 0; i < length(); ++i) occurrences[of_element[i]].push_back(i);
  next_occurrence.assign(of_element.size(), length());
  previous_occurrence.assign(of_element.size(), kNone);
  std::vector<std::uint32_t> last_seen(names.size(), kNone);
  for (std::uint32_t i = length(); i-- > 0;) {
    if (last_seen[of_element[i]] != kNone) {
      next_occurrence[i] = last_seen[of_element[i]];
      previous_occurrence[last_seen[of_element[i]]] = i;
    }
    last_seen[of_element[i]] = i;
  }
  const std::size_t labels = names.size();
  if (labels * (static_cast<std::size_t>(length()) + 1) <= kMaxPrefixCounts) {
    prefix_counts.assign(labels * (static_cast<std::size_t>(length()) + 1), 0);
    for (std::uint32_t i = 0; i < length(); ++i) {
      const std::uint32_t* before = prefix_counts.data() + i * labels;
      std::uint32_t* after = prefix_counts.data() + (i + 1) * labels;
      for (std::size_t label = 0; label < labels; ++label) after[label] = before[label];
      ++after[of_element[i]];
    }
  }
}

std::size_t SketchLabels::count(std::uint32_t label, std::uint32_t from, std::uint32_t to) const {
  if (from >= to) return 0;
  if (!prefix_counts.empty()) {
    const std::size_t labels = names.size();
    return prefix_counts[static_cast<std::size_t>(to) * labels + label] -
           prefix_counts[static_cast<std::size_t>(from) * labels + label];
  }
  const std::vector<std::uint32_t>& elements = occurrences[label];
  return static_cast<std::size_t>(std::lower_bound(elements.begin(), elements.end(), to) -
                                  std::lower_bound(elements.begin(), elements.end(), from));
}

std::uint32_t SketchLabels::next_of(std::uint32_t label, std::uint32_t from) const {
  const std::vector<std::uint32_t>& elements = occurrences[label];
  if (!prefix_counts.empty()) {
    if (from >= length()) return length();
    const std::uint32_t before = prefix_counts[static_cast<std::size_t>(from) * names.size() + label];
    return before < elements.size() ? elements[before] : length();
  }
  auto it = std::lower_bound(elements.begin(), elements.end(), from);
  return it == elements.end() ? length() : *it;
}

namespace {
// Stretches of elements up to this long are summed or searched directly;
// longer ones through the label occurrence lists.
constexpr std::uint32_t kDirectElements = 16;
// Exact cover searches for lengths only when the rest of the sketch has at
// most this many elements (see covers_exactly).
constexpr std::uint32_t kExactSearchElements = 64;
}  // namespace

AlignmentFitter::AlignmentFitter(const SketchLabels& sketch, const PlanRepeatIndex& plan,
                                 const std::vector<std::uint64_t>& position_stamp, std::size_t horizon)
    : sketch_(sketch), plan_(plan), position_stamp_(position_stamp), horizon_(horizon) {}

std::size_t AlignmentFitter::min_length(const std::vector<Span>& assignment, std::uint32_t from,
                                        std::uint32_t to) const {
  if (from >= to) return 0;
  if (to - from <= kDirectElements) {
    std::size_t total = 0;
    for (std::uint32_t i = from; i < to; ++i) {
      const Span& span = span_of(assignment, i);
      total += span.assigned() ? span.length : 1;
    }
    return total;
  }
  std::size_t total = to - from;
  for (std::uint32_t label = 0; label < assignment.size(); ++label) {
    if (assignment[label].assigned()) total += (assignment[label].length - 1) * sketch_.count(label, from, to);
  }
  return total;
}

std::size_t AlignmentFitter::assigned_length(const std::vector<Span>& assignment, std::uint32_t from,
                                             std::uint32_t to) const {
  if (from >= to) return 0;
  std::size_t total = 0;
  if (to - from <= kDirectElements) {
    for (std::uint32_t i = from; i < to; ++i) total += span_of(assignment, i).length;
    return total;
  }
  for (std::uint32_t label = 0; label < assignment.size(); ++label) {
    if (assignment[label].assigned()) total += assignment[label].length * sketch_.count(label, from, to);
  }
  return total;
}

std::uint32_t AlignmentFitter::next_assigned(const std::vector<Span>& assignment, std::uint32_t from) const {
  const std::uint32_t length = sketch_.length();
  for (std::uint32_t i = from; i < length && i < from + kDirectElements; ++i) {
    if (span_of(assignment, i).assigned()) return i;
  }
  if (from + kDirectElements >= length) return length;
  std::uint32_t first = length;
  for (std::uint32_t label = 0; label < assignment.size(); ++label) {
    if (assignment[label].assigned()) first = std::min(first, sketch_.next_of(label, from));
  }
  return first;
}

std::uint32_t AlignmentFitter::next_unassigned(const std::vector<Span>& assignment, std::uint32_t from) const {
  const std::uint32_t length = sketch_.length();
  for (std::uint32_t i = from; i < length && i < from + kDirectElements; ++i) {
    if (!span_of(assignment, i).assigned()) return i;
  }
  if (from + kDirectElements >= length) return length;
  std::uint32_t first = length;
  for (std::uint32_t label = 0; label < assignment.size(); ++label) {
    if (!assignment[label].assigned()) first = std::min(first, sketch_.next_of(label, from));
  }
  return first;
}

Tiling AlignmentFitter::tile(const std::vector<Span>& assignment, std::uint32_t from, std::uint32_t to,
                             std::size_t x0, std::size_t x1) const {
  Tiling result;
  if (x1 < x0) return result;
  const std::size_t length = x1 - x0;
  std::size_t unassigned = 0;
  std::size_t fixed = 0;
  std::uint32_t free_element = kNone;  // the first unassigned element
  bool one_free_label = true;          // every unassigned element carries the same label
  for (std::uint32_t i = from; i < to; ++i) {
    const Span& span = assignment[sketch_.of_element[i]];
    if (span.assigned()) {
      fixed += span.length;
    } else {
      ++unassigned;
      if (free_element == kNone) {
        free_element = i;
      } else if (sketch_.of_element[i] != sketch_.of_element[free_element]) {
        one_free_label = false;
      }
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
  if (one_free_label && length >= fixed + unassigned && (length - fixed) % unassigned == 0) {
    // Several instances of one unassigned label (c c between two r's): all
    // instances of a label are one sequence, so the split that gives each
    // the same length is the only one that can hold. Where it does, the
    // label is implied; where it does not, the stretch is left to the
    // general rule below (a loose sketch's instances may differ).
    const auto each = static_cast<std::uint32_t>((length - fixed) / unassigned);
    std::size_t position = x0;
    bool holds = true;
    for (std::uint32_t i = from; i < to && holds; ++i) {
      const Span& span = assignment[sketch_.of_element[i]];
      if (span.assigned()) {
        holds = plan_.same(span.start, position, span.length);
        position += span.length;
      } else {
        if (i == free_element) result.free_span = Span{static_cast<std::uint32_t>(position), each};
        holds = plan_.same(result.free_span.start, position, each);
        position += each;
      }
    }
    if (holds) {
      result.feasible = true;
      result.free_element = free_element;
      return result;
    }
    result.free_span = Span{};
  }
  if (fixed == 0) {
    result.feasible = length >= unassigned;
    return result;
  }
  // Several unassigned elements between assigned ones. An unassigned
  // element takes any non-empty stretch, so after one the reachable ends are
  // every position past the earliest, and only the earliest end of each run
  // of assigned elements in between matters: its first occurrence after the
  // previous unassigned element's earliest end. The assigned elements before
  // the first unassigned one are pinned to x0, those after the last one to
  // x1.
  std::uint32_t i = from;
  std::size_t low = x0;  // the earliest start of the current unassigned element
  for (; span_of(assignment, i).assigned(); ++i) {
    const Span& span = span_of(assignment, i);
    if (low + span.length > x1 || !plan_.same(span.start, low, span.length)) return result;
    low += span.length;
  }
  while (true) {
    const std::uint32_t run = i + 1;  // element i is unassigned and can start at `low`
    if (run == to) {
      result.feasible = low + 1 <= x1;
      return result;
    }
    if (!span_of(assignment, run).assigned()) {
      ++low;
      ++i;
      continue;
    }
    const std::uint32_t run_end = next_unassigned(assignment, run);
    const std::size_t run_length = min_length(assignment, run, std::min(run_end, to));
    if (run_end >= to) {
      result.feasible = x1 >= low + 1 + run_length && run_matches_at(assignment, run, to, x1 - run_length);
      return result;
    }
    const std::size_t y = first_run_occurrence(assignment, run, run_end, low + 1, x1);
    if (y == PlanRepeatIndex::npos) return result;
    low = y + run_length;
    i = run_end;
  }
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

bool AlignmentFitter::run_matches_at(const std::vector<Span>& assignment, std::uint32_t from, std::uint32_t to,
                                     std::size_t y) const {
  for (std::uint32_t i = from; i < to; ++i) {
    const Span& span = span_of(assignment, i);
    if (!plan_.same(span.start, y, span.length)) return false;
    y += span.length;
  }
  return true;
}

bool AlignmentFitter::run_prefix_ends_plan(const std::vector<Span>& assignment, std::uint32_t from, std::uint32_t to,
                                           std::size_t m) const {
  std::size_t position = plan_.size() - m;
  for (std::uint32_t i = from; i < to && m > 0; ++i) {
    const Span& span = span_of(assignment, i);
    const std::size_t part = std::min<std::size_t>(span.length, m);
    if (!plan_.same(span.start, position, part)) return false;
    position += part;
    m -= part;
  }
  return true;
}

std::size_t AlignmentFitter::first_run_occurrence(const std::vector<Span>& assignment, std::uint32_t from,
                                                  std::uint32_t to, std::size_t y, std::size_t limit) const {
  const std::size_t run_length = min_length(assignment, from, to);
  const Span& first = span_of(assignment, from);
  if (to - from >= 2 && run_length >= PlanRepeatIndex::kGramLength && limit <= plan_.size()) {
    // Each element's own actions recur wherever its label does, so the
    // occurrences of the first one are mostly instances the next element
    // does not follow, and over a long stretch there are many. A window
    // across the boundary of two elements occurs only where the pair does:
    // the candidates are the occurrences of the rarest of the windows at
    // the run's start and across its first boundaries, each shifted back
    // to where the run would start, in order (every occurrence of the run
    // is among them, so the first that matches is the same y'). A limit
    // past the plan's end is left to the scan below.
    constexpr std::size_t gram = PlanRepeatIndex::kGramLength;
    constexpr std::uint32_t kBoundariesTried = 4;
    Action window[gram];
    const std::vector<std::uint32_t>* best = nullptr;
    std::size_t best_offset = 0;
    std::size_t best_count = 0;
    auto consider = [&](std::size_t offset) {
      // The run's actions [offset, offset + gram), element by element.
      std::uint32_t i = from;
      std::size_t element_start = 0;
      while (element_start + span_of(assignment, i).length <= offset) element_start += span_of(assignment, i++).length;
      for (std::size_t k = 0; k < gram; ++k) {
        while (offset + k >= element_start + span_of(assignment, i).length) element_start += span_of(assignment, i++).length;
        window[k] = plan_[span_of(assignment, i).start + (offset + k - element_start)];
      }
      const std::vector<std::uint32_t>* ends = plan_.ends_of_sequence(window, gram);
      std::size_t count = 0;
      if (ends != nullptr) {
        const auto low = std::lower_bound(ends->begin(), ends->end(), y + offset + gram);
        const auto high = std::upper_bound(low, ends->end(), limit - run_length + offset + gram);
        count = static_cast<std::size_t>(high - low);
      }
      if (best == nullptr || count < best_count) {
        best = ends;
        best_offset = offset;
        best_count = count;
      }
    };
    if (y + run_length > limit) return PlanRepeatIndex::npos;
    consider(0);
    std::size_t boundary = 0;
    // A handful of candidates is cheaper to check than another window.
    constexpr std::size_t kFewCandidates = 4;
    for (std::uint32_t i = from; i + 1 < to && i < from + kBoundariesTried && best_count > kFewCandidates; ++i) {
      boundary += span_of(assignment, i).length;
      consider(std::min(boundary >= gram / 2 ? boundary - gram / 2 : 0, run_length - gram));
    }
    if (best == nullptr || best_count == 0) return PlanRepeatIndex::npos;
    for (auto it = std::lower_bound(best->begin(), best->end(), y + best_offset + gram); it != best->end(); ++it) {
      const std::size_t candidate = *it - gram - best_offset;
      if (candidate + run_length > limit) break;
      if (run_matches_at(assignment, from, to, candidate)) return candidate;
    }
    return PlanRepeatIndex::npos;
  }
  // An occurrence lies in the plan: a limit past its end (open_stretch_fits
  // allows for actions still to come) is cut there, so that no comparison
  // reads past the last action.
  limit = std::min(limit, plan_.size());
  while (y + run_length <= limit) {
    y = plan_.next_occurrence(first.start, first.length, y, limit - run_length + 1);
    if (y == PlanRepeatIndex::npos || y + run_length > limit) return PlanRepeatIndex::npos;
    if (run_matches_at(assignment, from + 1, to, y + first.length)) return y;
    ++y;
  }
  return PlanRepeatIndex::npos;
}

std::size_t AlignmentFitter::latest_start(const std::vector<Span>& assignment, std::uint32_t element,
                                         std::size_t start, std::uint32_t target) const {
  const std::uint32_t length = sketch_.length();
  const std::size_t min_rest = min_length(assignment, element, length);
  const std::size_t slack = start + min_rest <= horizon_ ? horizon_ - start - min_rest : 0;
  std::size_t latest = start + assigned_length(assignment, element, target);
  for (std::uint32_t label = 0; label < assignment.size(); ++label) {
    if (assignment[label].assigned()) continue;
    const std::size_t before = sketch_.count(label, element, target);
    if (before == 0) continue;
    latest += before * (1 + slack / sketch_.count(label, element, length));
  }
  return latest;
}

bool AlignmentFitter::open_stretch_fits(const std::vector<Span>& assignment, std::uint32_t element, std::size_t start,
                                        std::size_t n) const {
  const std::uint32_t length = sketch_.length();
  if (!exact_cover_ || element >= length || span_of(assignment, element).assigned()) return true;
  const std::uint32_t run = next_assigned(assignment, element);
  if (run >= length) return true;
  if (start + min_length(assignment, element, length) > horizon_) return false;
  const std::size_t latest = latest_start(assignment, element, start, run);
  const std::uint32_t run_end = next_unassigned(assignment, run);
  const std::size_t run_length = min_length(assignment, run, run_end);
  if (n < latest + run_length) return true;  // the run can still come
  return first_run_occurrence(assignment, run, run_end, start + (run - element), latest + run_length) !=
         PlanRepeatIndex::npos;
}

// The search behind fits_horizon. Call E(i) the positions x <= n such that
// elements [j, i) can exactly cover the plan's [s, x); the rest of the sketch
// fits if some element i can be in progress at n from some x in E(i) with
// the elements after it at their minimum length, or E(L) holds n. Since
// unassigned elements take any non-empty stretch, after an unassigned
// element u E is every position past low(u) = min E(u), and after a run of
// assigned elements it is where that run's sequence occurs from there on.
// The earliest completion T(i) = low(i) + min_length([i, L)) never
// decreases along the sketch, so the unassigned elements that can be
// reached with T <= H come first, and of those the last one, u*, is the one
// best placed to be in progress at n (the fewest actions after it). An
// element of an assigned run before u* being in progress at n would put u*
// in progress too, so only three cases remain, all about u* and the run R
// right after it: u* is in progress; an element of R is (the plan's last m
// actions begin R, the largest m is the best); or R is the sketch's tail
// and ends exactly at n.
bool AlignmentFitter::fits_horizon(const std::vector<Span>& assignment, std::uint32_t element, std::size_t start,
                                   std::size_t n, HorizonWalk& walk) const {
  assert(n == plan_.size());
  const std::uint32_t j = element;
  const std::size_t s = start;
  const std::uint32_t length = sketch_.length();
  if (j == length) return s == n;
  const Span& current = span_of(assignment, j);
  const std::size_t after_current = min_length(assignment, j + 1, length);
  if (current.assigned()) {
    // Its alignment is pinned: it must run past the plan's end.
    if (s + current.length <= n) return false;
    if (s < n && !plan_.same(current.start, s, n - s)) return false;
    return s + current.length + after_current <= horizon_;
  }
  if (std::max(n, s + 1) + after_current <= horizon_) return true;  // the common case: j is still in progress
  if (s + 1 + after_current > horizon_) return false;              // T(j) > H: nothing after j fits either

  advance(assignment, j, s, n, walk);
  const std::uint32_t u = walk.element;
  const std::size_t low = walk.low;
  if (n + min_length(assignment, u + 1, length) <= horizon_) return true;  // u* in progress at n
  const std::uint32_t run_end = next_unassigned(assignment, u + 1);
  const std::size_t run_length = min_length(assignment, u + 1, run_end);  // all assigned: their exact length
  const std::size_t after_run = min_length(assignment, run_end, length);
  if (run_length > 0 && n > low) {
    // An element of R in progress: R starts at n - m, after u*'s earliest
    // end, and ends by the horizon less what follows it.
    const std::size_t m_max = std::min(run_length - 1, n - low - 1);
    const std::size_t m_min = n + run_length + after_run > horizon_ ? n + run_length + after_run - horizon_ : 0;
    for (std::size_t m = m_max + 1; m-- > m_min;) {
      if (m == 0 || run_prefix_ends_plan(assignment, u + 1, run_end, m)) return true;
    }
  }
  // R is the tail and ends exactly at n.
  return run_end == length && n >= low + 1 + run_length && run_matches_at(assignment, u + 1, run_end, n - run_length);
}

void AlignmentFitter::advance(const std::vector<Span>& assignment, std::uint32_t anchor, std::size_t start,
                              std::size_t n, HorizonWalk& walk) const {
  const std::uint32_t length = sketch_.length();
  const bool resumable = walk.anchor_element == anchor && walk.anchor_start == start && walk.computed_at <= n &&
                         (walk.computed_at == 0 || position_stamp_[walk.computed_at - 1] == walk.stamp);
  if (!resumable) {
    walk = HorizonWalk{};
    walk.anchor_element = anchor;
    walk.anchor_start = static_cast<std::uint32_t>(start);
    walk.element = anchor;
    walk.low = static_cast<std::uint32_t>(start);
    walk.scan = walk.low + 1;
  }
  while (!walk.blocked) {
    const std::uint32_t u = walk.element;
    const std::uint32_t run = next_assigned(assignment, u + 1);
    if (run > u + 1) {
      // Unassigned elements u+1 .. run-1: each can start one action after
      // the previous one, as long as that is within the plan. T stays the
      // same along them.
      const std::size_t reach = std::min<std::size_t>(run - 1 - u, n - walk.low);
      walk.element += static_cast<std::uint32_t>(reach);
      walk.low += static_cast<std::uint32_t>(reach);
      if (walk.element < run - 1) break;
      walk.scan = walk.low + 1;
    }
    if (run >= length) break;  // walk.element is the last unassigned element
    const std::uint32_t run_end = next_unassigned(assignment, run);
    if (run_end >= length) break;  // the run is the tail: fits_horizon checks it against n itself
    // The earliest occurrence of the run starting after walk.low.
    const std::size_t run_length = min_length(assignment, run, run_end);
    const std::size_t y = first_run_occurrence(assignment, run, run_end, walk.scan, n);
    if (y == PlanRepeatIndex::npos) {
      // None ends within the plan: it can only start where it would end
      // past n.
      if (n + 1 > run_length) walk.scan = std::max<std::uint32_t>(walk.scan, static_cast<std::uint32_t>(n + 1 - run_length));
      break;
    }
    walk.scan = static_cast<std::uint32_t>(y);
    const std::size_t low = y + run_length;
    if (low + min_length(assignment, run_end, length) > horizon_) {
      walk.blocked = true;  // T of the next unassigned element exceeds H, and T never decreases
      break;
    }
    walk.element = run_end;
    walk.low = static_cast<std::uint32_t>(low);
    walk.scan = walk.low + 1;
  }
  walk.computed_at = static_cast<std::uint32_t>(n);
  walk.stamp = n > 0 ? position_stamp_[n - 1] : 0;
}

bool AlignmentFitter::covers_exactly(const std::vector<Span>& assignment, const std::vector<Gap>& gaps,
                                     std::initializer_list<Gap> stretches, std::uint32_t element, std::size_t start,
                                     LengthAtLeast bound) const {
  if (!exact_cover_) return true;
  if (start > horizon_) return false;
  // One unknown per unassigned label that occurs in some stretch.
  LengthSystem& system = lengths_.system;
  std::vector<std::uint32_t>& unknown_of = lengths_.unknown_of;
  std::vector<std::int64_t>& count = lengths_.count;
  system.clear();
  unknown_of.assign(assignment.size(), kNone);
  count.assign(assignment.size(), 0);
  auto add = [&](std::uint32_t first, std::uint32_t end, std::size_t width) {
    system.add_equation(static_cast<std::int64_t>(width) - static_cast<std::int64_t>(assigned_length(assignment, first, end)));
    if (end - first <= kDirectElements) {
      for (std::uint32_t i = first; i < end; ++i) {
        if (!span_of(assignment, i).assigned()) ++count[sketch_.of_element[i]];
      }
    } else {
      for (std::uint32_t label = 0; label < assignment.size(); ++label) {
        if (!assignment[label].assigned()) count[label] = static_cast<std::int64_t>(sketch_.count(label, first, end));
      }
    }
    for (std::uint32_t label = 0; label < assignment.size(); ++label) {
      if (count[label] == 0) continue;
      if (unknown_of[label] == kNone) {
        unknown_of[label] = system.add_unknown(label == bound.label ? static_cast<std::int64_t>(bound.length) : 1);
      }
      system.add_term(unknown_of[label], count[label]);
      count[label] = 0;
    }
  };
  add(element, sketch_.length(), horizon_ - start);
  for (const Gap& gap : gaps) add(gap.first, gap.end, gap.stop - gap.start);
  for (const Gap& stretch : stretches) {
    if (stretch.stop < stretch.start) return false;
    add(stretch.first, stretch.end, stretch.stop - stretch.start);
  }
  // Near the sketch's end few elements share the remaining actions and the
  // lengths pin alignments down; far from it almost every total is
  // reachable, a search would mostly run out of budget (H = 10^5: five times
  // the tracker's time), so there only the signs and gcds are checked.
  const std::size_t budget = sketch_.length() - std::min(element, sketch_.length()) <= kExactSearchElements ? 4096 : 0;
  return system.solve(budget) != LengthAnswer::unsolvable;
}

}  // namespace plots::detail

#include "sketch_evidence.h"

#include <algorithm>

namespace plots::detail {

namespace {
// Elements [first, end) exactly covering plan positions [start, stop).
Gap stretch(std::uint32_t first, std::uint32_t end, std::size_t start, std::size_t stop) {
  return Gap{first, end, static_cast<std::uint32_t>(start), static_cast<std::uint32_t>(stop)};
}
}  // namespace

SketchEvidence::SketchEvidence(const SketchLabels& sketch, const PlanRepeatIndex& plan, const AlignmentFitter& fitter)
    : sketch_(sketch), plan_(plan), fitter_(fitter) {}

// The main subtask of a hypothesis anchored at element j: the first element
// at or after j whose label is unassigned and recurs later in the sketch.
// Its earlier instances, if any, lie in gaps, against which an assignment is
// checked.
std::uint32_t SketchEvidence::main_subtask(const HypothesisRecord& record, std::uint32_t j) const {
  // The first occurrence at or after j of each unassigned label; only one
  // that is not the label's last occurrence can repeat.
  std::uint32_t first = kNone;
  for (std::uint32_t label = 0; label < record.assignment.size(); ++label) {
    if (record.assignment[label].assigned()) continue;
    const std::uint32_t i = sketch_.next_of(label, j);
    if (i < sketch_.length() && sketch_.next_occurrence[i] < sketch_.length()) first = std::min(first, i);
  }
  return first;
}

// The unassigned label whose next two instances at or after j come first:
// the element of the first of them, or kNone.
std::uint32_t SketchEvidence::earliest_repeat(const std::vector<Span>& assignment, std::uint32_t j) const {
  std::uint32_t first = kNone;
  std::uint32_t second = sketch_.length();
  for (std::uint32_t label = 0; label < assignment.size(); ++label) {
    if (assignment[label].assigned()) continue;
    const std::uint32_t i = sketch_.next_of(label, j);
    if (i < sketch_.length() && sketch_.next_occurrence[i] < second) {
      first = i;
      second = sketch_.next_occurrence[i];
    }
  }
  return first;
}

std::uint32_t SketchEvidence::first_assigned_after(const HypothesisRecord& record, std::uint32_t j) const {
  const std::uint32_t i = fitter_.next_assigned(record.assignment, j + 1);
  return i < sketch_.length() ? i : kNone;
}

bool SketchEvidence::has_unassigned(const std::vector<Span>& assignment, std::uint32_t from, std::uint32_t to) const {
  return from < to && fitter_.next_unassigned(assignment, from) < to;
}

// Gives `label` the sequence `span` in `assignment`; false if it already has
// a different one.
bool SketchEvidence::assign(std::vector<Span>& assignment, std::uint32_t label, Span span) const {
  Span& current = assignment[label];
  if (current.assigned()) return current.length == span.length && plan_.same(current.start, span.start, span.length);
  current = span;
  return true;
}

// A child's assignment with newly assigned labels: every gap holding one of
// them must still be coverable. A gap left with a single unassigned element
// forces that element's span, so its label is assigned too (implied), which
// can settle further gaps; gaps left with no unassigned element are resolved
// (their positions are forced and have just been checked).
bool SketchEvidence::settle_gaps(std::vector<Span>& assignment, const std::vector<Span>& before,
                                 std::vector<Gap>& gaps) const {
  auto touched = [&](const Gap& gap) {
    for (std::uint32_t label = 0; label < assignment.size(); ++label) {
      if (assignment[label].assigned() && !before[label].assigned() && sketch_.count(label, gap.first, gap.end) > 0) {
        return true;
      }
    }
    return false;
  };
  for (bool implied = true; implied;) {
    implied = false;
    for (const Gap& gap : gaps) {
      if (!touched(gap)) continue;
      const Tiling tiling = fitter_.tile(assignment, gap.first, gap.end, gap.start, gap.stop);
      if (!tiling.feasible) return false;
      if (tiling.free_element != kNone) {
        assignment[sketch_.of_element[tiling.free_element]] = tiling.free_span;
        implied = true;
      }
    }
  }
  std::vector<Gap> kept;
  kept.reserve(gaps.size());
  for (const Gap& gap : gaps) {
    if (has_unassigned(assignment, gap.first, gap.end)) kept.push_back(gap);
  }
  gaps.swap(kept);
  return true;
}

bool SketchEvidence::locate_in_gap(const std::vector<Span>& assignment, const std::vector<Gap>& gaps,
                                   std::uint32_t element, GapInstance& instance) const {
  for (const Gap& gap : gaps) {
    if (element < gap.first || element >= gap.end) continue;
    instance.earliest_start = gap.start + fitter_.min_length(assignment, gap.first, element);
    instance.latest_stop = gap.stop - fitter_.min_length(assignment, element + 1, gap.end);
    instance.start_fixed = fitter_.next_unassigned(assignment, gap.first) == element;
    instance.end_fixed = fitter_.next_unassigned(assignment, element + 1) >= gap.end;
    return true;
  }
  return false;
}

// The first unassigned element at or after j whose label also occurs before
// the anchor, in a gap (an unassigned label's occurrences before the anchor
// all lie in gaps).
std::uint32_t SketchEvidence::gap_repeat_subtask(const std::vector<Span>& assignment, std::uint32_t j) const {
  std::uint32_t first = kNone;
  for (std::uint32_t label = 0; label < assignment.size(); ++label) {
    if (assignment[label].assigned()) continue;
    const std::uint32_t i = sketch_.next_of(label, j);
    if (i < sketch_.length() && sketch_.previous_occurrence[i] != kNone && sketch_.previous_occurrence[i] < j) {
      first = std::min(first, i);
    }
  }
  return first;
}

// The hypotheses for which the plan's end is consistent evidence:
//  * main subtask b (an instance f in the open stretch, the next one g): for
//    every length l, the earliest instance p[q, q+l) equal to the one ending
//    the plan, p[n-l, n), such that the elements before f and between f and
//    g can cover the stretches around them; the label of a stretch holding
//    exactly one unassigned element is assigned too (implied); b and implied
//    labels must fit every earlier gap holding them;
//  * gap repeat: the first unassigned element after the anchor whose label
//    also occurs in a gap, when that earlier instance's start or end is
//    fixed: for every length l with p[n-l, n) equal to it there, that label
//    gets p[n-l, n) (see GapInstance);
//  * an assigned subtask that is the next known element: its sequence
//    repeating at the plan's end anchors the alignment after it.
// A gap left with one unassigned element implies that element's label.
void SketchEvidence::instantiate(std::uint32_t parent_index, const HypothesisRecord& parent, std::size_t n,
                                 const std::function<bool(HypothesisRecord)>& offer) const {
  const std::uint32_t j = parent.element;
  const std::size_t s = parent.start;
  if (j >= sketch_.length() || span_of(parent, j).assigned() || n <= s) return;
  // Copied: offering children may reallocate the record's storage.
  const std::vector<Span> base = parent.assignment;
  const std::vector<Gap> base_gaps = parent.gaps;
  const std::uint32_t assigned = first_assigned_after(parent, j);
  const std::uint32_t f = main_subtask(parent, j);
  const std::uint32_t g = f == kNone ? kNone : sketch_.next_occurrence[f];
  const std::uint32_t later = gap_repeat_subtask(base, j);
  GapInstance gap_instance;
  const GapInstance* earlier =
      later != kNone && locate_in_gap(base, base_gaps, sketch_.previous_occurrence[later], gap_instance) ? &gap_instance
                                                                                                           : nullptr;

  // Builds and offers the child anchored after element `last`, whose new
  // stretches (elements, plan range) were covered as `pieces` found.
  struct Piece {
    std::uint32_t first, end;
    std::size_t start, stop;
    Tiling tiling;
  };
  auto try_child = [&](std::uint32_t last, std::vector<Span> assignment, const std::vector<Piece>& pieces,
                       std::size_t entered = 0) {
    for (const Piece& piece : pieces) {
      const Tiling& tiling = piece.tiling;
      if (tiling.free_element != kNone &&
          !assign(assignment, sketch_.of_element[tiling.free_element], tiling.free_span)) {
        return false;
      }
    }
    HypothesisRecord child;
    child.gaps = base_gaps;
    if (!settle_gaps(assignment, base, child.gaps)) return false;
    for (const Piece& piece : pieces) {
      // An implied label may recur in the other piece: check both again
      // with the final assignment.
      if (!fitter_.tile(assignment, piece.first, piece.end, piece.start, piece.stop).feasible) return false;
      if (has_unassigned(assignment, piece.first, piece.end)) {
        child.gaps.push_back(Gap{piece.first, piece.end, static_cast<std::uint32_t>(piece.start),
                                 static_cast<std::uint32_t>(piece.stop)});
      }
    }
    child.assignment = std::move(assignment);
    child.element = last + 1;
    child.start = static_cast<std::uint32_t>(n);
    if (entered > 0) {
      // Anchored inside the assigned element `last`, `entered` actions in.
      child.element = last;
      child.start = static_cast<std::uint32_t>(n - entered);
    }
    child.created_at = static_cast<std::uint32_t>(n);
    child.parent = parent_index;
    child.status = HypothesisStatus::active;
    return offer(std::move(child));
  };

  // The repeats of the label of f whose next instance is g (every element
  // from j to g unassigned), its first instance starting by `latest`.
  auto repeats = [&](std::uint32_t f, std::uint32_t g, std::size_t latest) {
    const std::size_t min_prefix = fitter_.min_length(base, j, f);
    const std::size_t min_gap = fitter_.min_length(base, f + 1, g);
    const std::size_t q_low = s + min_prefix;
    if (n >= q_low + min_gap + 2) {
      const std::size_t max_length = (n - q_low - min_gap) / 2;
      // One candidate: b = p[q, q+l), its later instance p[n-l, n).
      auto try_instance = [&](std::size_t q, std::size_t l) {
        const std::size_t x = q + l;
        const Tiling before = fitter_.tile(base, j, f, s, q);
        if (!before.feasible) return false;
        const Tiling between = fitter_.tile(base, f + 1, g, x, n - l);
        if (!between.feasible) return false;
        std::vector<Span> assignment = base;
        assignment[sketch_.of_element[f]] = Span{static_cast<std::uint32_t>(q), static_cast<std::uint32_t>(l)};
        return try_child(g, std::move(assignment), {Piece{j, f, s, q, before}, Piece{f + 1, g, x, n - l, between}});
      };
      if (f == j) {
        // b is the current element, so its first instance starts at the
        // anchor: the candidates are the lengths l for which the plan's
        // last l actions repeat p[s, s+l), shortest first.
        for (std::size_t l = plan_.next_suffix_starting_at(s, 1, max_length); l != PlanRepeatIndex::npos;
             l = l < max_length ? plan_.next_suffix_starting_at(s, l + 1, max_length) : PlanRepeatIndex::npos) {
          try_instance(s, l);
        }
      } else {
        // The earliest consistent instance for each length l: candidates in
        // order of where the earlier instance ends (x), then of length. Only
        // ends where the shortest length not yet instantiated repeats can
        // give a new child, so the scan jumps from one such end to the next.
        // Which lengths have a child, grown as lengths are found: sized
        // max_length + 1 at once, it cost O(n) a call for an early anchor.
        std::vector<char> found;
        auto is_found = [&](std::size_t l) { return l < found.size() && found[l] != 0; };
        std::size_t shortest_open = 1;  // no child yet for this length
        std::size_t x = q_low + 1;
        // With every element between the instances assigned, [x, n - l)
        // must be exactly min_gap long: only l = n - x - min_gap can hold
        // (tile refuses every other), so the lengths below it are skipped.
        const bool gap_pinned = !has_unassigned(base, f + 1, g);
        while (shortest_open <= max_length) {
          x = plan_.next_suffix_occurrence(shortest_open, std::max(x, q_low + shortest_open),
                                           std::min(n - min_gap - shortest_open, latest + shortest_open) + 1);
          if (x == PlanRepeatIndex::npos) break;
          const std::size_t repeat = plan_.suffix_match(x);
          for (std::size_t l = gap_pinned ? n - x - min_gap : shortest_open; l <= repeat && l <= max_length; ++l) {
            if (x < q_low + l || x + min_gap + l > n) break;
            if (!is_found(l) && try_instance(x - l, l)) {
              if (found.size() <= l) found.resize(l + 1, 0);
              found[l] = 1;
            }
          }
          while (shortest_open <= max_length && is_found(shortest_open)) ++shortest_open;
          ++x;
        }
      }
    }
  };
  if (f != kNone) repeats(f, g, n);
  // A label repeating before the main subtask's next instance (r c c r: c)
  // is instantiated too: the guesses expect its second instance, and
  // without this its assignment would wait for the main subtask to repeat.
  // Its first instance starts within the bound exact cover puts on where
  // that element can start, however many elements precede it (on random
  // sketches the main subtask's next instance is often a dozen elements
  // away, and a periodic stretch between, such as s4 s4 s4, explained by
  // no hypothesis that can still be true, filled the beam with chance ones
  // that split it).
  const std::uint32_t nested = f == kNone ? kNone : earliest_repeat(base, j);
  if (nested != kNone && sketch_.next_occurrence[nested] < g &&
      (assigned == kNone || assigned > sketch_.next_occurrence[nested])) {
    repeats(nested, sketch_.next_occurrence[nested], fitter_.latest_start(base, j, s, nested));
  }

  // Gap repeat: the label of an element e in a gap recurs at element
  // `later` after the anchor, and that instance ends the plan. Only an
  // earlier instance whose start or end the hypothesis fixes counts (see
  // GapInstance and docs/agents.md, "The gap rule"), unless the later
  // instance is the current element, whose start the anchor fixes.
  if (earlier && (earlier->start_fixed || earlier->end_fixed || later == j)) {
    const std::size_t min_before = fitter_.min_length(base, j, later);  // elements j..later-1 precede it
    const std::size_t longest = std::min(n - s >= min_before ? n - s - min_before : 0,
                                         earlier->latest_stop - earlier->earliest_start);
    // Candidate lengths l, shortest first: the plan's last l actions equal
    // the earlier instance's l actions from its fixed start, or up to its
    // fixed end. The later instance starts at the anchor if it is the
    // current element, which fixes l.
    std::vector<std::size_t> lengths;
    auto from_start = [&](std::size_t l) { return earlier->start_fixed && plan_.same(earlier->earliest_start, n - l, l); };
    auto from_end = [&](std::size_t l) { return earlier->end_fixed && plan_.same(earlier->latest_stop - l, n - l, l); };
    if (later == j) {
      // With neither end fixed, the earlier instance is anywhere in the
      // gap's window: this instance so far, at least two actions (one
      // recurs almost anywhere), occurring there is a candidate; settling
      // the gap then checks the rest of it can be covered around it.
      auto in_window = [&](std::size_t l) {
        if (earlier->start_fixed || earlier->end_fixed || l < 2 || earlier->earliest_start + l > n) return false;
        if (earlier->earliest_start + l > earlier->latest_stop) return false;
        const std::size_t q = plan_.next_occurrence(s, l, earlier->earliest_start, earlier->latest_stop - l + 1);
        return q != PlanRepeatIndex::npos;
      };
      if (n - s <= longest && (from_start(n - s) || from_end(n - s) || in_window(n - s))) lengths.push_back(n - s);
    } else if (longest >= 1) {
      const std::size_t up_to_end = earlier->end_fixed ? std::min(longest, plan_.suffix_match(earlier->latest_stop)) : 0;
      std::size_t next_from_start = earlier->start_fixed && earlier->earliest_start < n
                                        ? plan_.next_suffix_starting_at(earlier->earliest_start, 1, longest)
                                        : PlanRepeatIndex::npos;
      for (std::size_t l = 1; l <= up_to_end; ++l) lengths.push_back(l);
      while (next_from_start != PlanRepeatIndex::npos) {
        if (next_from_start > up_to_end) lengths.push_back(next_from_start);
        next_from_start = next_from_start < longest
                              ? plan_.next_suffix_starting_at(earlier->earliest_start, next_from_start + 1, longest)
                              : PlanRepeatIndex::npos;
      }
    }
    for (std::size_t l : lengths) {
      const Tiling before = fitter_.tile(base, j, later, s, n - l);
      if (!before.feasible) continue;
      std::vector<Span> assignment = base;
      assignment[sketch_.of_element[later]] = Span{static_cast<std::uint32_t>(n - l), static_cast<std::uint32_t>(l)};
      try_child(later, std::move(assignment), {Piece{j, later, s, n - l, before}});
    }
  }

  if (assigned != kNone && (f == kNone || assigned < g)) {
    const Span target = base[sketch_.of_element[assigned]];
    const std::size_t unassigned_before = assigned - j;  // elements j..assigned-1, all unassigned
    if (n >= s + unassigned_before + target.length && plan_.same(target.start, n - target.length, target.length)) {
      const std::size_t stop = n - target.length;
      try_child(assigned, base, {Piece{j, assigned, s, stop, fitter_.tile(base, j, assigned, s, stop)}});
    }
    // Entering it: the plan's last kEntered actions begin its sequence. The
    // child stands inside the assigned subtask, so the rest of it comes as
    // suggestions from the assignment, and the first action that differs
    // drops the child.
    constexpr std::size_t kEntered = 2;
    if (target.length > kEntered && n >= s + unassigned_before + kEntered &&
        plan_.same(target.start, n - kEntered, kEntered)) {
      const std::size_t stop = n - kEntered;
      try_child(assigned, base, {Piece{j, assigned, s, stop, fitter_.tile(base, j, assigned, s, stop)}}, kEntered);
    }
  }
}

// The current element j repeats a label seen in a gap: assume this instance
// is the earlier one again, and as long as possible (it starts as early as
// the gap allows if only its end is fixed; later starts come next). With
// neither end fixed, the earlier instance is anywhere in the gap's window,
// so only once this instance has begun can its actions so far place it:
// the earliest start in the window that agrees with them is taken.
bool SketchEvidence::gap_repeat_guesses(const HypothesisRecord& record, std::size_t n, const Take& take,
                                        bool exact) const {
  const std::uint32_t j = record.element;
  const std::size_t s = record.start;
  const std::uint32_t e = sketch_.previous_occurrence[j];
  if (e == kNone) return false;
  GapInstance earlier;
  if (!locate_in_gap(record.assignment, record.gaps, e, earlier)) return false;
  const std::size_t done = n - s;
  if (!(earlier.start_fixed || earlier.end_fixed) && done == 0) return false;  // nothing places it yet
  if (s + done + 1 + fitter_.min_length(record.assignment, j + 1, sketch_.length()) > fitter_.horizon()) return false;
  if (exact && !fitter_.covers_exactly(record.assignment, record.gaps, {}, j, s, {sketch_.of_element[j], done + 1})) {
    return false;
  }
  // Starts q of an earlier instance that repeats what this one has done so
  // far and goes on past it, earliest first.
  for (std::size_t q = earlier.earliest_start; q + done + 1 <= earlier.latest_stop;) {
    if (done == 0 || plan_.same(q, s, done)) {
      support_ = done;
      if (take(plan_[q + done])) return true;
    }
    if (earlier.start_fixed) return false;
    // Only starts that still leave the instance inside the window count.
    q = done == 0 ? q + 1 : plan_.next_occurrence(s, done, q + 1, earlier.latest_stop - done);
    if (q == PlanRepeatIndex::npos) return false;
  }
  return false;
}

// Without a gap repeat: the next element whose actions the hypothesis knows
// (an assigned one, or the main subtask's second instance, which repeats the
// first) is assumed to start as soon as possible and the main subtask to be
// as long as possible; the plan's end is matched against that element's
// beginning. "Possible" includes the horizon: the elements after the target
// need their minimum length before it, and if they are all assigned (none
// can stretch), the target must end exactly that far before the horizon.
// Without this the last repeating subtask (Island's get_gold, get_gold) is
// guessed to start at every step from the moment it could first fit.
bool SketchEvidence::guesses(const HypothesisRecord& record, std::size_t n, const Take& take, bool exact) const {
  const std::uint32_t j = record.element;
  const std::size_t s = record.start;
  const std::size_t horizon = fitter_.horizon();
  if (gap_repeat_guesses(record, n, take, exact)) return true;
  const std::uint32_t assigned = first_assigned_after(record, j);
  const std::uint32_t f = main_subtask(record, j);
  const std::uint32_t g = f == kNone ? kNone : sketch_.next_occurrence[f];
  const bool to_assigned = assigned != kNone && (f == kNone || assigned < g);
  if (!to_assigned && f == kNone) return false;
  // Where the guessed element can end: the elements after it need their
  // minimum length, and if none of them can stretch (all assigned), it must
  // end exactly there. False if the rest cannot fit at all.
  bool rest_stretches = false;
  std::size_t end_limit = 0;  // the target ends at or (exactly, if fixed) here
  auto limit_after = [&](std::uint32_t target) {
    rest_stretches = fitter_.next_unassigned(record.assignment, target + 1) < sketch_.length();
    const std::size_t min_rest = fitter_.min_length(record.assignment, target + 1, sketch_.length());
    if (min_rest > horizon) return false;
    end_limit = horizon - min_rest;
    return true;
  };

  // A later element whose label has an instance with a fixed start in a gap
  // is known as well: if it comes before the other known elements, assume
  // it starts as soon as possible and repeats that instance. Without this,
  // every element up to the main subtask's next instance or an assigned one
  // is a first instance to the guesses, however much of it a gap shows.
  const std::uint32_t later = gap_repeat_subtask(record.assignment, j);
  GapInstance earlier;
  if (later != kNone && later > j && (!to_assigned || later < assigned) && (f == kNone || later < g) &&
      locate_in_gap(record.assignment, record.gaps, sketch_.previous_occurrence[later], earlier) &&
      earlier.start_fixed && limit_after(later)) {
    const std::size_t unassigned_before = later - j;  // elements j..later-1, all unassigned
    const std::size_t longest = earlier.latest_stop - earlier.earliest_start;
    // It needs one more action at least, so it must be able to end after n.
    if (longest >= 1 && n >= s + unassigned_before && n + 1 <= end_limit) {
      const std::uint32_t label = sketch_.of_element[later];
      for (std::size_t m = std::min(longest - 1, n - s - unassigned_before) + 1; m-- > 0;) {
        if (m > 0 && !plan_.same(earlier.earliest_start, n - m, m)) continue;
        if (exact && !fitter_.covers_exactly(record.assignment, record.gaps, {stretch(j, later, s, n - m)}, later,
                                             n - m, {label, m + 1})) {
          continue;
        }
        support_ = m;
        if (take(plan_[earlier.earliest_start + m])) return true;
      }
    }
  }

  if (to_assigned) {
    if (!limit_after(assigned)) return false;
    const Span span = record.assignment[sketch_.of_element[assigned]];
    const std::size_t unassigned_before = assigned - j;
    if (n < s + unassigned_before) return false;
    // m actions of the target already done: the longest proper prefix of
    // its sequence that ends the plan first, leaving every element before
    // it at least one action.
    const std::size_t m_max = std::min<std::size_t>(span.length - 1, n - s - unassigned_before);
    for (std::size_t m = m_max + 1; m-- > 0;) {
      const std::size_t end = n - m + span.length;
      if (end > end_limit || (!rest_stretches && end != end_limit)) continue;
      if (!(m == 0 || plan_.same(span.start, n - m, m))) continue;
      if (exact &&
          !fitter_.covers_exactly(record.assignment, record.gaps, {stretch(j, assigned, s, n - m)}, assigned, n - m)) {
        continue;
      }
      support_ = m;
      if (take(plan_[span.start + m])) return true;
    }
    return false;
  }

  // The second instance g of a label whose first instance f lies in the
  // open stretch (every element from j to g unassigned) repeats f.
  auto repeat_guesses = [&](std::uint32_t f, std::uint32_t g) {
    if (!limit_after(g)) return false;
    const std::size_t before = f - j;   // unassigned elements before the first instance
    const std::size_t gap = g - f - 1;  // unassigned elements between the instances
    const std::size_t q_low = s + before;
    if (n < q_low + gap + 1) return false;
    // The second instance starts at r = n - m, m = how much of it is done;
    // the first starts at q and is as long as possible, l = r - gap - q (less
    // if the horizon says so), and l must exceed m. Smallest r first, then
    // smallest q.
    const std::size_t m_high =
        std::min((n - q_low - gap - 1) / 2, plan_.longest_suffix_ending_in(q_low + 1, n));
    for (std::size_t m = m_high + 1; m-- > 0;) {
      const std::size_t r = n - m;
      if (r < q_low + gap + m + 1 || r >= end_limit) continue;
      const std::size_t horizon_length = end_limit - r;  // the longest l the horizon allows
      if (horizon_length < m + 1) continue;                // l must exceed m
      std::size_t q_high = r - gap - (m + 1);
      if (!rest_stretches) {
        if (r < gap + horizon_length || r - gap - horizon_length < q_low) continue;
        q_high = r - gap - horizon_length;  // l is exactly horizon_length
      }
      if (before == 0) q_high = std::min(q_high, s);  // the first instance starts at the anchor
      // Exact cover's tail alone, the same for every q: a necessary condition
      // that spares the full check on most r.
      const LengthAtLeast longer_than_done{sketch_.of_element[f], m + 1};
      if (exact && !fitter_.covers_exactly(record.assignment, record.gaps, {}, g, r, longer_than_done)) continue;
      // The q whose m actions are the ones the plan ends with, first first.
      for (std::size_t q = q_low; q <= q_high; ++q) {
        if (m > 0) {
          const std::size_t x = plan_.next_suffix_occurrence(m, q + m, q_high + m + 1);
          if (x == PlanRepeatIndex::npos) break;
          q = x - m;
        }
        // Exact cover: elements j..f-1 fill [s, q), f's first instance and
        // the elements after it fill [q, r), the rest fills [r, H), and f's
        // instances are longer than m.
        if (exact && !fitter_.covers_exactly(record.assignment, record.gaps, {stretch(j, f, s, q), stretch(f, g, q, r)},
                                             g, r, longer_than_done)) {
          continue;
        }
        support_ = m;
        if (take(plan_[q + m])) return true;
      }
    }
    return false;
  };
  if (repeat_guesses(f, g)) return true;
  // A label repeating before the main subtask's next instance (r c c r: c
  // repeats first) is guessed next: without it, c's second instance is a
  // first instance to every hypothesis until r has repeated.
  const std::uint32_t nested = earliest_repeat(record.assignment, j);
  if (nested != kNone && sketch_.next_occurrence[nested] < g &&
      repeat_guesses(nested, sketch_.next_occurrence[nested])) {
    return true;
  }
  return false;
}

std::optional<Action> SketchEvidence::alternative(const HypothesisRecord& record, std::size_t n,
                                                  const std::vector<bool>& failed, bool exact) const {
  // An inexact record has no exact guess here (evaluate tried those first);
  // without exact cover every guess counts as exact.
  if (record.kind == SuggestionKind::inexact ? exact : record.kind != SuggestionKind::optimistic) return std::nullopt;
  if (!exact && !fitter_.exact_cover()) return std::nullopt;
  auto is_failed = [&](Action action) {
    const auto a = static_cast<std::size_t>(action);
    return a < failed.size() && failed[a];
  };
  // The search asks again after each failed action at a step: the guesses'
  // actions found so far at this plan (see HypothesisRecord::Alternatives)
  // answer without running the guesses again while one of them is open.
  HypothesisRecord::Alternatives& known = record.alternatives[exact ? 1 : 0];
  if (known.epoch != record.cache_epoch) {
    known.epoch = record.cache_epoch;
    known.actions.clear();
    known.complete = false;
  }
  for (Action action : known.actions) {
    if (!is_failed(action)) return action;
  }
  if (known.complete) return std::nullopt;
  std::optional<Action> found;
  guesses(record, n, [&](Action action) {
    if (std::find(known.actions.begin(), known.actions.end(), action) != known.actions.end()) return false;
    known.actions.push_back(action);
    if (is_failed(action)) return false;
    found = action;
    return true;
  }, exact && fitter_.exact_cover());
  if (!found) known.complete = true;
  return found;
}

void SketchEvidence::evaluate_rank(const HypothesisRecord& record, std::size_t n) const {
  record.score = 0;
  record.explained = 0;
  const std::uint32_t j = record.element;
  const std::uint32_t complete = std::min<std::uint32_t>(j, static_cast<std::uint32_t>(sketch_.length()));
  for (std::uint32_t label = 0; label < record.assignment.size(); ++label) {
    const Span& span = record.assignment[label];
    if (!span.assigned()) continue;
    const std::size_t instances = sketch_.count(label, 0, complete);
    if (instances > 1) record.explained += static_cast<long long>((instances - 1) * (span.length - 1));
  }
  if (j >= sketch_.length()) return;
  record.score = static_cast<long long>(fitter_.assigned_length(record.assignment, j + 1, sketch_.length()));
  const Span& current = span_of(record, j);
  // Inside an assigned subtask: the rest of it counts too, since that is
  // how many actions the hypothesis still predicts there.
  if (current.assigned() && n - record.start < current.length) {
    record.score += static_cast<long long>(current.length - (n - record.start));
  }
}

SuggestionKind SketchEvidence::assignment_kind(const HypothesisRecord& record, std::size_t n) const {
  const std::uint32_t j = record.element;
  if (j >= sketch_.length()) return SuggestionKind::none;
  const Span& current = span_of(record, j);
  if (!current.assigned()) return SuggestionKind::optimistic;  // a guess, or none: evaluate_suggestion tells
  // A frozen hypothesis is not updated, so its alignment can lag behind
  // the plan; it then has nothing to say here.
  return n - record.start < current.length ? SuggestionKind::from_assignment : SuggestionKind::none;
}

void SketchEvidence::evaluate_suggestion(const HypothesisRecord& record, std::size_t n) const {
  record.suggestion.reset();
  record.kind = SuggestionKind::none;
  record.support = 0;
  record.covers = true;
  const std::uint32_t j = record.element;
  if (j >= sketch_.length()) return;
  const Span& current = span_of(record, j);
  if (current.assigned()) {
    if (assignment_kind(record, n) != SuggestionKind::from_assignment) return;
    const std::size_t done = n - record.start;
    record.suggestion = plan_[current.start + done];
    record.kind = SuggestionKind::from_assignment;
    record.support = done;
    // An assignment no lengths complete to the demonstration is not the
    // demonstration's: its suggestions come after those resting on the
    // sketch, as inexact guesses do.
    record.covers = !fitter_.exact_cover() || fitter_.covers_exactly(record.assignment, record.gaps, {}, j, record.start);
    return;
  }
  // Exact guesses first; without exact cover (a loose sketch) every guess
  // counts as exact, as none could be.
  const bool exact_cover = fitter_.exact_cover();
  for (const bool exact : {true, false}) {
    if (exact && !exact_cover) continue;
    const bool taken = guesses(record, n, [&](Action action) {
      record.suggestion = action;
      record.support = support_;
      record.kind = exact || !exact_cover ? SuggestionKind::optimistic : SuggestionKind::inexact;
      return true;
    }, exact);
    if (taken) return;
  }
}

}  // namespace plots::detail

#include "plots/agents/sketch_hypotheses.h"

#include <algorithm>
#include <cassert>
#include <limits>
#include <unordered_map>

#include "plots/agents/plan_repeats.h"
#include "plots/errors.h"
#include "plots/registry.h"

namespace plots {

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// M(b) for one label: a stretch of the plan that showed the label's actions.
// The plan below a hypothesis's creation point never changes while the
// hypothesis lives (backtracking below it removes the hypothesis), so a span
// is a safe, compact stand-in for the action sequence.
struct Span {
  std::uint32_t start = 0;
  std::uint32_t length = 0;  // 0: the label is unassigned
  bool assigned() const { return length > 0; }
};

enum class Status : std::uint8_t { active, frozen, dropped };

// Sketch elements [first, end) that exactly cover plan positions
// [start, stop) in a way the hypothesis leaves open: at least one of them
// has an unassigned label. Kept so that assigning one of their labels later
// can be checked against this earlier stretch.
struct Gap {
  std::uint32_t first = 0;
  std::uint32_t end = 0;
  std::uint32_t start = 0;
  std::uint32_t stop = 0;
};

struct Record {
  std::vector<Span> assignment;  // indexed by label id
  std::vector<Gap> gaps;         // the open stretches before `start`
  std::uint64_t content_hash = 0;
  std::uint32_t element = 0;     // complete sketch elements
  std::uint32_t start = 0;       // where element `element` starts
  Status status = Status::active;
  std::uint32_t created_at = 0;
  std::uint32_t parent = kNone;
  // A completion fits_horizon last found from the anchor (witness_anchor,
  // start): element witness_element can start at witness_start and run
  // past the plan's end. Whether that state is reachable depends only on the
  // plan in [start, witness_start), so while that stretch is unchanged (the
  // stamp of its last position) the witness is re-checked in O(L) and the
  // full search reruns only when it expires. A hint only: the answer never
  // depends on it.
  mutable std::uint32_t witness_anchor = kNone;
  mutable std::uint32_t witness_element = kNone;
  mutable std::uint32_t witness_start = 0;
  mutable std::uint64_t witness_stamp = 0;
  // Score and suggestion, valid while cache_epoch equals the tracker's epoch.
  mutable std::uint64_t cache_epoch = std::numeric_limits<std::uint64_t>::max();
  mutable long long score = 0;
  mutable std::optional<Action> suggestion;
  mutable SuggestionKind kind = SuggestionKind::none;
};

// What one step did to an existing record, so a backtrack can undo it.
struct Change {
  std::uint32_t record;
  Status status;
  std::uint32_t element;
  std::uint32_t start;
};

struct StepLog {
  std::size_t records_before = 0;
  std::vector<Change> changes;
  std::vector<std::uint32_t> active;  // the beam after the step, in rank order
};

std::uint64_t mix(std::uint64_t hash, std::uint64_t value) {
  // splitmix64 finaliser over the running hash: cheap and well spread.
  std::uint64_t z = hash ^ (value + 0x9e3779b97f4a7c15ull + (hash << 6) + (hash >> 2));
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

int kind_rank(SuggestionKind kind) {
  switch (kind) {
    case SuggestionKind::from_assignment: return 0;
    case SuggestionKind::optimistic: return 1;
    case SuggestionKind::none: return 2;
  }
  return 2;
}

// How a run of sketch elements can cover a stretch of the plan.
struct Tiling {
  bool feasible = false;
  // When exactly one element of the run is unassigned, its position is
  // forced: that element and its span.
  std::uint32_t free_element = kNone;
  Span free_span;
};

}  // namespace

struct SketchHypothesisTracker::State {
  std::vector<std::string> label_names;         // by label id, in order of first occurrence
  std::vector<std::uint32_t> labels;            // labels[i]: label id of sketch element i
  std::vector<std::uint32_t> next_occurrence;   // by element: next element with the same label, or L
  std::size_t horizon = 0;
  std::size_t active_limit = 0;

  PlanRepeatIndex plan;
  // position_stamp[x]: a number unique to the extension that wrote plan[x];
  // a backtrack followed by different actions gives new stamps.
  std::vector<std::uint64_t> position_stamp;
  std::uint64_t stamps = 0;
  std::vector<Record> records;  // a record's index is its hypothesis id
  std::vector<StepLog> logs;    // logs[n]: what extending the plan to length n did
  std::vector<std::uint32_t> active;
  std::size_t live = 0;
  std::uint64_t epoch = 0;
  SketchTrackerStats stats;

  std::uint32_t sketch_length() const { return static_cast<std::uint32_t>(labels.size()); }

  const Span& span_of(const Record& record, std::uint32_t element) const {
    return record.assignment[labels[element]];
  }

  // Minimum number of actions elements [from, to) need: their assigned
  // length, or 1 for an unassigned one (every element is non-empty).
  std::size_t min_length(const std::vector<Span>& assignment, std::uint32_t from, std::uint32_t to) const {
    std::size_t total = 0;
    for (std::uint32_t i = from; i < to; ++i) {
      const Span& span = assignment[labels[i]];
      total += span.assigned() ? span.length : 1;
    }
    return total;
  }

  // Whether the rest of the sketch, from element j on, can still follow the
  // actions [s, n) already matched without overflowing the horizon:
  // assigned elements must equal their sequence where they fall (the last
  // one begun may be cut off by the plan's end), unassigned ones take any
  // non-empty stretch, and what remains must fit in the actions left. Ending
  // short of the horizon is not held against a hypothesis: demos' sketches
  // can be loose (CPR's last "breaths" has two more actions than the
  // others), and a hypothesis only steers exploration; once its sketch is
  // used up, the next plan element drops it (catch_up).
  bool fits_horizon(const Record& record, std::size_t n) const {
    const std::uint32_t j = record.element;
    const std::size_t s = record.start;
    const std::uint32_t length = sketch_length();
    if (j == length) return s == n;
    // min_after[i]: fewest actions elements [i, L) need.
    std::vector<std::size_t> min_after(length + 1 - j, 0);
    for (std::uint32_t i = length; i-- > j;) {
      const Span& span = span_of(record, i);
      min_after[i - j] = min_after[i + 1 - j] + (span.assigned() ? span.length : 1);
    }
    // Can element i, starting at x, run past the plan's end and the rest
    // still fit?
    auto ends_in_future = [&](std::uint32_t i, std::size_t x) {
      const Span& span = span_of(record, i);
      const std::size_t rest = min_after[i + 1 - j];
      if (!span.assigned()) return std::max(n, x + 1) + rest <= horizon;
      if (x + span.length <= n) return false;  // it ends inside the plan: not this case
      if (x < n && !plan.same(span.start, x, n - x)) return false;
      return x + span.length + rest <= horizon;
    };
    if (ends_in_future(j, s)) return true;  // the common case, O(L)
    if (span_of(record, j).assigned()) return false;  // its alignment is pinned
    auto stamp_before = [&](std::size_t x) { return x > s ? position_stamp[x - 1] : 0; };
    if (record.witness_anchor == j && record.witness_start <= n &&
        record.witness_stamp == stamp_before(record.witness_start) &&
        ends_in_future(record.witness_element, record.witness_start)) {
      return true;
    }
    auto found = [&](std::uint32_t i, std::size_t x) {
      record.witness_anchor = j;
      record.witness_element = i;
      record.witness_start = static_cast<std::uint32_t>(x);
      record.witness_stamp = stamp_before(x);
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
    std::vector<std::vector<std::uint64_t>> matches(label_names.size());
    auto bit = [](const std::vector<std::uint64_t>& bits, std::size_t x) { return (bits[x / 64] >> (x % 64)) & 1u; };
    auto lowest = [&](const std::vector<std::uint64_t>& bits) {
      for (std::size_t w = 0; w < words; ++w) {
        if (bits[w]) return w * 64 + static_cast<std::size_t>(__builtin_ctzll(bits[w]));
      }
      return width;
    };
    for (std::uint32_t i = j; i < length; ++i) {
      const Span& span = span_of(record, i);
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
        std::vector<std::uint64_t>& match = matches[labels[i]];
        if (match.empty()) {
          match.assign(words, 0);
          for (std::size_t x = 0; x + len < width; ++x) {
            if (plan.same(span.start, s + x, len)) match[x / 64] |= 1ull << (x % 64);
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

  // Brings a record's alignment up to plan length n: walks through the
  // assigned elements the plan has completed since its anchor, checking each
  // against the plan. Returns false if the plan contradicts the hypothesis.
  bool catch_up(std::uint32_t index, std::size_t n, StepLog& log) {
    Record& record = records[index];
    std::uint32_t j = record.element;
    std::size_t s = record.start;
    while (j < sketch_length()) {
      const Span& span = span_of(record, j);
      if (!span.assigned()) break;
      if (s + span.length <= n) {
        if (!plan.same(span.start, s, span.length)) return false;
        s += span.length;
        ++j;
        continue;
      }
      const std::size_t progress = n - s;
      if (progress > 0 && !plan.same(span.start, s, progress)) return false;
      break;
    }
    if (j == sketch_length() && s != n) return false;  // the sketch is used up but the plan goes on
    if (j != record.element || s != record.start) {
      if (index < log.records_before) log.changes.push_back({index, record.status, record.element, record.start});
      record.element = j;
      record.start = static_cast<std::uint32_t>(s);
      record.cache_epoch = std::numeric_limits<std::uint64_t>::max();
    }
    return fits_horizon(record, n);
  }

  void set_status(std::uint32_t index, Status status, StepLog& log) {
    Record& record = records[index];
    if (record.status == status) return;
    if (index < log.records_before) log.changes.push_back({index, record.status, record.element, record.start});
    if (record.status == Status::dropped) ++live;
    if (status == Status::dropped) --live;
    record.status = status;
  }

  std::uint64_t assignment_hash(const std::vector<Span>& assignment) const {
    std::uint64_t hash = 0x5157;
    for (std::size_t label = 0; label < assignment.size(); ++label) {
      const Span& span = assignment[label];
      if (!span.assigned()) continue;
      hash = mix(hash, label);
      hash = mix(hash, span.length);
      for (std::uint32_t k = 0; k < span.length; ++k) hash = mix(hash, static_cast<std::uint64_t>(plan[span.start + k]));
    }
    return hash;
  }

  static std::uint64_t key_of(const Record& record) {
    return mix(mix(record.content_hash, record.element), record.start);
  }

  bool same_hypothesis(const Record& a, const Record& b) const {
    if (a.element != b.element || a.start != b.start || a.content_hash != b.content_hash) return false;
    for (std::size_t label = 0; label < a.assignment.size(); ++label) {
      const Span& x = a.assignment[label];
      const Span& y = b.assignment[label];
      if (x.length != y.length) return false;
      if (x.assigned() && !plan.same(x.start, y.start, x.length)) return false;
    }
    return true;
  }

  // How elements [from, to) can exactly cover plan positions [x0, x1):
  // assigned elements must equal their sequence where they fall, unassigned
  // ones take any non-empty stretch. Only the main subtask's own instances
  // bind an unassigned label; other repeats of unassigned labels are not
  // cross-checked (one subtask at a time).
  Tiling tile(const std::vector<Span>& assignment, std::uint32_t from, std::uint32_t to, std::size_t x0,
              std::size_t x1) const {
    Tiling result;
    if (x1 < x0) return result;
    const std::size_t length = x1 - x0;
    std::size_t unassigned = 0;
    std::size_t fixed = 0;
    std::uint32_t free_element = kNone;
    for (std::uint32_t i = from; i < to; ++i) {
      const Span& span = assignment[labels[i]];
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
        const Span& span = assignment[labels[i]];
        if (!plan.same(span.start, position, span.length)) return result;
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
        const Span& span = assignment[labels[i]];
        if (!plan.same(span.start, left, span.length)) return result;
        left += span.length;
      }
      std::size_t right = x1;
      for (std::uint32_t i = to; i-- > free_element + 1;) {
        const Span& span = assignment[labels[i]];
        right -= span.length;
        if (!plan.same(span.start, right, span.length)) return result;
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
      const Span& span = assignment[labels[i]];
      std::vector<char> next(length + 1, 0);
      if (span.assigned()) {
        for (std::size_t x = 0; x + span.length <= length; ++x) {
          if (reach[x] && plan.same(span.start, x0 + x, span.length)) next[x + span.length] = 1;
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

  // The main subtask of a hypothesis anchored at element j: the first
  // element at or after j whose label is unassigned and recurs later in the
  // sketch. Its earlier instances, if any, lie in gaps, against which an
  // assignment is checked.
  std::uint32_t main_subtask(const Record& record, std::uint32_t j) const {
    for (std::uint32_t i = j; i < sketch_length(); ++i) {
      if (!span_of(record, i).assigned() && next_occurrence[i] < sketch_length()) return i;
    }
    return kNone;
  }

  std::uint32_t first_assigned_after(const Record& record, std::uint32_t j) const {
    for (std::uint32_t i = j + 1; i < sketch_length(); ++i) {
      if (span_of(record, i).assigned()) return i;
    }
    return kNone;
  }

  bool has_unassigned(const std::vector<Span>& assignment, std::uint32_t from, std::uint32_t to) const {
    for (std::uint32_t i = from; i < to; ++i) {
      if (!assignment[labels[i]].assigned()) return true;
    }
    return false;
  }

  // Gives `label` the sequence `span` in `assignment`; false if it already
  // has a different one.
  bool assign(std::vector<Span>& assignment, std::uint32_t label, Span span) const {
    Span& current = assignment[label];
    if (current.assigned()) return current.length == span.length && plan.same(current.start, span.start, span.length);
    current = span;
    return true;
  }

  // A child's assignment with newly assigned labels: every gap holding one
  // of them must still be coverable; gaps left with no unassigned element
  // are resolved (their positions are forced and have just been checked).
  bool check_gaps(const std::vector<Span>& assignment, const std::vector<Span>& before,
                  std::vector<Gap>& gaps) const {
    std::vector<Gap> kept;
    kept.reserve(gaps.size());
    for (const Gap& gap : gaps) {
      bool touched = false;
      for (std::uint32_t i = gap.first; i < gap.end && !touched; ++i) {
        touched = assignment[labels[i]].assigned() && !before[labels[i]].assigned();
      }
      if (touched && !tile(assignment, gap.first, gap.end, gap.start, gap.stop).feasible) return false;
      if (has_unassigned(assignment, gap.first, gap.end)) kept.push_back(gap);
    }
    gaps.swap(kept);
    return true;
  }

  // Adds a child unless it cannot fit the horizon or duplicates a live
  // hypothesis anchored at this step.
  // Returns whether it was consistent (created or a duplicate).
  bool add_child(Record child, std::size_t n, std::unordered_multimap<std::uint64_t, std::uint32_t>& anchored_now,
                 std::vector<std::uint32_t>& beam) {
    if (!fits_horizon(child, n)) return false;
    child.content_hash = assignment_hash(child.assignment);
    const std::uint64_t key = key_of(child);
    auto range = anchored_now.equal_range(key);
    for (auto it = range.first; it != range.second; ++it) {
      if (same_hypothesis(records[it->second], child)) {
        ++stats.merged;
        return true;
      }
    }
    const auto index = static_cast<std::uint32_t>(records.size());
    records.push_back(std::move(child));
    anchored_now.emplace(key, index);
    beam.push_back(index);
    ++live;
    ++stats.created;
    return true;
  }

  // Instantiates, from a hypothesis whose current element is unassigned, the
  // hypotheses for which the plan's end is consistent evidence:
  //  * main subtask b (an instance f in the open stretch, the next one g):
  //    for every length l, the earliest instance p[q, q+l) equal to the one
  //    ending the plan, p[n-l, n), such that the elements before f and
  //    between f and g can cover the stretches around them; the label of a
  //    stretch holding exactly one unassigned element is assigned too
  //    (implied); b and implied labels must fit every earlier gap holding
  //    them;
  //  * an assigned subtask that is the next known element: its sequence
  //    repeating at the plan's end anchors the alignment after it.
  void create_children(std::uint32_t parent_index, std::size_t n,
                       std::unordered_multimap<std::uint64_t, std::uint32_t>& anchored_now,
                       std::vector<std::uint32_t>& beam) {
    const std::uint32_t j = records[parent_index].element;
    const std::size_t s = records[parent_index].start;
    if (j >= sketch_length() || span_of(records[parent_index], j).assigned() || n < s + 2) return;
    // Copied: adding children reallocates `records`.
    const std::vector<Span> base = records[parent_index].assignment;
    const std::vector<Gap> base_gaps = records[parent_index].gaps;
    const std::uint32_t assigned = first_assigned_after(records[parent_index], j);
    const std::uint32_t f = main_subtask(records[parent_index], j);
    const std::uint32_t g = f == kNone ? kNone : next_occurrence[f];

    // Builds and adds the child anchored after element `last`, whose new
    // stretches (elements, plan range) were covered as `pieces` found.
    struct Piece {
      std::uint32_t first, end;
      std::size_t start, stop;
      Tiling tiling;
    };
    auto try_child = [&](std::uint32_t last, std::vector<Span> assignment, const std::vector<Piece>& pieces) {
      for (const Piece& piece : pieces) {
        const Tiling& tiling = piece.tiling;
        if (tiling.free_element != kNone && !assign(assignment, labels[tiling.free_element], tiling.free_span)) {
          return false;
        }
      }
      Record child;
      child.gaps = base_gaps;
      if (!check_gaps(assignment, base, child.gaps)) return false;
      for (const Piece& piece : pieces) {
        // An implied label may recur in the other piece: check both again
        // with the final assignment.
        if (!tile(assignment, piece.first, piece.end, piece.start, piece.stop).feasible) return false;
        if (has_unassigned(assignment, piece.first, piece.end)) {
          child.gaps.push_back(Gap{piece.first, piece.end, static_cast<std::uint32_t>(piece.start),
                                   static_cast<std::uint32_t>(piece.stop)});
        }
      }
      child.assignment = std::move(assignment);
      child.element = last + 1;
      child.start = static_cast<std::uint32_t>(n);
      child.created_at = static_cast<std::uint32_t>(n);
      child.parent = parent_index;
      child.status = Status::active;
      return add_child(std::move(child), n, anchored_now, beam);
    };

    if (f != kNone) {
      const std::size_t min_prefix = min_length(base, j, f);
      const std::size_t min_gap = min_length(base, f + 1, g);
      const std::size_t q_low = s + min_prefix;
      if (n >= q_low + min_gap + 2) {
        const std::size_t max_length = (n - q_low - min_gap) / 2;
        std::vector<char> found(max_length + 1, 0);
        // x: where the earlier instance ends. Scanning x upwards finds, for
        // each length, the earliest consistent instance.
        for (std::size_t x = q_low + 1; x + min_gap < n; ++x) {
          const std::size_t repeat = plan.common_suffix(x, n);
          // When b is the current element its instance starts at the
          // anchor, so x fixes the length.
          const std::size_t shortest = f == j ? x - s : 1;
          for (std::size_t l = shortest; l <= repeat && l <= max_length; ++l) {
            const std::size_t q = x - l;
            if (q < q_low) break;
            if (x + min_gap + l > n) break;
            if (f == j && q != s) break;
            if (found[l]) continue;
            const Tiling before = tile(base, j, f, s, q);
            if (!before.feasible) continue;
            const Tiling between = tile(base, f + 1, g, x, n - l);
            if (!between.feasible) continue;
            std::vector<Span> assignment = base;
            assignment[labels[f]] = Span{static_cast<std::uint32_t>(q), static_cast<std::uint32_t>(l)};
            if (try_child(g, std::move(assignment), {Piece{j, f, s, q, before}, Piece{f + 1, g, x, n - l, between}})) {
              found[l] = 1;
            }
          }
        }
      }
    }

    if (assigned != kNone && (f == kNone || assigned < g)) {
      const Span target = base[labels[assigned]];
      const std::size_t unassigned_before = assigned - j;  // elements j..assigned-1, all unassigned
      if (n >= s + unassigned_before + target.length && plan.same(target.start, n - target.length, target.length)) {
        const std::size_t stop = n - target.length;
        try_child(assigned, base, {Piece{j, assigned, s, stop, tile(base, j, assigned, s, stop)}});
      }
    }
  }

  // The suggestion of a hypothesis whose current element is unassigned: the
  // next element whose actions it knows (an assigned one, or the main
  // subtask's second instance, which repeats the first) is assumed to start
  // as soon as possible and the main subtask to be as long as possible; the
  // plan's end is matched against that element's beginning. "Possible"
  // includes the horizon: the elements after the target need their minimum
  // length before it, and if they are all assigned (none can stretch), the
  // target must end exactly that far before the horizon. Without this the
  // last repeating subtask (Island's get_gold, get_gold) is guessed to
  // start at every step from the moment it could first fit.
  void optimistic_suggestion(const Record& record, std::size_t n) const {
    const std::uint32_t j = record.element;
    const std::size_t s = record.start;
    const std::uint32_t assigned = first_assigned_after(record, j);
    const std::uint32_t f = main_subtask(record, j);
    const std::uint32_t g = f == kNone ? kNone : next_occurrence[f];
    const bool to_assigned = assigned != kNone && (f == kNone || assigned < g);
    if (!to_assigned && f == kNone) return;
    const std::uint32_t target = to_assigned ? assigned : g;
    bool rest_stretches = false;
    std::size_t min_rest = 0;
    for (std::uint32_t i = target + 1; i < sketch_length(); ++i) {
      const Span& span = span_of(record, i);
      min_rest += span.assigned() ? span.length : 1;
      rest_stretches = rest_stretches || !span.assigned();
    }
    if (min_rest > horizon) return;
    const std::size_t end_limit = horizon - min_rest;  // the target ends at or (exactly, if fixed) here
    auto suggest = [&](Action action) {
      record.suggestion = action;
      record.kind = SuggestionKind::optimistic;
    };

    if (to_assigned) {
      const Span span = record.assignment[labels[assigned]];
      const std::size_t unassigned_before = assigned - j;
      if (n < s + unassigned_before) return;
      // m actions of the target already done: the longest proper prefix of
      // its sequence that ends the plan, leaving every element before it
      // at least one action.
      const std::size_t m_max = std::min<std::size_t>(span.length - 1, n - s - unassigned_before);
      for (std::size_t m = m_max + 1; m-- > 0;) {
        const std::size_t end = n - m + span.length;
        if (end > end_limit || (!rest_stretches && end != end_limit)) continue;
        if (m == 0 || plan.same(span.start, n - m, m)) {
          suggest(plan[span.start + m]);
          return;
        }
      }
      return;
    }

    const std::size_t before = f - j;   // unassigned elements before the first instance
    const std::size_t gap = g - f - 1;  // unassigned elements between the instances
    const std::size_t q_low = s + before;
    if (n < q_low + gap + 1) return;
    // The second instance starts at r = n - m, m = how much of it is done;
    // the first starts at q and is as long as possible, l = r - gap - q
    // (less if the horizon says so), and l must exceed m. Smallest r first,
    // then smallest q.
    std::size_t m_high = (n - q_low - gap - 1) / 2;
    std::size_t longest_repeat = 0;
    for (std::size_t y = q_low + 1; y < n; ++y) longest_repeat = std::max(longest_repeat, plan.common_suffix(y, n));
    m_high = std::min(m_high, longest_repeat);
    for (std::size_t m = m_high + 1; m-- > 0;) {
      const std::size_t r = n - m;
      if (r < q_low + gap + m + 1 || r >= end_limit) continue;
      const std::size_t horizon_length = end_limit - r;  // the longest l the horizon allows
      std::size_t q_high = r - gap - (m + 1);
      if (!rest_stretches) {
        if (horizon_length < m + 1 || r < gap + horizon_length || r - gap - horizon_length < q_low) continue;
        q_high = r - gap - horizon_length;  // l is exactly horizon_length
      }
      if (before == 0) q_high = std::min(q_high, s);  // the first instance starts at the anchor
      for (std::size_t q = q_low; q <= q_high; ++q) {
        const std::size_t l = rest_stretches ? std::min(r - gap - q, horizon_length) : horizon_length;
        if (l < m + 1) continue;
        if (m == 0 || plan.same(q, n - m, m)) {
          suggest(plan[q + m]);
          return;
        }
      }
    }
  }

  // Score C(M, t) and suggestion at the current plan length (cached).
  const Record& evaluate(std::uint32_t index) const {
    const Record& record = records[index];
    if (record.cache_epoch == epoch) return record;
    record.cache_epoch = epoch;
    record.suggestion.reset();
    record.kind = SuggestionKind::none;
    record.score = 0;
    const std::size_t n = plan.size();
    const std::uint32_t j = record.element;
    if (j >= sketch_length()) return record;
    for (std::uint32_t i = j + 1; i < sketch_length(); ++i) record.score += span_of(record, i).length;
    const Span& current = span_of(record, j);
    if (current.assigned()) {
      // Inside an assigned subtask: the rest of it counts too, since that
      // is how many actions the hypothesis still predicts there.
      const std::size_t done = n - record.start;
      // A frozen hypothesis is not updated, so its alignment can lag
      // behind the plan; it then has nothing to say here.
      if (done >= current.length) return record;
      record.score += static_cast<long long>(current.length - done);
      record.suggestion = plan[current.start + done];
      record.kind = SuggestionKind::from_assignment;
      return record;
    }
    optimistic_suggestion(record, n);
    return record;
  }

  // Rank order: higher score; then a suggestion from an assignment before
  // an optimistic one before none; then the later anchor (the alignment
  // backed by more recent evidence); then the older hypothesis.
  bool ranks_before(std::uint32_t a, std::uint32_t b) const {
    const Record& x = evaluate(a);
    const Record& y = evaluate(b);
    if (x.score != y.score) return x.score > y.score;
    if (kind_rank(x.kind) != kind_rank(y.kind)) return kind_rank(x.kind) < kind_rank(y.kind);
    if (x.start != y.start) return x.start > y.start;
    return a < b;
  }

  void rank(std::vector<std::uint32_t>& beam) const {
    std::sort(beam.begin(), beam.end(), [this](std::uint32_t a, std::uint32_t b) { return ranks_before(a, b); });
  }

  // Keeps the best active_limit hypotheses active and freezes the rest. The
  // empty hypothesis (record 0) is never frozen and does not count: every
  // instantiation chain starts from it, and once short chance repeats give
  // N1 others a higher C (one-action assignments of labels with many
  // instances score well), freezing it would stop the tracker from ever
  // instantiating the subtasks whose repeats it has not seen yet.
  void keep_best(std::vector<std::uint32_t>& beam, StepLog& log) {
    rank(beam);
    std::vector<std::uint32_t> kept;
    kept.reserve(std::min(beam.size(), active_limit + 1));
    std::size_t counted = 0;
    for (std::uint32_t index : beam) {
      if (index == 0 || counted < active_limit) {
        kept.push_back(index);
        if (index != 0) ++counted;
      } else {
        set_status(index, Status::frozen, log);
        ++stats.frozen;
      }
    }
    beam.swap(kept);
  }
};

SketchHypothesisTracker::SketchHypothesisTracker(std::vector<std::string> sketch, std::size_t horizon,
                                                 std::size_t active_limit)
    : state_(std::make_unique<State>()) {
  State& st = *state_;
  st.horizon = horizon;
  st.active_limit = active_limit == 0 ? kDefaultActiveHypotheses : active_limit;
  std::map<std::string, std::uint32_t> ids;
  for (const std::string& label : sketch) {
    auto [it, fresh] = ids.try_emplace(label, static_cast<std::uint32_t>(st.label_names.size()));
    if (fresh) st.label_names.push_back(label);
    st.labels.push_back(it->second);
  }
  st.next_occurrence.assign(st.labels.size(), static_cast<std::uint32_t>(st.labels.size()));
  std::vector<std::uint32_t> last_seen(st.label_names.size(), kNone);
  for (std::uint32_t i = static_cast<std::uint32_t>(st.labels.size()); i-- > 0;) {
    if (last_seen[st.labels[i]] != kNone) st.next_occurrence[i] = last_seen[st.labels[i]];
    last_seen[st.labels[i]] = i;
  }

  Record root;
  root.assignment.assign(st.label_names.size(), Span{});
  root.content_hash = st.assignment_hash(root.assignment);
  StepLog log;
  st.records.push_back(std::move(root));
  st.live = 1;
  st.stats.created = 1;
  if (st.fits_horizon(st.records[0], 0)) {
    log.active.push_back(0);
  } else {
    // The sketch has more elements than the procedure has actions: no
    // instantiation exists, so the tracker never suggests anything.
    st.records[0].status = Status::dropped;
    st.live = 0;
    ++st.stats.dropped;
  }
  st.active = log.active;
  st.logs.push_back(std::move(log));
  st.stats.peak_live = st.live;
}

SketchHypothesisTracker::~SketchHypothesisTracker() = default;
SketchHypothesisTracker::SketchHypothesisTracker(SketchHypothesisTracker&&) noexcept = default;
SketchHypothesisTracker& SketchHypothesisTracker::operator=(SketchHypothesisTracker&&) noexcept = default;

void SketchHypothesisTracker::extend(Action action) {
  State& st = *state_;
  st.plan.push(action);
  st.position_stamp.push_back(++st.stamps);
  ++st.epoch;
  const std::size_t n = st.plan.size();
  StepLog log;
  log.records_before = st.records.size();

  std::vector<std::uint32_t> beam;
  for (std::uint32_t index : st.active) {
    if (st.catch_up(index, n, log)) {
      beam.push_back(index);
    } else {
      st.set_status(index, Status::dropped, log);
      ++st.stats.dropped;
    }
  }
  if (std::all_of(beam.begin(), beam.end(), [](std::uint32_t index) { return index == 0; })) {
    // No active hypothesis survived but the empty one (which always does):
    // bring the frozen ones up to date and refill the beam from those still
    // consistent.
    for (std::uint32_t index = 0; index < st.records.size(); ++index) {
      if (st.records[index].status != Status::frozen) continue;
      st.set_status(index, Status::active, log);
      ++st.stats.unfrozen;
      if (st.catch_up(index, n, log)) {
        beam.push_back(index);
      } else {
        st.set_status(index, Status::dropped, log);
        ++st.stats.dropped;
      }
    }
    st.keep_best(beam, log);
  }

  // Hypotheses whose alignment now ends at the plan's end can coincide (two
  // routes to the same assignment and alignment); keep the older one.
  std::unordered_multimap<std::uint64_t, std::uint32_t> anchored_now;
  std::vector<std::uint32_t> survivors;
  for (std::uint32_t index : beam) {
    const Record& record = st.records[index];
    if (record.start == n) {
      const std::uint64_t key = State::key_of(record);
      bool duplicate = false;
      auto range = anchored_now.equal_range(key);
      for (auto it = range.first; it != range.second && !duplicate; ++it) {
        duplicate = st.same_hypothesis(st.records[it->second], record);
      }
      if (duplicate) {
        st.set_status(index, Status::dropped, log);
        ++st.stats.merged;
        continue;
      }
      anchored_now.emplace(key, index);
    }
    survivors.push_back(index);
  }
  beam = survivors;
  const std::size_t parents = beam.size();
  for (std::size_t k = 0; k < parents; ++k) st.create_children(beam[k], n, anchored_now, beam);
  st.keep_best(beam, log);

  log.active = beam;
  st.active = beam;
  st.logs.push_back(std::move(log));
  st.stats.peak_live = std::max(st.stats.peak_live, st.live);
}

void SketchHypothesisTracker::backtrack() {
  State& st = *state_;
  if (st.plan.empty()) throw Error("sketch hypotheses: backtrack past the empty plan");
  StepLog& log = st.logs.back();
  for (auto it = log.changes.rbegin(); it != log.changes.rend(); ++it) {
    Record& record = st.records[it->record];
    if (record.status == Status::dropped && it->status != Status::dropped) ++st.live;
    if (record.status != Status::dropped && it->status == Status::dropped) --st.live;
    record.status = it->status;
    record.element = it->element;
    record.start = it->start;
  }
  for (std::size_t index = log.records_before; index < st.records.size(); ++index) {
    if (st.records[index].status != Status::dropped) --st.live;
  }
  st.records.erase(st.records.begin() + static_cast<std::ptrdiff_t>(log.records_before), st.records.end());
  st.logs.pop_back();
  st.active = st.logs.back().active;
  st.plan.pop();
  st.position_stamp.pop_back();
  ++st.epoch;
}

const std::vector<Action>& SketchHypothesisTracker::plan() const { return state_->plan.plan(); }

std::optional<SketchSuggestion> SketchHypothesisTracker::best_suggestion(const std::vector<bool>& failed) const {
  const State& st = *state_;
  for (std::uint32_t index : st.active) {  // already in rank order
    const Record& record = st.evaluate(index);
    if (!record.suggestion) continue;
    const auto action = static_cast<std::size_t>(*record.suggestion);
    if (action < failed.size() && failed[action]) continue;
    return SketchSuggestion{*record.suggestion, record.kind, index};
  }
  return std::nullopt;
}

std::optional<Action> SketchHypothesisTracker::suggest(const std::vector<bool>& failed) const {
  const std::optional<SketchSuggestion> best = best_suggestion(failed);
  if (!best) return std::nullopt;
  return best->action;
}

std::vector<SketchHypothesis> SketchHypothesisTracker::hypotheses() const {
  const State& st = *state_;
  std::vector<std::uint32_t> order = st.active;
  for (std::uint32_t index = 0; index < st.records.size(); ++index) {
    if (st.records[index].status == Status::frozen) order.push_back(index);
  }
  std::vector<SketchHypothesis> result;
  result.reserve(order.size());
  for (std::uint32_t index : order) {
    const Record& record = st.evaluate(index);
    SketchHypothesis view;
    view.id = index;
    if (record.parent != kNone) view.parent = record.parent;
    view.created_at = record.created_at;
    for (std::size_t label = 0; label < record.assignment.size(); ++label) {
      const Span& span = record.assignment[label];
      if (!span.assigned()) continue;
      std::vector<Action>& actions = view.assignment[st.label_names[label]];
      for (std::uint32_t k = 0; k < span.length; ++k) actions.push_back(st.plan[span.start + k]);
    }
    view.complete_elements = record.element;
    view.in_progress_start = record.start;
    view.inside_assigned_subtask = record.element < st.sketch_length() && st.span_of(record, record.element).assigned();
    view.score = record.score;
    view.suggestion = record.suggestion;
    view.suggestion_kind = record.kind;
    view.active = record.status == Status::active;
    result.push_back(std::move(view));
  }
  return result;
}

std::size_t SketchHypothesisTracker::live_count() const { return state_->live; }
std::size_t SketchHypothesisTracker::active_limit() const { return state_->active_limit; }
const SketchTrackerStats& SketchHypothesisTracker::stats() const { return state_->stats; }

std::size_t SketchHypothesisTracker::hypothesis_bound(std::size_t horizon, std::size_t active_limit) {
  const std::size_t limit = active_limit == 0 ? kDefaultActiveHypotheses : active_limit;
  std::size_t per_length = 0;
  for (std::size_t n = 1; n <= horizon; ++n) per_length += n / 2 + 1;
  return 1 + (limit + 1) * per_length;  // the empty hypothesis creates besides the N1
}

// --- the strategy -----------------------------------------------------------

PlotsSketch::PlotsSketch(std::size_t active_hypotheses) : active_hypotheses_(active_hypotheses) {}

void PlotsSketch::start(const Task& task) {
  if (!task.structure.sketch || task.structure.sketch->empty()) {
    throw InputError("agent 'sketch' (PLOTS-Sketch) needs the demonstration's sketch, but " + task.demo_source +
                     " has no field 'sketch'; use 'nosketch' or 'bps' for a demo without one");
  }
  tracker_.emplace(*task.structure.sketch, task.horizon, active_hypotheses_);
  last_suggestion_.reset();
  std::fill(std::begin(tried_), std::end(tried_), 0);
  std::fill(std::begin(matched_), std::end(matched_), 0);
}

std::optional<Action> PlotsSketch::suggest(const std::vector<Action>& plan, const std::vector<bool>& failed, Rng&) {
  assert(tracker_ && tracker_->plan().size() == plan.size());
  last_suggestion_ = tracker_->best_suggestion(failed);
  last_suggestion_step_ = plan.size();
  if (!last_suggestion_) return std::nullopt;
  ++tried_[last_suggestion_->kind == SuggestionKind::from_assignment ? 0 : 1];
  return last_suggestion_->action;
}

void PlotsSketch::on_extend(const std::vector<Action>& plan) {
  if (last_suggestion_ && last_suggestion_step_ + 1 == plan.size() && last_suggestion_->action == plan.back()) {
    ++matched_[last_suggestion_->kind == SuggestionKind::from_assignment ? 0 : 1];
  }
  last_suggestion_.reset();
  tracker_->extend(plan.back());
}

void PlotsSketch::on_backtrack(const std::vector<Action>& plan) {
  tracker_->backtrack();
  assert(tracker_->plan() == plan);
  (void)plan;
}

void PlotsSketch::add_stats(AgentStats& stats) const {
  if (!tracker_) return;
  const SketchTrackerStats& counts = tracker_->stats();
  stats["hypotheses_created"] = counts.created;
  stats["hypotheses_frozen"] = counts.frozen;
  stats["hypotheses_unfrozen"] = counts.unfrozen;
  stats["hypotheses_dropped"] = counts.dropped;
  stats["hypotheses_merged"] = counts.merged;
  stats["hypotheses_peak_live"] = static_cast<long long>(counts.peak_live);
  stats["suggestions_from_assignment"] = tried_[0];
  stats["suggestions_from_assignment_matched"] = matched_[0];
  stats["suggestions_optimistic"] = tried_[1];
  stats["suggestions_optimistic_matched"] = matched_[1];
}

const SketchHypothesisTracker& PlotsSketch::tracker() const {
  if (!tracker_) throw Error("PlotsSketch::tracker() before start()");
  return *tracker_;
}

namespace registrars {

void register_sketch_agent(Registry& registry) {
  registry.add(AgentEntry{
      "sketch", "PLOTS-Sketch: BPS guided by hypotheses about the demo's sketch (needs a sketch)",
      [](const Parameters& parameters) {
        const std::uint64_t active = parameters.unsigned_integer("hypotheses");
        if (active == 0) throw InputError("parameter 'hypotheses' of agent 'sketch' must be at least 1");
        return std::make_unique<PlanSearchAgent>(std::make_unique<PlotsSketch>(static_cast<std::size_t>(active)));
      },
      {unsigned_parameter("hypotheses", SketchHypothesisTracker::kDefaultActiveHypotheses,
                          "active hypotheses N1 (also --hypotheses)")},
      AgentNeeds{/*sketch=*/true, /*alignment=*/false}, /*table1_column=*/1});
}

}  // namespace registrars
}  // namespace plots

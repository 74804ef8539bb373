// Private to PLOTS-Sketch (src/core/agents/): alignment fitting. Given a
// partial assignment M (label -> a span of the plan), how can a run of sketch
// elements cover a stretch of the plan, and can the rest of the sketch still
// follow the plan without overflowing the horizon? The hypothesis set
// (sketch_hypotheses.cpp) and the evidence rules (sketch_evidence.cpp) ask
// these questions; neither the answers nor the caches behind them depend on
// anything but the sketch, the plan and the assignment.
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

#include "plots/internal/plan_repeats.h"
#include "sketch_lengths.h"

namespace plots::detail {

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

// A candidate alignment's claim that one label's instances are at least
// `length` long (label kNone: no claim).
struct LengthAtLeast {
  std::uint32_t label = kNone;
  std::size_t length = 0;
};

// How a run of sketch elements can cover a stretch of the plan.
struct Tiling {
  bool feasible = false;
  // When the run's unassigned elements are forced (exactly one of them, or
  // instances of one label that split the rest equally): the first of them
  // and its span, which is its label's sequence.
  std::uint32_t free_element = kNone;
  Span free_span;
};

// The demo's sketch with its labels numbered in order of first occurrence,
// and where each label occurs, so that sums and searches over a stretch of
// elements cost O(|B| log L) instead of O(L).
struct SketchLabels {
  explicit SketchLabels(const std::vector<std::string>& sketch);

  std::uint32_t length() const { return static_cast<std::uint32_t>(of_element.size()); }
  // How many elements of [from, to) carry `label`.
  std::size_t count(std::uint32_t label, std::uint32_t from, std::uint32_t to) const;
  // The first element at or after `from` that carries `label`, or length().
  std::uint32_t next_of(std::uint32_t label, std::uint32_t from) const;

  std::vector<std::string> names;                       // by label id
  std::vector<std::uint32_t> of_element;                // of_element[i]: label id of sketch element i
  std::vector<std::uint32_t> next_occurrence;           // by element: next element with the same label, or length()
  std::vector<std::uint32_t> previous_occurrence;       // by element: previous element with the same label, or kNone
  std::vector<std::vector<std::uint32_t>> occurrences;  // by label: its elements, ascending
  // prefix_counts[i * labels + label]: the elements before i that carry
  // `label`, so that count and next_of take O(1); kept only while labels x
  // (L + 1) is at most kMaxPrefixCounts (16 MB), otherwise both search
  // `occurrences` in O(log L). Position-major, so that the counts of every
  // label over one stretch (min_length, assigned_length) share cache lines.
  static constexpr std::size_t kMaxPrefixCounts = std::size_t{1} << 22;
  std::vector<std::uint32_t> prefix_counts;
};

// Where the horizon check's walk (AlignmentFitter::fits_horizon) stands for
// one hypothesis: sketch element `element` is unassigned and can start at
// `low` at the earliest, with the plan as it was at length `computed_at`
// (whose last position had stamp `stamp`). The walk only moves forward as
// the plan grows, so keeping it makes the check cost, over a hypothesis's
// life, about one pass over its open stretch. A cache only: a walk that
// does not match the hypothesis's anchor or the plan is started afresh, and
// the answer never depends on it.
struct HorizonWalk {
  std::uint32_t anchor_element = kNone;  // the alignment the walk started from
  std::uint32_t anchor_start = 0;
  std::uint32_t element = 0;
  std::uint32_t low = 0;
  // The assigned run after `element` starts at no position in
  // [low + 1, scan) (of those it could, by the plan then).
  std::uint32_t scan = 0;
  // The run was found, but the sketch after it cannot fit the horizon
  // from there: `element` is the last that can be in progress.
  bool blocked = false;
  std::uint32_t computed_at = 0;
  std::uint64_t stamp = 0;

  bool operator==(const HorizonWalk& other) const {
    return anchor_element == other.anchor_element && anchor_start == other.anchor_start && element == other.element &&
           low == other.low && scan == other.scan && blocked == other.blocked && computed_at == other.computed_at &&
           stamp == other.stamp;
  }
  bool operator!=(const HorizonWalk& other) const { return !(*this == other); }
};

class AlignmentFitter {
 public:
  // `position_stamp[x]` is a number unique to the extension that wrote
  // plan[x], so a backtrack followed by other actions gives new stamps.
  // All three are held by reference and must outlive the fitter.
  AlignmentFitter(const SketchLabels& sketch, const PlanRepeatIndex& plan,
                  const std::vector<std::uint64_t>& position_stamp, std::size_t horizon);

  std::size_t horizon() const { return horizon_; }

  // Minimum number of actions elements [from, to) need: their assigned
  // length, or 1 for an unassigned one (every element is non-empty).
  std::size_t min_length(const std::vector<Span>& assignment, std::uint32_t from, std::uint32_t to) const;
  // The assigned actions of elements [from, to) (0 for an unassigned one).
  std::size_t assigned_length(const std::vector<Span>& assignment, std::uint32_t from, std::uint32_t to) const;
  // The first element at or after `from` whose label is (un)assigned, or
  // the sketch's length.
  std::uint32_t next_assigned(const std::vector<Span>& assignment, std::uint32_t from) const;
  std::uint32_t next_unassigned(const std::vector<Span>& assignment, std::uint32_t from) const;

  // How elements [from, to) can exactly cover plan positions [x0, x1):
  // assigned elements must equal their sequence where they fall, unassigned
  // ones take any non-empty stretch. Only the main subtask's own instances
  // bind an unassigned label; other repeats of unassigned labels are not
  // cross-checked (one subtask at a time).
  Tiling tile(const std::vector<Span>& assignment, std::uint32_t from, std::uint32_t to, std::size_t x0,
              std::size_t x1) const;

  // Walks an alignment (element, start) forward through the assigned
  // elements the plan [start, n) completes, checking each against the plan.
  // Returns false if the plan contradicts the assignment there (a completed
  // element differs from its sequence, the element in progress is not a
  // prefix of its sequence, or the sketch is used up before the plan).
  bool walk_assigned(const std::vector<Span>& assignment, std::uint32_t& element, std::size_t& start,
                     std::size_t n) const;

  // Whether the rest of the sketch, from element `element` starting at
  // `start`, can still follow the actions [start, n) already matched without
  // overflowing the horizon: assigned elements must equal their sequence
  // where they fall (the last one begun may be cut off by the plan's end),
  // unassigned ones take any non-empty stretch, and what remains must fit in
  // the actions left. Ending short of the horizon is not held against a
  // hypothesis: demos' sketches can be loose (CPR's last "breaths" has two
  // more actions than the others), and a hypothesis only steers
  // exploration; once its sketch is used up, the next plan element drops it.
  // `walk` is the hypothesis's cache (see HorizonWalk). n is the plan's
  // length.
  bool fits_horizon(const std::vector<Span>& assignment, std::uint32_t element, std::size_t start, std::size_t n,
                    HorizonWalk& walk) const;

  // With one length per label and elements [element, L) covering plan
  // positions [start, H) exactly, an unassigned label with c instances
  // among them is at most 1 + slack / c long (slack: the actions left
  // beyond every element's minimum length). The latest plan position at
  // which element `target` can start when elements [element, target), from
  // `start`, are each at that longest.
  std::size_t latest_start(const std::vector<Span>& assignment, std::uint32_t element, std::size_t start,
                           std::uint32_t target) const;
  // Exact cover's bound on an open stretch (docs/agents.md, "Beam"): the
  // first assigned run after the unassigned element `element` starts by
  // latest_start; false if the plan (of length n) has passed that point and
  // the run did not occur in the window. Always true while exact cover is
  // off or `element` is assigned.
  bool open_stretch_fits(const std::vector<Span>& assignment, std::uint32_t element, std::size_t start,
                         std::size_t n) const;

  // Exact cover (docs/agents.md, "Exact cover"): whether one length per
  // unassigned label, the same for all its instances, lets elements
  // [element, L) cover plan positions [start, H) exactly and every gap in
  // `gaps` and `stretches` (each: elements [first, end) exactly covering
  // plan positions [start, stop)) be covered exactly, with `bound` held.
  // Lengths only: where assigned elements fall is the other checks' job.
  // Always true while exact cover is off; a system too hard to settle
  // within the solver's budget counts as coverable.
  bool covers_exactly(const std::vector<Span>& assignment, const std::vector<Gap>& gaps,
                      std::initializer_list<Gap> stretches, std::uint32_t element, std::size_t start,
                      LengthAtLeast bound = {}) const;
  // Exact cover is on unless the sketch cannot cover the demonstration with
  // one length per label at all (a loose sketch: then no hypothesis could
  // pass, and the tracker keeps to the horizon check alone).
  void set_exact_cover(bool on) { exact_cover_ = on; }
  bool exact_cover() const { return exact_cover_; }

 private:
  const Span& span_of(const std::vector<Span>& assignment, std::uint32_t element) const {
    return assignment[sketch_.of_element[element]];
  }
  // Brings `walk` up to plan length n (see fits_horizon).
  void advance(const std::vector<Span>& assignment, std::uint32_t anchor, std::size_t start, std::size_t n,
               HorizonWalk& walk) const;
  // Whether the assigned elements [from, to) follow each other from plan
  // position y on (y + their length <= n).
  bool run_matches_at(const std::vector<Span>& assignment, std::uint32_t from, std::uint32_t to, std::size_t y) const;
  // The smallest y' >= y at which the assigned elements [from, to) follow
  // each other, ending by `limit` (y' + their length <= limit), or npos.
  std::size_t first_run_occurrence(const std::vector<Span>& assignment, std::uint32_t from, std::uint32_t to,
                                   std::size_t y, std::size_t limit) const;
  // Whether the plan's last m actions are the first m actions of the
  // assigned elements [from, to) (m <= their length).
  bool run_prefix_ends_plan(const std::vector<Span>& assignment, std::uint32_t from, std::uint32_t to,
                            std::size_t m) const;

  const SketchLabels& sketch_;
  const PlanRepeatIndex& plan_;
  const std::vector<std::uint64_t>& position_stamp_;
  std::size_t horizon_;
  bool exact_cover_ = true;
  // covers_exactly's working storage, kept to avoid allocating per call (a
  // fitter belongs to one tracker, used by one thread).
  struct LengthScratch {
    LengthSystem system;
    std::vector<std::uint32_t> unknown_of;  // by label
    std::vector<std::int64_t> count;        // by label
  };
  mutable LengthScratch lengths_;
};

}  // namespace plots::detail

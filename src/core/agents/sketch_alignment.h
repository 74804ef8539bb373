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
#include <limits>
#include <string>
#include <vector>

#include "plots/agents/plan_repeats.h"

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

// How a run of sketch elements can cover a stretch of the plan.
struct Tiling {
  bool feasible = false;
  // When exactly one element of the run is unassigned, its position is
  // forced: that element and its span.
  std::uint32_t free_element = kNone;
  Span free_span;
};

// The demo's sketch with its labels numbered in order of first occurrence.
struct SketchLabels {
  explicit SketchLabels(const std::vector<std::string>& sketch);

  std::uint32_t length() const { return static_cast<std::uint32_t>(of_element.size()); }

  std::vector<std::string> names;               // by label id
  std::vector<std::uint32_t> of_element;        // of_element[i]: label id of sketch element i
  std::vector<std::uint32_t> next_occurrence;   // by element: next element with the same label, or length()
};

// A completion fits_horizon last found from the anchor (anchor, start):
// element `element` can start at `start` and run past the plan's end.
// Whether that state is reachable depends only on the plan in
// [anchor's start, start), so while that stretch is unchanged (the stamp of
// its last position) the witness is re-checked cheaply and the full search
// reruns only when it expires. A hint only: the answer never depends on it.
struct HorizonWitness {
  std::uint32_t anchor = kNone;
  std::uint32_t element = kNone;
  std::uint32_t start = 0;
  std::uint64_t stamp = 0;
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
  bool fits_horizon(const std::vector<Span>& assignment, std::uint32_t element, std::size_t start, std::size_t n,
                    HorizonWitness& witness) const;

 private:
  const SketchLabels& sketch_;
  const PlanRepeatIndex& plan_;
  const std::vector<std::uint64_t>& position_stamp_;
  std::size_t horizon_;
};

}  // namespace plots::detail

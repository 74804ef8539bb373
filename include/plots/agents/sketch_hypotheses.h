// PLOTS-Sketch (the paper's section "Exploration using Sequence
// Substructure"): exploration guided by hypotheses about how the demo's
// sketch is instantiated. A SketchHypothesis is a partial assignment M of
// subtask labels to action sequences together with the alignment it implies
// between sketch and plan; the SketchHypothesisTracker creates hypotheses on
// consistent evidence (a subtask's sequence seen repeating), drops the ones a
// new plan element contradicts, scores them with C(M, t), keeps the best N1
// active and the rest frozen, and follows the matched plan through
// extensions and backtracks. The tracker needs no environment, so tests can
// feed it plans directly; PlotsSketch wraps it as the ExplorationStrategy the
// `sketch` agent plugs into PlanSearchAgent. docs/agents.md describes the
// representation, the tie-breaks and the costs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "plots/export.h"
#include "plots/plan_search.h"

namespace plots {

// Where a hypothesis's suggestion comes from.
enum class SuggestionKind {
  none,             // it has nothing to say about the current step
  from_assignment,  // the current step lies inside a subtask it has assigned
  optimistic,       // it assumes the next known subtask (an assigned one, or the
                    // second instance of the first repeating unassigned one)
                    // starts as soon as possible and is as long as possible,
                    // where that alignment can still cover the whole demo with
                    // one length per label (exact cover)
  inexact,          // the same guess where no lengths let it cover the demo:
                    // it rests on the plan repeating itself, not on the sketch
                    // (only while exact cover is on, see docs/agents.md)
};

// A snapshot of one live hypothesis, for inspection and tests.
struct PLOTS_API SketchHypothesis {
  std::uint64_t id = 0;                  // unique within one tracker; the empty root is 0
  std::optional<std::uint64_t> parent;   // the hypothesis it was instantiated from
  std::size_t created_at = 0;            // plan length when it was instantiated
  // M: the assigned labels and their action sequences.
  std::map<std::string, std::vector<Action>> assignment;
  // The alignment: sketch elements [0, complete_elements) exactly cover plan
  // positions [0, in_progress_start), and the element complete_elements
  // starts at in_progress_start.
  std::size_t complete_elements = 0;
  std::size_t in_progress_start = 0;
  // The element complete_elements has an assigned label, so the plan since
  // in_progress_start is a proper prefix of its sequence. Otherwise the
  // hypothesis leaves open where that unassigned element ends.
  bool inside_assigned_subtask = false;
  long long score = 0;                   // C(M, t) at the current plan length
  std::optional<Action> suggestion;      // for the step at index plan().size()
  SuggestionKind suggestion_kind = SuggestionKind::none;
  bool active = false;                   // false: frozen (kept, not updated)
};

// The suggestion the tracker follows and where it comes from.
struct PLOTS_API SketchSuggestion {
  Action action = 0;
  SuggestionKind kind = SuggestionKind::none;
  std::uint64_t hypothesis = 0;  // its id
};

// Counts of tracker events. They count work done, so events later undone by
// a backtrack stay counted.
struct PLOTS_API SketchTrackerStats {
  long long created = 0;    // hypotheses instantiated (the root included)
  long long frozen = 0;     // moved out of the active beam
  long long unfrozen = 0;   // brought back because no active one was consistent
  long long dropped = 0;    // contradicted by the plan (or unable to fit the horizon)
  long long merged = 0;     // found identical to another live hypothesis and removed
  long long widened = 0;    // times the beam went stale and was widened
  std::size_t peak_live = 0;  // most hypotheses alive (active + frozen) at once
};

class PLOTS_API SketchHypothesisTracker {
 public:
  // N1 used when the agent is given 0 (`--hypotheses 0`); chosen from the
  // sweep on Island documented in docs/notebook.md.
  static constexpr std::size_t kDefaultActiveHypotheses = 8;
  // The beam widens when it goes stale (no active hypothesis but the empty
  // one anchored within the last `patience` steps): N1 doubles up to
  // kMaxWidening N1, the patience, first kInitialPatience steps, doubles,
  // and the frozen hypotheses are ranked with the active ones again.
  static constexpr std::size_t kMaxWidening = 4;
  static constexpr std::size_t kInitialPatience = 32;

  // `sketch` is the demo's sketch (labels), `horizon` the number of actions
  // of the procedure, `active_limit` N1 (0 = kDefaultActiveHypotheses).
  // Starts with the empty plan and the empty hypothesis.
  SketchHypothesisTracker(std::vector<std::string> sketch, std::size_t horizon, std::size_t active_limit = 0);
  ~SketchHypothesisTracker();
  SketchHypothesisTracker(SketchHypothesisTracker&&) noexcept;
  SketchHypothesisTracker& operator=(SketchHypothesisTracker&&) noexcept;

  // The plan grew by `action`: update the active hypotheses (dropping
  // contradicted ones, unfreezing if none is left), instantiate new ones
  // from repeats that end at the new plan end, and re-rank the beam.
  void extend(Action action);
  // The plan lost its last action: the tracker returns to exactly the state
  // it had when the plan last had this length, so hypotheses made for the
  // longer plan disappear and those it contradicted come back. Requires a
  // non-empty plan.
  void backtrack();

  const std::vector<Action>& plan() const;

  // The action to try at step plan().size(): the suggestion of the best
  // ranked active hypothesis whose suggestion is not marked in `failed`
  // (indexed by action; may be empty), or nullopt.
  std::optional<Action> suggest(const std::vector<bool>& failed) const;
  // The same, with the kind of suggestion and the hypothesis making it.
  std::optional<SketchSuggestion> best_suggestion(const std::vector<bool>& failed) const;

  // Every live hypothesis: the active ones in rank order, then the frozen
  // ones by id. Frozen hypotheses show the alignment they had when frozen
  // and the score and suggestion that alignment gives now.
  std::vector<SketchHypothesis> hypotheses() const;

  std::size_t live_count() const;
  std::size_t active_limit() const;
  const SketchTrackerStats& stats() const;

  // An upper bound on live hypotheses for a procedure of `horizon` actions
  // with `active_limit` N1: at plan length n each of the <= 12 N1 + 1 active
  // hypotheses (the empty one, never frozen; the beam at its widest,
  // kMaxWidening N1; a protected parent for each of those; as many kept
  // siblings, alternative splits of a kept one) instantiates at
  // most 3 floor(n/2) + 2 children (one per length of the main subtask, of
  // the nested repeat and of a subtask repeating its instance in a gap, each
  // at most n/2, plus one for a repeated assigned subtask and one entering
  // it), so 1 + (12 N1 + 1) * sum_{n=1..H} (3 floor(n/2) + 2) = O(N1 H^2).
  static std::size_t hypothesis_bound(std::size_t horizon, std::size_t active_limit);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// The `sketch` agent's exploration strategy: follows the tracker's suggestion.
class PLOTS_API PlotsSketch final : public ExplorationStrategy {
 public:
  explicit PlotsSketch(std::size_t active_hypotheses = 0);

  // Throws InputError, naming task.demo_source, if the demo has no sketch.
  void start(const Task& task) override;
  std::optional<Action> suggest(const std::vector<Action>& plan, const std::vector<bool>& failed, Rng& rng) override;
  void on_extend(const std::vector<Action>& plan) override;
  void on_backtrack(const std::vector<Action>& plan) override;
  // hypotheses_created, _frozen, _unfrozen, _dropped, _merged, _widened, _peak_live;
  // suggestions_from_assignment, suggestions_optimistic and
  // suggestions_inexact (actions tried on each kind of suggestion) with
  // their _matched counts.
  void add_stats(AgentStats& stats) const override;

  // The tracker of the current task; requires start() to have been called.
  const SketchHypothesisTracker& tracker() const;

 private:
  std::size_t active_hypotheses_;
  std::optional<SketchHypothesisTracker> tracker_;
  // The suggestion last made, to tell whether the plan then grew by it.
  std::optional<SketchSuggestion> last_suggestion_;
  std::size_t last_suggestion_step_ = 0;
  long long tried_[3] = {0, 0, 0};  // by kind: from_assignment, optimistic, inexact
  long long matched_[3] = {0, 0, 0};
};

}  // namespace plots

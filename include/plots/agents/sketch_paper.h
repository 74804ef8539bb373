// PLOTS-Sketch as the paper publishes it (Mu, Goel, Brunskill, AAMAS 2019,
// section "PLOTS-Sketch" and Algorithm 1), and nothing more: the `sketch-paper`
// agent, the paper's row of Table 1. A hypothesis is a partial assignment M of
// subtask labels to action sequences with the alignment of the sketch to the
// plan it implies. New hypotheses are made only from consistent evidence (the
// main subtask's sequence seen repeating at the end of the plan), scored by
// C(M, t) = the remaining sketch's assigned lengths, the top N1 kept active
// and the rest frozen until no active one is consistent. Each rule in
// src/core/agents/sketch_paper.cpp quotes the sentence it implements; where
// the paper is silent, docs/agents.md ("PLOTS-Sketch as published") lists
// the choice made. The `sketch` agent (plots/agents/sketch_hypotheses.h) is
// this algorithm with the additions measured there.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "plots/export.h"
#include "plots/plan_search.h"

namespace plots {

// One live hypothesis of the published algorithm, for inspection and tests.
struct PLOTS_API PaperSketchHypothesis {
  std::uint64_t id = 0;  // creation order; the empty hypothesis is 0
  // M: the assigned labels and their action sequences.
  std::map<std::string, std::vector<Action>> assignment;
  // The alignment: sketch elements [0, element) cover plan positions
  // [0, start) and element `element` starts at `start`. Boundaries inside
  // that stretch are known only where M determines them.
  std::size_t element = 0;
  std::size_t start = 0;
  long long score = 0;  // C(M, t) at the plan length it was last updated at
  bool active = true;   // false: frozen (kept, not updated)
};

// Counts of the tracker's work; a backtrack rebuilds the set, and the
// counts of the rebuild add to these.
struct PLOTS_API PaperSketchStats {
  long long created = 0;   // hypotheses instantiated (the empty one included)
  long long frozen = 0;    // left out of the top N1
  long long unfrozen = 0;  // brought back because no active one was consistent
  long long dropped = 0;   // contradicted by the plan or the horizon
  std::size_t peak_live = 0;
};

// The hypothesis set of the published algorithm over a plan fed to it one
// matched action at a time. It needs no environment, so tests drive it
// directly.
class PLOTS_API PaperSketchTracker {
 public:
  // The paper does not say which N1 its Table 1 used; its Figure 2e sweep
  // finds "a significant jump from using at least 2 hypotheses, but more
  // yield minor differences". docs/agents.md gives the choice.
  static constexpr std::size_t kDefaultActiveHypotheses = 1;

  // `sketch`: the demo's labels; `horizon`: actions in the procedure;
  // `active_limit`: N1 (at least 1). Starts with the empty plan and the one
  // empty hypothesis.
  PaperSketchTracker(std::vector<std::string> sketch, std::size_t horizon, std::size_t active_limit);

  // The plan grew by a matched `action`: update the active hypotheses, drop
  // the inconsistent ones, create from consistent evidence, keep the top N1.
  void extend(Action action);
  // The plan lost its last action. Algorithm 1 "resets M" on a backtrack:
  // the set is rebuilt from the empty hypothesis over the shortened plan.
  void backtrack();

  const std::vector<Action>& plan() const { return plan_; }

  // The action of the highest-scoring active hypothesis that suggests one
  // not marked in `failed` (indexed by action), or nullopt.
  std::optional<Action> suggest(const std::vector<bool>& failed) const;
  // Whether that suggestion came from an assignment (true) or from the
  // optimistic assumption (false); meaningful when suggest() gave one.
  bool last_suggestion_from_assignment() const { return last_from_assignment_; }

  // Active hypotheses in rank order, then the frozen ones by id.
  std::vector<PaperSketchHypothesis> hypotheses() const;
  // C(M, t) of a hypothesis given as labels and sequences with the element
  // its alignment has reached (the paper's Equation 1).
  long long score(const std::map<std::string, std::vector<Action>>& assignment, std::size_t element) const;

  std::size_t active_limit() const { return active_limit_; }
  const PaperSketchStats& stats() const { return stats_; }

 private:
  using Sequence = std::vector<Action>;
  using Assignment = std::vector<std::optional<Sequence>>;  // by label id
  struct Hypothesis {
    std::uint64_t id = 0;
    Assignment assignment;
    std::size_t element = 0;
    std::size_t start = 0;
    std::size_t synced = 0;  // the plan length it was last updated at
  };

  void reset();
  bool update(Hypothesis& hypothesis, std::size_t n) const;  // the plan's action n - 1
  bool fits(const Hypothesis& hypothesis) const;
  std::size_t min_length(const Assignment& assignment, std::size_t element) const;
  std::optional<std::size_t> main_element(const Hypothesis& hypothesis) const;
  void create_children(const Hypothesis& parent, std::vector<Hypothesis>& children);
  bool resolve_segment(std::size_t first, std::size_t last, std::size_t from, std::size_t to,
                       Assignment& assignment) const;
  bool split_exists(std::size_t first, std::size_t last, std::size_t from, std::size_t to,
                    const Assignment& assignment) const;
  bool same_actions(std::size_t a, std::size_t b, std::size_t length) const;
  long long score_of(const Hypothesis& hypothesis) const;
  std::optional<Action> suggestion_of(const Hypothesis& hypothesis, bool& from_assignment) const;
  void keep_top(std::vector<Hypothesis> candidates, bool count_frozen);

  std::vector<std::string> label_names_;
  std::vector<std::size_t> labels_;         // label id of each sketch element
  std::vector<std::size_t> next_instance_;  // next element with the same label, or npos
  std::size_t horizon_ = 0;
  std::size_t active_limit_ = 1;
  std::vector<Action> plan_;
  std::map<Action, std::size_t> action_counts_;  // actions in the plan, for "a repeat of a previous action"
  std::vector<Hypothesis> active_;  // in rank order
  std::vector<Hypothesis> frozen_;
  std::uint64_t next_id_ = 0;
  PaperSketchStats stats_;
  mutable bool last_from_assignment_ = false;
};

// The `sketch-paper` agent's exploration strategy: follows the tracker.
class PLOTS_API PlotsSketchPaper final : public ExplorationStrategy {
 public:
  explicit PlotsSketchPaper(std::size_t active_hypotheses = PaperSketchTracker::kDefaultActiveHypotheses);

  // Throws InputError, naming task.demo_source, if the demo has no sketch.
  void start(const Task& task) override;
  std::optional<Action> suggest(const std::vector<Action>& plan, const std::vector<bool>& failed, Rng& rng) override;
  void on_extend(const std::vector<Action>& plan) override;
  void on_backtrack(const std::vector<Action>& plan) override;
  // hypotheses_created, _frozen, _unfrozen, _dropped, _peak_live;
  // suggestions_from_assignment, suggestions_optimistic and their _matched.
  void add_stats(AgentStats& stats) const override;

  // Requires start() to have been called.
  const PaperSketchTracker& tracker() const;

 private:
  std::size_t active_hypotheses_;
  std::optional<PaperSketchTracker> tracker_;
  std::optional<Action> last_suggestion_;
  bool last_from_assignment_ = false;
  std::size_t last_suggestion_step_ = 0;
  long long tried_[2] = {0, 0};  // from an assignment, optimistic
  long long matched_[2] = {0, 0};
};

}  // namespace plots

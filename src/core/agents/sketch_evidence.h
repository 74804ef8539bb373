// Private to PLOTS-Sketch (src/core/agents/): the paper's rules applied to
// one hypothesis. Which new hypotheses the plan's end is consistent evidence
// for (a subtask's sequence seen repeating, "Hypothesis Creation and
// Updating"), and what a hypothesis suggests and scores at the current step
// ("Action Selection Using Partial Action Sketch Hypotheses"). The rules only
// read the plan and the record; the hypothesis set decides what to keep.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "plots/internal/plan_repeats.h"
#include "sketch_alignment.h"
#include "sketch_record.h"

namespace plots::detail {

// Where an unassigned element that lies in one of a hypothesis's gaps can
// be: it starts at earliest_start at the soonest and ends by latest_stop.
// Its start is fixed when every element before it in the gap is assigned
// (it then starts exactly at earliest_start), its end when every element
// after it is (it then ends exactly at latest_stop).
struct GapInstance {
  std::size_t earliest_start = 0;
  std::size_t latest_stop = 0;
  bool start_fixed = false;
  bool end_fixed = false;
};

class SketchEvidence {
 public:
  // All three are held by reference and must outlive the rules.
  SketchEvidence(const SketchLabels& sketch, const PlanRepeatIndex& plan, const AlignmentFitter& fitter);

  // Offers, in a fixed order, every child of `parent` (a hypothesis whose
  // current element is unassigned) for which the plan's end is consistent
  // evidence. `offer` keeps or discards a child and returns whether it was
  // consistent (kept, or a duplicate of one kept); a consistent child of a
  // main-subtask length stops the search for later instances of that length.
  // `parent` is copied first, so `offer` may invalidate it.
  void instantiate(std::uint32_t parent_index, const HypothesisRecord& parent, std::size_t n,
                   const std::function<bool(HypothesisRecord)>& offer) const;

  // Fill the record's fields for plan length n in two halves: what the
  // beam's rank reads first (the explained actions and the score C(M, t),
  // cheap) and the suggestion (its kind, support and cover; the guesses
  // behind it are most of a step's cost), which the rank reads only to
  // break ties and the tracker only where no assignment suggests.
  void evaluate_rank(const HypothesisRecord& record, std::size_t n) const;
  void evaluate_suggestion(const HypothesisRecord& record, std::size_t n) const;
  // The suggestion's kind where it is known without the guesses: none past
  // the sketch or once an assigned element is done, from_assignment inside
  // one; optimistic for an unassigned element, which may have a guess
  // (optimistic or inexact) or none.
  SuggestionKind assignment_kind(const HypothesisRecord& record, std::size_t n) const;

  // When the record's optimistic suggestion already failed at this step:
  // its next most optimistic guess whose action is not marked in `failed`
  // (the guesses come in the order the suggestion was chosen from), or
  // nullopt. Requires evaluate_suggestion() at plan length n.
  // With `exact`, only exact guesses (see SuggestionKind); otherwise any.
  std::optional<Action> alternative(const HypothesisRecord& record, std::size_t n, const std::vector<bool>& failed,
                                    bool exact) const;

 private:
  const Span& span_of(const HypothesisRecord& record, std::uint32_t element) const {
    return record.assignment[sketch_.of_element[element]];
  }
  std::uint32_t main_subtask(const HypothesisRecord& record, std::uint32_t j) const;
  // The element of the first of the next two instances at or after j of
  // the unassigned label whose second instance comes first, or kNone.
  std::uint32_t earliest_repeat(const std::vector<Span>& assignment, std::uint32_t j) const;
  std::uint32_t first_assigned_after(const HypothesisRecord& record, std::uint32_t j) const;
  bool has_unassigned(const std::vector<Span>& assignment, std::uint32_t from, std::uint32_t to) const;
  bool assign(std::vector<Span>& assignment, std::uint32_t label, Span span) const;
  bool settle_gaps(std::vector<Span>& assignment, const std::vector<Span>& before, std::vector<Gap>& gaps) const;
  // Where `element` can lie, if it is in one of `gaps` (false if not).
  bool locate_in_gap(const std::vector<Span>& assignment, const std::vector<Gap>& gaps, std::uint32_t element,
                     GapInstance& instance) const;
  std::uint32_t gap_repeat_subtask(const std::vector<Span>& assignment, std::uint32_t j) const;
  // Optimistic guesses for step n, most optimistic first, offered to
  // `take` until it accepts one; whether one was accepted.
  using Take = std::function<bool(Action)>;
  // The guesses of one kind: with `exact`, only those whose alignment
  // covers the demonstration exactly (AlignmentFitter::covers_exactly),
  // otherwise every one.
  bool guesses(const HypothesisRecord& record, std::size_t n, const Take& take, bool exact) const;
  bool gap_repeat_guesses(const HypothesisRecord& record, std::size_t n, const Take& take, bool exact) const;

  // The support of the guess last offered to a Take (see
  // HypothesisRecord::support).
  mutable std::size_t support_ = 0;
  const SketchLabels& sketch_;
  const PlanRepeatIndex& plan_;
  const AlignmentFitter& fitter_;
};

}  // namespace plots::detail

// PLOTS-Sketch as published (the paper's section "PLOTS-Sketch", Algorithm 1):
// the hypothesis set, the `sketch-paper` strategy and its registration. Each
// rule quotes the paper's sentence it implements ("paper: ..."); where the
// paper says nothing, the choice is marked "paper silent" and listed in
// docs/agents.md, "PLOTS-Sketch as published".
#include "plots/agents/sketch_paper.h"

#include <algorithm>
#include <cassert>
#include <limits>
#include <string>
#include <utility>

#include "plots/errors.h"
#include "plots/registry.h"

namespace plots {

namespace {
constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
}  // namespace

PaperSketchTracker::PaperSketchTracker(std::vector<std::string> sketch, std::size_t horizon, std::size_t active_limit)
    : horizon_(horizon), active_limit_(std::max<std::size_t>(1, active_limit)) {
  std::map<std::string, std::size_t> ids;
  for (const std::string& label : sketch) {
    const auto [it, fresh] = ids.try_emplace(label, label_names_.size());
    if (fresh) label_names_.push_back(label);
    labels_.push_back(it->second);
  }
  next_instance_.assign(labels_.size(), kNone);
  for (std::size_t i = 0; i < labels_.size(); ++i) {
    for (std::size_t j = i + 1; j < labels_.size(); ++j) {
      if (labels_[j] == labels_[i]) {
        next_instance_[i] = j;
        break;
      }
    }
  }
  reset();
}

void PaperSketchTracker::reset() {
  plan_.clear();
  action_counts_.clear();
  active_.clear();
  frozen_.clear();
  next_id_ = 0;
  // Algorithm 1 line 2, "M = ∅": the one hypothesis with no assignment (the
  // paper's M~3 = [] of the running example).
  Hypothesis empty;
  empty.id = next_id_++;
  empty.assignment.assign(label_names_.size(), std::nullopt);
  ++stats_.created;
  if (fits(empty)) active_.push_back(std::move(empty));
  stats_.peak_live = std::max(stats_.peak_live, active_.size());
}

std::size_t PaperSketchTracker::min_length(const Assignment& assignment, std::size_t element) const {
  const auto& sequence = assignment[labels_[element]];
  // paper: "Due to the non-emptiness of subtasks": an unassigned element
  // takes at least one action.
  return sequence ? sequence->size() : 1;
}

// Paper silent on what "inconsistent with the observed procedure" covers
// beyond the plan itself: a hypothesis is also inconsistent when the rest of
// its sketch cannot fit the actions left (each element at least one action,
// an assigned one exactly its length).
bool PaperSketchTracker::fits(const Hypothesis& hypothesis) const {
  if (hypothesis.element == labels_.size()) return hypothesis.start == horizon_;
  if (hypothesis.start > horizon_) return false;
  std::size_t needed = 0;
  for (std::size_t i = hypothesis.element; i < labels_.size(); ++i) needed += min_length(hypothesis.assignment, i);
  return needed <= horizon_ - hypothesis.start;
}

// paper: "if the current hypothesis is inconsistent with the observed
// procedure and partial action solution trajectory, that hypothesis is
// eliminated". The new action is checked against the element the alignment
// stands in when that element's label is assigned; an assigned element that
// is complete moves the alignment to the next one.
bool PaperSketchTracker::update(Hypothesis& hypothesis, std::size_t n) const {
  assert(hypothesis.synced + 1 == n && n <= plan_.size());
  hypothesis.synced = n;
  if (hypothesis.element == labels_.size()) return false;  // the plan outgrew the sketch
  const auto& sequence = hypothesis.assignment[labels_[hypothesis.element]];
  if (!sequence) return true;  // inside an unassigned element: nothing to contradict
  const std::size_t offset = n - 1 - hypothesis.start;
  if ((*sequence)[offset] != plan_[n - 1]) return false;
  if (offset + 1 == sequence->size()) {
    ++hypothesis.element;
    hypothesis.start = n;
    return fits(hypothesis);
  }
  return true;
}

// paper: "the first new item is b^1 so the main hypothesis it is trying to
// find an assignment for is b^1", and from the example with sketch
// (b^3, b^1, b^2, b^1, ...) where the main subtask is b^1, not the unique
// b^3: the first element from the alignment's position on whose label is
// unassigned and occurs again later in the sketch.
std::optional<std::size_t> PaperSketchTracker::main_element(const Hypothesis& hypothesis) const {
  for (std::size_t i = hypothesis.element; i < labels_.size(); ++i) {
    if (!hypothesis.assignment[labels_[i]] && next_instance_[i] != kNone) return i;
  }
  return std::nullopt;
}

bool PaperSketchTracker::same_actions(std::size_t a, std::size_t b, std::size_t length) const {
  return std::equal(plan_.begin() + static_cast<std::ptrdiff_t>(a), plan_.begin() + static_cast<std::ptrdiff_t>(a + length),
                    plan_.begin() + static_cast<std::ptrdiff_t>(b));
}

// Elements [first, last) cover plan positions [from, to). paper: "additional
// subtasks get assigned only if the assignment of the main subtask
// immediately implies it" (M~2: "By assigning b^1 = {e}, it immediately
// applies b^2 = {f, g}"). Paper silent on when a stretch implies its
// elements: here when at most one unassigned label lies in it, so that every
// boundary follows from the lengths; that label is then assigned. With two
// or more unassigned labels the stretch only has to admit some split, and
// none of them is assigned.
bool PaperSketchTracker::resolve_segment(std::size_t first, std::size_t last, std::size_t from, std::size_t to,
                                         Assignment& assignment) const {
  std::size_t fixed = 0, unknown_elements = 0;
  std::optional<std::size_t> unknown;
  for (std::size_t i = first; i < last; ++i) {
    const auto& sequence = assignment[labels_[i]];
    if (sequence) {
      fixed += sequence->size();
    } else {
      if (unknown && *unknown != labels_[i]) return split_exists(first, last, from, to, assignment);
      unknown = labels_[i];
      ++unknown_elements;
    }
  }
  const std::size_t width = to - from;
  if (width < fixed + unknown_elements) return false;
  if (!unknown && width != fixed) return false;
  if (unknown && (width - fixed) % unknown_elements != 0) return false;
  const std::size_t unknown_length = unknown ? (width - fixed) / unknown_elements : 0;
  std::size_t position = from;
  std::optional<std::size_t> implied_at;  // where the unknown label's first instance starts
  for (std::size_t i = first; i < last; ++i) {
    const auto& sequence = assignment[labels_[i]];
    if (sequence) {
      if (!std::equal(sequence->begin(), sequence->end(), plan_.begin() + static_cast<std::ptrdiff_t>(position))) {
        return false;
      }
      position += sequence->size();
      continue;
    }
    if (implied_at && !same_actions(*implied_at, position, unknown_length)) return false;
    if (!implied_at) implied_at = position;
    position += unknown_length;
  }
  if (unknown) {
    const auto begin = plan_.begin() + static_cast<std::ptrdiff_t>(*implied_at);
    assignment[*unknown] = Sequence(begin, begin + static_cast<std::ptrdiff_t>(unknown_length));
  }
  return true;
}

// Whether elements [first, last) can cover [from, to): each unassigned one
// with at least one action, each assigned one with its sequence where it
// lies.
bool PaperSketchTracker::split_exists(std::size_t first, std::size_t last, std::size_t from, std::size_t to,
                                      const Assignment& assignment) const {
  const std::size_t width = to - from;
  std::vector<char> reach(width + 1, 0), next(width + 1, 0);
  reach[0] = 1;
  for (std::size_t i = first; i < last; ++i) {
    std::fill(next.begin(), next.end(), 0);
    const auto& sequence = assignment[labels_[i]];
    if (sequence) {
      const std::size_t length = sequence->size();
      for (std::size_t p = 0; p + length <= width; ++p) {
        if (reach[p] && std::equal(sequence->begin(), sequence->end(), plan_.begin() + static_cast<std::ptrdiff_t>(from + p))) {
          next[p + length] = 1;
        }
      }
    } else {
      bool any = false;
      for (std::size_t p = 0; p <= width; ++p) {
        if (any) next[p] = 1;
        any = any || reach[p];
      }
    }
    std::swap(reach, next);
  }
  return reach[width] != 0;
}

// paper: "we only create hypotheses for subtasks assignments we have
// consistent evidence to be true in the sense that we have seen a
// consistent alignment where that subtask assignment has already repeated at
// least one", and "we only need to find instantiations for the main
// hypothesis where the repeats match at the end of a*": for each length l of
// the main subtask, its next instance is the plan's last l actions and its
// first instance an earlier copy of them. paper: "Each existing hypothesis
// can generate at most H/2 new hypotheses on a given time step": one child
// per length. Paper silent on which copy when several fit: the latest one,
// the repeat "as soon as possible" of the optimistic rule.
void PaperSketchTracker::create_children(const Hypothesis& parent, std::vector<Hypothesis>& children) {
  const std::size_t n = plan_.size();
  const auto main = main_element(parent);
  if (!main) return;
  const std::size_t j = *main, repeat = next_instance_[j];
  std::size_t before_min = 0, gap_min = 0;
  bool before_fixed = true, gap_fixed = true;
  for (std::size_t i = parent.element; i < j; ++i) {
    before_min += min_length(parent.assignment, i);
    before_fixed = before_fixed && parent.assignment[labels_[i]].has_value();
  }
  for (std::size_t i = j + 1; i < repeat; ++i) {
    gap_min += min_length(parent.assignment, i);
    gap_fixed = gap_fixed && parent.assignment[labels_[i]].has_value();
  }
  for (std::size_t length = 1; parent.start + before_min + 2 * length + gap_min <= n; ++length) {
    const std::size_t second = n - length;
    // The first instance's start p: where the stretches before and between
    // the instances leave room; an all-assigned stretch fixes it.
    const std::size_t earliest = parent.start + before_min, latest = second - gap_min - length;
    const std::size_t lowest = gap_fixed ? std::max(earliest, latest) : earliest;
    const std::size_t highest = before_fixed ? std::min(latest, earliest) : latest;
    for (std::size_t p = highest + 1; p-- > lowest;) {
      if (plan_[p + length - 1] != plan_[n - 1] || !same_actions(p, second, length)) continue;
      Hypothesis child;
      child.assignment = parent.assignment;
      child.assignment[labels_[j]] = Sequence(plan_.begin() + static_cast<std::ptrdiff_t>(second), plan_.end());
      // Paper silent on the order: the stretch before the main subtask's
      // first instance is resolved first, so what it implies holds in the gap.
      if (!resolve_segment(parent.element, j, parent.start, p, child.assignment)) continue;
      if (!resolve_segment(j + 1, repeat, p + length, second, child.assignment)) continue;
      child.element = repeat + 1;
      child.start = n;
      child.synced = n;
      if (!fits(child)) continue;
      child.id = next_id_++;
      ++stats_.created;
      children.push_back(std::move(child));
      break;
    }
  }
}

// paper, Equation 1: C(M~_i, t) = sum_j N_{b_j} l(M~_i(b_j)), "where N_{b_j}
// is the number of repeats of subtask b_j in the remainder of the procedure
// given hypothesis M~_i, and l(M~_i(b_j)) is the length of the action
// subsequence" (0 when unassigned). As in the paper's worked example
// (C(M~_1, t=5) = N(b^1) l({e,f}) + N(b^3) l() = 2 with remaining sketch
// (b^3, b^1)), each element of the remaining sketch adds its label's length.
// Paper silent on an element in progress: the remainder starts at the
// element the alignment stands in, so it counts whole.
long long PaperSketchTracker::score_of(const Hypothesis& hypothesis) const {
  long long total = 0;
  for (std::size_t i = hypothesis.element; i < labels_.size(); ++i) {
    if (const auto& sequence = hypothesis.assignment[labels_[i]]) total += static_cast<long long>(sequence->size());
  }
  return total;
}

long long PaperSketchTracker::score(const std::map<std::string, std::vector<Action>>& assignment,
                                    std::size_t element) const {
  Hypothesis hypothesis;
  hypothesis.assignment.assign(label_names_.size(), std::nullopt);
  for (const auto& [label, sequence] : assignment) {
    const auto it = std::find(label_names_.begin(), label_names_.end(), label);
    if (it == label_names_.end()) throw Error("PaperSketchTracker::score: label '" + label + "' is not in the sketch");
    hypothesis.assignment[static_cast<std::size_t>(it - label_names_.begin())] = sequence;
  }
  hypothesis.element = element;
  return score_of(hypothesis);
}

// paper: "If the hypothesis estimates the current time step t is in a
// subtask for which it has an assignment, it will execute the next action in
// that subtask." Otherwise, the variant the paper used: "the hypothesis makes
// an optimistic assumption that the first repeating subtask that has not yet
// been assigned will repeat as soon as possible and will have length as long
// as possible": the earliest start q of its next instance such that the plan
// since q is a prefix of its first instance, its length q - p - (the
// elements between at their shortest) as long as possible. The paper's
// example rests on knowing where that first instance starts ("it is also
// known that b^1 aligns with the beginning of the partial action solution.
// Due to the non-emptiness of subtasks, we know the first e found at t = 1
// [...] belongs to b^1"); paper silent on a first instance whose start is
// not known (an unassigned element before it, as CPR's check before its
// first cycle): the hypothesis then suggests nothing (NULL), as it does
// when no unassigned subtask repeats.
std::optional<Action> PaperSketchTracker::suggestion_of(const Hypothesis& hypothesis, bool& from_assignment) const {
  const std::size_t n = plan_.size();
  if (hypothesis.element < labels_.size()) {
    if (const auto& sequence = hypothesis.assignment[labels_[hypothesis.element]]) {
      from_assignment = true;
      return (*sequence)[n - hypothesis.start];
    }
  }
  from_assignment = false;
  const auto main = main_element(hypothesis);
  if (!main) return std::nullopt;
  const std::size_t j = *main, repeat = next_instance_[j];
  std::size_t before_min = 0, gap_min = 0;
  bool before_fixed = true;  // every element before the first instance assigned: its start is known
  for (std::size_t i = hypothesis.element; i < j; ++i) {
    before_min += min_length(hypothesis.assignment, i);
    before_fixed = before_fixed && hypothesis.assignment[labels_[i]].has_value();
  }
  for (std::size_t i = j + 1; i < repeat; ++i) gap_min += min_length(hypothesis.assignment, i);
  if (!before_fixed) return std::nullopt;
  // The first instance is [p, p + length) with length = q - gap_min - p,
  // which must exceed the `done` actions of the next instance already in
  // the plan.
  const std::size_t p = hypothesis.start + before_min;
  for (std::size_t q = p + gap_min + 1; q <= n; ++q) {
    const std::size_t done = n - q;
    if (p + gap_min + done + 1 <= q && same_actions(p, q, done)) return plan_[p + done];
  }
  return std::nullopt;
}

// paper: "hypotheses are ranked according to the score function (Equation 1)
// and only the top N_1 are kept active. We will refer to the hypotheses not
// in the top N_1 that we are not tracking as frozen." Paper silent on ties:
// the older hypothesis (lower id) ranks first.
void PaperSketchTracker::keep_top(std::vector<Hypothesis> candidates, bool count_frozen) {
  std::vector<std::pair<long long, std::size_t>> order;
  for (std::size_t i = 0; i < candidates.size(); ++i) order.emplace_back(score_of(candidates[i]), i);
  std::stable_sort(order.begin(), order.end(), [&](const auto& a, const auto& b) {
    if (a.first != b.first) return a.first > b.first;
    return candidates[a.second].id < candidates[b.second].id;
  });
  active_.clear();
  for (std::size_t r = 0; r < order.size(); ++r) {
    Hypothesis& hypothesis = candidates[order[r].second];
    if (r < active_limit_) {
      active_.push_back(std::move(hypothesis));
    } else {
      stats_.frozen += count_frozen;
      frozen_.push_back(std::move(hypothesis));
    }
  }
}

void PaperSketchTracker::extend(Action action) {
  if (plan_.size() >= horizon_) throw Error("PaperSketchTracker::extend: the plan already has the horizon's length");
  // paper: "Whenever the agent reaches a time step t on which it adds a new
  // partial solution action trajectory element a_t that is a repeat of a
  // previously encountered action in the current solution trajectory, new
  // subtask action hypotheses can be introduced."
  const bool repeats = action_counts_[action] > 0;
  plan_.push_back(action);
  ++action_counts_[action];

  std::vector<Hypothesis> candidates;
  for (Hypothesis& hypothesis : active_) {
    if (!update(hypothesis, plan_.size())) {
      ++stats_.dropped;
      continue;
    }
    candidates.push_back(std::move(hypothesis));
  }
  // paper: "we maintain a finite set of N_1 potential hypotheses which we
  // actively update and we do not the update the rest": only active
  // hypotheses make children.
  if (repeats) {
    const std::size_t parents = candidates.size();
    for (std::size_t i = 0; i < parents; ++i) {
      const Hypothesis parent = candidates[i];
      create_children(parent, candidates);
    }
  }
  // paper: "if we reach a point in where we have no more tracked consistent
  // hypotheses, we can unfreeze frozen hypotheses and continue". Paper
  // silent on how: every frozen hypothesis is brought up to the plan by the
  // updates it missed (not the children it would have made), and the top N1
  // of those still consistent become active.
  if (candidates.empty() && !frozen_.empty()) {
    std::vector<Hypothesis> thawed;
    for (Hypothesis& hypothesis : frozen_) {
      bool consistent = true;
      while (consistent && hypothesis.synced < plan_.size()) consistent = update(hypothesis, hypothesis.synced + 1);
      if (consistent) {
        thawed.push_back(std::move(hypothesis));
      } else {
        ++stats_.dropped;
      }
    }
    frozen_.clear();
    keep_top(std::move(thawed), /*count_frozen=*/false);  // those left frozen were frozen already
    stats_.unfrozen += static_cast<long long>(active_.size());
    return;
  }
  keep_top(std::move(candidates), /*count_frozen=*/true);
  stats_.peak_live = std::max(stats_.peak_live, active_.size() + frozen_.size());
}

void PaperSketchTracker::backtrack() {
  if (plan_.empty()) throw Error("PaperSketchTracker::backtrack: the plan is empty");
  // Algorithm 1, lines 16-17: "Backtrack to unroll past incorrect actions &
  // reset M". Paper silent on what M restarts from: the empty hypothesis, fed
  // the shortened plan again, so the set is the one this plan would have
  // made without the dead end.
  std::vector<Action> kept(plan_.begin(), plan_.end() - 1);
  reset();
  for (Action action : kept) extend(action);
}

std::optional<Action> PaperSketchTracker::suggest(const std::vector<bool>& failed) const {
  // paper: "Let H_{A',t} represent the set of hypotheses tracked by the agent
  // at time t that are not suggesting an action in A'_t and that are not
  // suggesting NULL. [...] the partial sketch M~* = argmax C(M~_i, t) with
  // the highest score is selected." active_ is in rank order.
  if (plan_.size() >= horizon_) return std::nullopt;
  for (const Hypothesis& hypothesis : active_) {
    bool from_assignment = false;
    const auto action = suggestion_of(hypothesis, from_assignment);
    if (!action) continue;
    const auto index = static_cast<std::size_t>(*action);
    if (index < failed.size() && failed[index]) continue;
    last_from_assignment_ = from_assignment;
    return action;
  }
  return std::nullopt;
}

std::vector<PaperSketchHypothesis> PaperSketchTracker::hypotheses() const {
  std::vector<PaperSketchHypothesis> out;
  auto describe = [&](const Hypothesis& hypothesis, bool active) {
    PaperSketchHypothesis view;
    view.id = hypothesis.id;
    for (std::size_t label = 0; label < label_names_.size(); ++label) {
      if (hypothesis.assignment[label]) view.assignment[label_names_[label]] = *hypothesis.assignment[label];
    }
    view.element = hypothesis.element;
    view.start = hypothesis.start;
    view.score = score_of(hypothesis);
    view.active = active;
    out.push_back(std::move(view));
  };
  for (const Hypothesis& hypothesis : active_) describe(hypothesis, true);
  std::vector<const Hypothesis*> frozen;
  for (const Hypothesis& hypothesis : frozen_) frozen.push_back(&hypothesis);
  std::sort(frozen.begin(), frozen.end(), [](const Hypothesis* a, const Hypothesis* b) { return a->id < b->id; });
  for (const Hypothesis* hypothesis : frozen) describe(*hypothesis, false);
  return out;
}

// --- the strategy ---

PlotsSketchPaper::PlotsSketchPaper(std::size_t active_hypotheses) : active_hypotheses_(active_hypotheses) {}

void PlotsSketchPaper::start(const Task& task) {
  if (!task.structure.sketch || task.structure.sketch->empty()) {
    throw InputError("agent 'sketch-paper' (PLOTS-Sketch as published) needs the demonstration's sketch, but " +
                     task.demo_source + " has no field 'sketch'; use 'nosketch' or 'bps' for a demo without one");
  }
  tracker_.emplace(*task.structure.sketch, task.horizon, active_hypotheses_);
  last_suggestion_.reset();
  std::fill(std::begin(tried_), std::end(tried_), 0);
  std::fill(std::begin(matched_), std::end(matched_), 0);
}

std::optional<Action> PlotsSketchPaper::suggest(const std::vector<Action>& plan, const std::vector<bool>& failed, Rng&) {
  assert(tracker_ && tracker_->plan().size() == plan.size());
  last_suggestion_ = tracker_->suggest(failed);
  last_suggestion_step_ = plan.size();
  if (!last_suggestion_) return std::nullopt;
  last_from_assignment_ = tracker_->last_suggestion_from_assignment();
  ++tried_[last_from_assignment_ ? 0 : 1];
  return last_suggestion_;
}

void PlotsSketchPaper::on_extend(const std::vector<Action>& plan) {
  if (last_suggestion_ && last_suggestion_step_ + 1 == plan.size() && *last_suggestion_ == plan.back()) {
    ++matched_[last_from_assignment_ ? 0 : 1];
  }
  last_suggestion_.reset();
  tracker_->extend(plan.back());
}

void PlotsSketchPaper::on_backtrack(const std::vector<Action>& plan) {
  last_suggestion_.reset();
  tracker_->backtrack();
  assert(tracker_->plan() == plan);
  (void)plan;
}

void PlotsSketchPaper::add_stats(AgentStats& stats) const {
  if (!tracker_) return;
  const PaperSketchStats& counts = tracker_->stats();
  stats["hypotheses_created"] = counts.created;
  stats["hypotheses_frozen"] = counts.frozen;
  stats["hypotheses_unfrozen"] = counts.unfrozen;
  stats["hypotheses_dropped"] = counts.dropped;
  stats["hypotheses_peak_live"] = static_cast<long long>(counts.peak_live);
  stats["suggestions_from_assignment"] = tried_[0];
  stats["suggestions_from_assignment_matched"] = matched_[0];
  stats["suggestions_optimistic"] = tried_[1];
  stats["suggestions_optimistic_matched"] = matched_[1];
}

const PaperSketchTracker& PlotsSketchPaper::tracker() const {
  if (!tracker_) throw Error("PlotsSketchPaper::tracker() before start()");
  return *tracker_;
}

namespace registrars {

void register_sketch_paper_agent(Registry& registry) {
  AgentEntry entry{
      "sketch-paper",
      "PLOTS-Sketch exactly as the paper's Algorithm 1 states it: the paper's row of Table 1 (needs a sketch)",
      [](const Parameters& parameters) {
        const std::uint64_t active = parameters.unsigned_integer("hypotheses");
        if (active == 0) throw InputError("parameter 'hypotheses' of agent 'sketch-paper' must be at least 1");
        return std::make_unique<PlanSearchAgent>(std::make_unique<PlotsSketchPaper>(static_cast<std::size_t>(active)));
      },
      {unsigned_parameter("hypotheses", PaperSketchTracker::kDefaultActiveHypotheses, "active hypotheses N1")},
      AgentNeeds{/*sketch=*/true, /*alignment=*/false}, /*table1_column=*/1,
      /*benchmarked_by_default=*/true, AgentFamily::plan_search};
  entry.reads = DemonstrationUse::sketch;
  entry.paper_column = "sketch";  // the paper's PLOTS-Sketch column is this algorithm's
  registry.add(std::move(entry));
}

}  // namespace registrars
}  // namespace plots

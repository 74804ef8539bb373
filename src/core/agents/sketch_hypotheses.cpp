// The hypothesis set of PLOTS-Sketch: the records, the beam (N1 active, the
// rest frozen, unfrozen when no active one is consistent), merging of
// identical hypotheses and the undo log that makes a backtrack restore the
// tracker of the shorter plan exactly. What a hypothesis may be instantiated from and
// what it suggests are the evidence rules (sketch_evidence.cpp); how elements
// cover the plan is alignment fitting (sketch_alignment.cpp).
#include "plots/agents/sketch_hypotheses.h"

#include <algorithm>
#include <iterator>
#include <limits>
#include <utility>

#include "hash_mix.h"
#include "plots/internal/plan_repeats.h"
#include "plots/errors.h"
#include "sketch_alignment.h"
#include "sketch_evidence.h"
#include "sketch_record.h"

namespace plots {

namespace {

using detail::HypothesisRecord;
using detail::kNone;
using detail::Span;
using Status = detail::HypothesisStatus;

// What one step did to an existing record, so a backtrack can undo it.
struct Change {
  std::uint32_t record;
  Status status;
  std::uint32_t element;
  std::uint32_t start;
};

// A horizon walk before one step moved it, so that after a backtrack the
// walk resumes instead of starting over.
struct WalkChange {
  std::uint32_t record;
  detail::HorizonWalk walk;
};

// What one step did, as ranges of the tracker's undo arrays (changes,
// walks, beams in SketchHypothesisTracker::State): one flat array each
// rather than vectors per step, so a step allocates nothing once they have
// grown and a long plan's log stays compact.
struct StepLog {
  std::size_t records_before = 0;
  std::size_t changes_begin = 0;
  std::size_t walks_begin = 0;
  std::size_t beam_begin = 0;  // the beam after the step, in rank order: beams[beam_begin, beam_end)
  std::size_t beam_end = 0;
  std::size_t width = 0;       // the beam's N1 after the step
  std::size_t patience = 0;    // and its patience (see SketchHypothesisTracker::State::stale)
};

int kind_rank(SuggestionKind kind) {
  switch (kind) {
    case SuggestionKind::from_assignment: return 0;
    case SuggestionKind::optimistic: return 1;
    case SuggestionKind::inexact: return 1;  // ranked as optimistic: see docs/agents.md, "Exact cover"
    case SuggestionKind::none: return 2;
  }
  return 2;
}

}  // namespace

struct SketchHypothesisTracker::State {
  State(const std::vector<std::string>& sketch, std::size_t horizon_, std::size_t limit)
      : labels(sketch),
        horizon(horizon_),
        active_limit(limit),
        width(limit),
        fitter(labels, plan, position_stamp, horizon_),
        evidence(labels, plan, fitter) {}

  detail::SketchLabels labels;
  std::size_t horizon = 0;
  std::size_t active_limit = 0;
  // The beam's width: N1, doubled (up to kMaxWidening N1) each time the beam
  // goes stale, and how many steps the beam may go without a fresh anchor
  // before it counts as stale (doubled each time too).
  std::size_t width = 0;
  std::size_t patience = kInitialPatience;

  PlanRepeatIndex plan;
  // position_stamp[x]: a number unique to the extension that wrote plan[x];
  // a backtrack followed by different actions gives new stamps.
  std::vector<std::uint64_t> position_stamp;
  std::uint64_t stamps = 0;
  detail::AlignmentFitter fitter;
  detail::SketchEvidence evidence;

  std::vector<HypothesisRecord> records;  // a record's index is its hypothesis id
  std::vector<StepLog> logs;              // logs[n]: what extending the plan to length n did
  std::vector<Change> changes;            // the steps' undo entries, in order (see StepLog)
  std::vector<WalkChange> walks;
  std::vector<std::uint32_t> beams;
  std::vector<std::uint32_t> active;
  std::size_t live = 0;
  std::uint64_t epoch = 0;
  SketchTrackerStats stats;

  const Span& span_of(const HypothesisRecord& record, std::uint32_t element) const {
    return record.assignment[labels.of_element[element]];
  }

  bool fits_horizon(const HypothesisRecord& record, std::size_t n) const {
    return fitter.fits_horizon(record.assignment, record.element, record.start, n, record.walk) &&
           fitter.open_stretch_fits(record.assignment, record.element, record.start, n);
  }

  // Brings a record's alignment up to plan length n. Returns false if the
  // plan contradicts the hypothesis.
  bool catch_up(std::uint32_t index, std::size_t n, StepLog& log) {
    HypothesisRecord& record = records[index];
    std::uint32_t j = record.element;
    std::size_t s = record.start;
    if (!fitter.walk_assigned(record.assignment, j, s, n)) return false;
    if (j != record.element || s != record.start) {
      if (index < log.records_before) changes.push_back({index, record.status, record.element, record.start});
      record.element = j;
      record.start = static_cast<std::uint32_t>(s);
      record.rank_epoch = std::numeric_limits<std::uint64_t>::max();
      record.cache_epoch = std::numeric_limits<std::uint64_t>::max();
      for (auto& alternatives : record.alternatives) alternatives.epoch = std::numeric_limits<std::uint64_t>::max();
    }
    const detail::HorizonWalk walk = record.walk;
    const bool fits = fits_horizon(record, n);
    if (index < log.records_before && record.walk != walk) walks.push_back({index, walk});
    return fits;
  }

  // Brings every frozen hypothesis up to plan length n, drops those the plan
  // contradicts, and keeps the best of them and `beam` active.
  void unfreeze_all(std::vector<std::uint32_t>& beam, std::size_t n, StepLog& log) {
    for (std::uint32_t index = 0; index < records.size(); ++index) {
      if (records[index].status != Status::frozen) continue;
      set_status(index, Status::active, log);
      ++stats.unfrozen;
      if (catch_up(index, n, log)) {
        beam.push_back(index);
      } else {
        set_status(index, Status::dropped, log);
        ++stats.dropped;
      }
    }
    keep_best(beam, log);
  }

  // Whether no active hypothesis but the empty one has been anchored within
  // the last `patience` steps (the empty one alone is not stale: every
  // frozen one is unfrozen then anyway).
  bool stale(const std::vector<std::uint32_t>& beam, std::size_t n) const {
    std::size_t freshest = 0;
    bool any = false;
    for (std::uint32_t index : beam) {
      if (index == 0) continue;
      any = true;
      freshest = std::max<std::size_t>(freshest, records[index].start);
    }
    return any && n > freshest + patience;
  }

  void set_status(std::uint32_t index, Status status, StepLog& log) {
    HypothesisRecord& record = records[index];
    if (record.status == status) return;
    if (index < log.records_before) changes.push_back({index, record.status, record.element, record.start});
    if (record.status == Status::dropped) ++live;
    if (status == Status::dropped) --live;
    record.status = status;
  }

  // Records the beam, width and patience a step ends with and closes its log.
  void finish_step(StepLog& log, const std::vector<std::uint32_t>& beam) {
    log.beam_begin = beams.size();
    beams.insert(beams.end(), beam.begin(), beam.end());
    log.beam_end = beams.size();
    log.width = width;
    log.patience = patience;
    active = beam;
    logs.push_back(log);
  }

  std::uint64_t assignment_hash(const std::vector<Span>& assignment) const {
    std::uint64_t hash = 0x5157;
    for (std::size_t label = 0; label < assignment.size(); ++label) {
      const Span& span = assignment[label];
      if (!span.assigned()) continue;
      hash = detail::mix_hash(hash, label);
      hash = detail::mix_hash(hash, span.length);
      for (std::uint32_t k = 0; k < span.length; ++k) {
        hash = detail::mix_hash(hash, static_cast<std::uint64_t>(plan[span.start + k]));
      }
    }
    return hash;
  }

  static std::uint64_t key_of(const HypothesisRecord& record) {
    return detail::mix_hash(detail::mix_hash(record.content_hash, record.element), record.start);
  }

  bool same_hypothesis(const HypothesisRecord& a, const HypothesisRecord& b) const {
    if (a.element != b.element || a.start != b.start || a.content_hash != b.content_hash) return false;
    for (std::size_t label = 0; label < a.assignment.size(); ++label) {
      const Span& x = a.assignment[label];
      const Span& y = b.assignment[label];
      if (x.length != y.length) return false;
      if (x.assigned() && !plan.same(x.start, y.start, x.length)) return false;
    }
    return true;
  }

  // Adds a child unless it cannot fit the horizon or duplicates a live
  // hypothesis anchored at this step. Returns whether it was consistent
  // (created or a duplicate).
  bool add_child(HypothesisRecord child, std::size_t n,
                 std::unordered_multimap<std::uint64_t, std::uint32_t>& anchored_now, std::vector<std::uint32_t>& beam) {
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

  // Score C(M, t) and the explained actions at the current plan length
  // (cached).
  const HypothesisRecord& evaluate_rank(std::uint32_t index) const {
    const HypothesisRecord& record = records[index];
    if (record.rank_epoch == epoch) return record;
    record.rank_epoch = epoch;
    evidence.evaluate_rank(record, plan.size());
    return record;
  }

  // The same and the suggestion (cached).
  const HypothesisRecord& evaluate(std::uint32_t index) const {
    const HypothesisRecord& record = evaluate_rank(index);
    if (record.cache_epoch == epoch) return record;
    record.cache_epoch = epoch;
    evidence.evaluate_suggestion(record, plan.size());
    return record;
  }

  // kind_rank of a record's suggestion, without its guesses where the kind
  // does not need them.
  int suggestion_rank(std::uint32_t index) const {
    const SuggestionKind known = evidence.assignment_kind(records[index], plan.size());
    return known == SuggestionKind::optimistic ? kind_rank(evaluate(index).kind) : kind_rank(known);
  }

  bool inside_assigned_element(const HypothesisRecord& record) const {
    return record.element < labels.length() && span_of(record, record.element).assigned();
  }

  // Rank order: more of the plan explained as repeats; then the higher
  // score C; then a suggestion from an assignment before an optimistic one
  // before none; then the later anchor (the alignment backed by more recent
  // evidence); then the older hypothesis. C alone (the paper's order) counts
  // what a hypothesis predicts, not what it has shown: a chance one-action
  // repeat that implies a long assignment for a frequent label predicts
  // much, and on long procedures such hypotheses filled the beam and froze
  // the true one (docs/agents.md, "Beam").
  bool ranks_before(std::uint32_t a, std::uint32_t b) const {
    const HypothesisRecord& x = evaluate_rank(a);
    const HypothesisRecord& y = evaluate_rank(b);
    if (x.explained != y.explained) return x.explained > y.explained;
    if (x.score != y.score) return x.score > y.score;
    const int x_kind = suggestion_rank(a);
    const int y_kind = suggestion_rank(b);
    if (x_kind != y_kind) return x_kind < y_kind;
    if (x.start != y.start) return x.start > y.start;
    return a < b;
  }

  void rank(std::vector<std::uint32_t>& beam) const {
    std::sort(beam.begin(), beam.end(), [this](std::uint32_t a, std::uint32_t b) { return ranks_before(a, b); });
  }

  static std::size_t assigned_labels(const HypothesisRecord& record) {
    return static_cast<std::size_t>(std::count_if(record.assignment.begin(), record.assignment.end(),
                                                  [](const Span& span) { return span.assigned(); }));
  }

  // Keeps the best `width` hypotheses active and freezes the rest. The
  // empty hypothesis (record 0) is never frozen and does not count: every
  // instantiation chain starts from it, and once short chance repeats give
  // N1 others a higher C (one-action assignments of labels with many
  // instances score well), freezing it would stop the tracker from ever
  // instantiating the subtasks whose repeats it has not seen yet.
  void keep_best(std::vector<std::uint32_t>& beam, StepLog& log) {
    rank(beam);
    // The best N1 are kept, and hypotheses with as much evidence as the
    // last of them, up to the widest beam: with the evidence tied (a
    // periodic stretch split in every way between two labels) the cut-off
    // would otherwise fall by the score C, which says nothing about which
    // split is true.
    std::vector<char> keep(beam.size(), 0);
    std::size_t counted = 0;
    long long last_evidence = -1;
    for (std::size_t k = 0; k < beam.size(); ++k) {
      const std::uint32_t index = beam[k];
      if (index == 0) {
        keep[k] = 1;
        continue;
      }
      const long long evidence = evaluate_rank(index).explained;
      const bool tied = last_evidence > 0 && evidence == last_evidence && counted < kMaxWidening * active_limit;
      if (counted < width || tied) {
        keep[k] = 1;
        ++counted;
        last_evidence = evidence;
      }
    }
    // So is the parent of each kept one that assigns fewer labels than it:
    // a child that assigned a label from a chance repeat explains at least
    // as much of the plan as its parent, and freezing the parent for it
    // would leave no hypothesis that can still assign that label correctly
    // (docs/agents.md, "Beam").
    std::vector<std::uint32_t> parents;
    for (std::size_t k = 0; k < beam.size(); ++k) {
      if (!keep[k] || beam[k] == 0) continue;
      const HypothesisRecord& record = records[beam[k]];
      if (record.parent != kNone && record.parent != 0 &&
          assigned_labels(records[record.parent]) < assigned_labels(record)) {
        parents.push_back(record.parent);
      }
    }
    std::sort(parents.begin(), parents.end());
    // So is a hypothesis that differs from a kept one (or a kept parent)
    // only in where it split the plan: the same anchor and the same labels
    // assigned, with at most one action less explained as repeats. Moving a
    // boundary by one action gains a repeated action whenever the action
    // beside both instances happens to agree (s1 s3 with s1 = 1 4 2,
    // s3 = 2 4 also splits as 1 4 | 2 2 4 when the action before s3's second
    // instance is 2), which on an unstructured plan is one time in k, so
    // the truth is often such a sibling of the best-ranked split; frozen,
    // an open hypothesis misses the repeats that would move it on and never
    // catches up (docs/agents.md, "Beam").
    auto split_key = [&](const HypothesisRecord& record) {
      std::uint64_t key = detail::mix_hash(detail::mix_hash(0x51b1, record.element), record.start);
      for (std::size_t label = 0; label < record.assignment.size(); ++label) {
        if (record.assignment[label].assigned()) key = detail::mix_hash(key, label);
      }
      return key;
    };
    // (split key, explained) of the kept ones, sorted: the last entry of a
    // key is the most explained of its splits. A sorted vector, not a hash
    // map: this runs at every step, and the map's nodes were a heap block
    // per kept hypothesis.
    std::vector<std::pair<std::uint64_t, long long>> kept_splits;
    for (std::size_t k = 0; k < beam.size(); ++k) {
      const std::uint32_t index = beam[k];
      if (index == 0 || !(keep[k] || std::binary_search(parents.begin(), parents.end(), index))) continue;
      kept_splits.emplace_back(split_key(records[index]), evaluate_rank(index).explained);
    }
    std::sort(kept_splits.begin(), kept_splits.end());
    auto most_explained = [&](std::uint64_t key) -> const long long* {
      const auto it = std::upper_bound(kept_splits.begin(), kept_splits.end(),
                                       std::make_pair(key, std::numeric_limits<long long>::max()));
      return it == kept_splits.begin() || std::prev(it)->first != key ? nullptr : &std::prev(it)->second;
    };
    std::size_t siblings = 0;
    for (std::size_t k = 0; k < beam.size() && siblings < kMaxWidening * active_limit; ++k) {
      const std::uint32_t index = beam[k];
      if (keep[k] || std::binary_search(parents.begin(), parents.end(), index)) continue;
      const long long* best = most_explained(split_key(records[index]));
      if (best != nullptr && evaluate_rank(index).explained + 1 >= *best) {
        keep[k] = 1;
        ++siblings;
      }
    }
    std::vector<std::uint32_t> kept;
    kept.reserve(counted + parents.size() + siblings + 1);
    for (std::size_t k = 0; k < beam.size(); ++k) {
      const std::uint32_t index = beam[k];
      if (keep[k] || std::binary_search(parents.begin(), parents.end(), index)) {
        kept.push_back(index);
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
    : state_(std::make_unique<State>(sketch, horizon,
                                     active_limit == 0 ? kDefaultActiveHypotheses : active_limit)) {
  State& st = *state_;
  HypothesisRecord root;
  root.assignment.assign(st.labels.names.size(), Span{});
  root.content_hash = st.assignment_hash(root.assignment);
  StepLog log;
  std::vector<std::uint32_t> beam;
  st.records.push_back(std::move(root));
  st.live = 1;
  st.stats.created = 1;
  // A sketch that no lengths can make cover the demonstration is loose (its
  // instances of a label differ): exact cover would refuse every hypothesis.
  st.fitter.set_exact_cover(st.fitter.covers_exactly(st.records[0].assignment, {}, {}, 0, 0));
  if (st.fits_horizon(st.records[0], 0)) {
    beam.push_back(0);
  } else {
    // The sketch has more elements than the procedure has actions: no
    // instantiation exists, so the tracker never suggests anything.
    st.records[0].status = Status::dropped;
    st.live = 0;
    ++st.stats.dropped;
  }
  st.finish_step(log, beam);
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
  log.changes_begin = st.changes.size();
  log.walks_begin = st.walks.size();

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
    st.unfreeze_all(beam, n, log);
  }

  // Hypotheses whose alignment now ends at the plan's end can coincide (two
  // routes to the same assignment and alignment); keep the older one.
  std::unordered_multimap<std::uint64_t, std::uint32_t> anchored_now;
  std::vector<std::uint32_t> survivors;
  for (std::uint32_t index : beam) {
    const HypothesisRecord& record = st.records[index];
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
  for (std::size_t k = 0; k < parents; ++k) {
    const std::uint32_t parent = beam[k];
    st.evidence.instantiate(parent, st.records[parent], n, [&](HypothesisRecord child) {
      return st.add_child(std::move(child), n, anchored_now, beam);
    });
  }
  st.keep_best(beam, log);
  if (st.stale(beam, n)) {
    // Every active hypothesis but the empty one has gone `patience` steps
    // without a fresh anchor: the beam's evidence has collapsed (chance
    // hypotheses that stay consistent because their open element can
    // stretch), and the hypothesis that would explain the plan may be
    // frozen. Widen the beam and rank the frozen ones with the rest again.
    st.width = std::min(2 * st.width, kMaxWidening * st.active_limit);
    st.patience *= 2;
    ++st.stats.widened;
    st.unfreeze_all(beam, n, log);
  }

  st.finish_step(log, beam);
  st.stats.peak_live = std::max(st.stats.peak_live, st.live);
}

void SketchHypothesisTracker::backtrack() {
  State& st = *state_;
  if (st.plan.empty()) throw Error("sketch hypotheses: backtrack past the empty plan");
  const StepLog& log = st.logs.back();
  for (std::size_t k = st.walks.size(); k-- > log.walks_begin;) st.records[st.walks[k].record].walk = st.walks[k].walk;
  for (std::size_t k = st.changes.size(); k-- > log.changes_begin;) {
    const Change* it = &st.changes[k];
    HypothesisRecord& record = st.records[it->record];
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
  st.walks.resize(log.walks_begin);
  st.changes.resize(log.changes_begin);
  st.beams.resize(log.beam_begin);
  st.logs.pop_back();
  const StepLog& previous = st.logs.back();
  st.active.assign(st.beams.begin() + static_cast<std::ptrdiff_t>(previous.beam_begin),
                   st.beams.begin() + static_cast<std::ptrdiff_t>(previous.beam_end));
  st.width = st.logs.back().width;
  st.patience = st.logs.back().patience;
  st.plan.pop();
  st.position_stamp.pop_back();
  ++st.epoch;
}

const std::vector<Action>& SketchHypothesisTracker::plan() const { return state_->plan.plan(); }

std::optional<SketchSuggestion> SketchHypothesisTracker::best_suggestion(const std::vector<bool>& failed) const {
  const State& st = *state_;
  auto open = [&](Action action) {
    const auto a = static_cast<std::size_t>(action);
    return a >= failed.size() || !failed[a];
  };
  // Suggestions resting on the sketch (from an assignment, or exact) come
  // before inexact ones, whatever their hypotheses' rank; within each, the
  // hypotheses' suggestions in rank order, then the optimistic ones' next
  // guesses in the same order, before guessing uniformly.
  for (const bool exact : {true, false}) {
    auto qualifies = [&](const HypothesisRecord& record) {
      const bool rests_on_sketch = record.kind != SuggestionKind::inexact && record.covers;
      return record.suggestion && rests_on_sketch == exact && open(*record.suggestion);
    };
    // A suggestion from an assignment comes first: the best ranked one.
    // Only hypotheses inside an assigned element can make one, so the
    // guesses of the others are not needed when one does.
    for (std::uint32_t index : st.active) {  // already in rank order
      if (!st.inside_assigned_element(st.records[index])) continue;
      const HypothesisRecord& record = st.evaluate(index);
      if (record.kind == SuggestionKind::from_assignment && qualifies(record)) {
        return SketchSuggestion{*record.suggestion, record.kind, index};
      }
    }
    // Otherwise the guess that continues the most plan actions, the best
    // ranked of those: a guess whose element the plan already ends m
    // actions of holds by chance with probability k^-m, so a hypothesis
    // that ranks higher on weaker evidence does not override it.
    const HypothesisRecord* chosen = nullptr;
    std::uint32_t chosen_index = 0;
    for (std::uint32_t index : st.active) {
      if (st.inside_assigned_element(st.records[index])) continue;
      const HypothesisRecord& record = st.evaluate(index);
      if (!qualifies(record)) continue;
      if (!chosen || record.support > chosen->support) {
        chosen = &record;
        chosen_index = index;
      }
    }
    if (chosen) return SketchSuggestion{*chosen->suggestion, chosen->kind, chosen_index};
    for (std::uint32_t index : st.active) {
      if (const std::optional<Action> action = st.evidence.alternative(st.evaluate(index), st.plan.size(), failed, exact)) {
        return SketchSuggestion{*action, exact ? SuggestionKind::optimistic : SuggestionKind::inexact, index};
      }
    }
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
    const HypothesisRecord& record = st.evaluate(index);
    SketchHypothesis view;
    view.id = index;
    if (record.parent != kNone) view.parent = record.parent;
    view.created_at = record.created_at;
    for (std::size_t label = 0; label < record.assignment.size(); ++label) {
      const Span& span = record.assignment[label];
      if (!span.assigned()) continue;
      std::vector<Action>& actions = view.assignment[st.labels.names[label]];
      for (std::uint32_t k = 0; k < span.length; ++k) actions.push_back(st.plan[span.start + k]);
    }
    view.complete_elements = record.element;
    view.in_progress_start = record.start;
    view.inside_assigned_subtask =
        record.element < st.labels.length() && st.span_of(record, record.element).assigned();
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
  for (std::size_t n = 1; n <= horizon; ++n) per_length += 3 * (n / 2) + 2;
  // Active at once: the empty hypothesis, the beam at its widest, a
  // protected parent for each of those and as many siblings.
  return 1 + (3 * kMaxWidening * limit + 1) * per_length;
}

}  // namespace plots

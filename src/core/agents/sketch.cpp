// The `sketch` agent: PLOTS-Sketch as the exploration strategy of the plan
// search, following the hypothesis tracker's suggestion, and its
// registration.
#include <algorithm>
#include <cassert>
#include <string>

#include "plots/agents/sketch_hypotheses.h"
#include "plots/errors.h"
#include "plots/registry.h"

namespace plots {

PlotsSketch::PlotsSketch(std::size_t active_hypotheses) : active_hypotheses_(active_hypotheses) {}

namespace {
std::size_t kind_index(SuggestionKind kind) {
  switch (kind) {
    case SuggestionKind::from_assignment: return 0;
    case SuggestionKind::optimistic: return 1;
    case SuggestionKind::inexact: return 2;
    case SuggestionKind::none: break;
  }
  return 1;
}
}  // namespace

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
  ++tried_[kind_index(last_suggestion_->kind)];
  return last_suggestion_->action;
}

void PlotsSketch::on_extend(const std::vector<Action>& plan) {
  if (last_suggestion_ && last_suggestion_step_ + 1 == plan.size() && last_suggestion_->action == plan.back()) {
    ++matched_[kind_index(last_suggestion_->kind)];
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
  stats["hypotheses_widened"] = counts.widened;
  stats["hypotheses_peak_live"] = static_cast<long long>(counts.peak_live);
  stats["suggestions_from_assignment"] = tried_[0];
  stats["suggestions_from_assignment_matched"] = matched_[0];
  stats["suggestions_optimistic"] = tried_[1];
  stats["suggestions_optimistic_matched"] = matched_[1];
  stats["suggestions_inexact"] = tried_[2];
  stats["suggestions_inexact_matched"] = matched_[2];
}

const SketchHypothesisTracker& PlotsSketch::tracker() const {
  if (!tracker_) throw Error("PlotsSketch::tracker() before start()");
  return *tracker_;
}

namespace registrars {

void register_sketch_agent(Registry& registry) {
  AgentEntry entry{
      "sketch", "PLOTS-Sketch: BPS guided by hypotheses about the demo's sketch (needs a sketch)",
      [](const Parameters& parameters) {
        const std::uint64_t active = parameters.unsigned_integer("hypotheses");
        if (active == 0) throw InputError("parameter 'hypotheses' of agent 'sketch' must be at least 1");
        return std::make_unique<PlanSearchAgent>(std::make_unique<PlotsSketch>(static_cast<std::size_t>(active)));
      },
      {unsigned_parameter("hypotheses", SketchHypothesisTracker::kDefaultActiveHypotheses,
                          "active hypotheses N1 (also --hypotheses)")},
      AgentNeeds{/*sketch=*/true, /*alignment=*/false}, /*table1_column=*/1,
      /*benchmarked_by_default=*/true, AgentFamily::plan_search};
  entry.reads = DemonstrationUse::sketch;
  // It extends the paper's algorithm (`sketch-paper` is the algorithm as
  // published): shown beside the same PLOTS-Sketch figures, to be beaten.
  registry.add(std::move(entry));
}

}  // namespace registrars
}  // namespace plots

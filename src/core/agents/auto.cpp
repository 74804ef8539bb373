// The `auto` agent (PLOTS-Auto): the transition memory, the
// arbitration between suggestion sources by their hit rates in this run,
// and the registration. The sources themselves are the other agents'
// components, used as they are: the sketch hypothesis tracker, the repeated
// subsequences and the oracle alignment.
#include "plots/agents/auto.h"

#include <algorithm>
#include <cassert>
#include <string>

#include "hash_mix.h"
#include "plots/errors.h"
#include "plots/registry.h"

namespace plots {

// --- TransitionMemory ---

std::uint64_t TransitionMemory::hash_of(const Observation& observation) {
  std::uint64_t hash = 0x6f62;
  for (std::int32_t value : observation) hash = detail::mix_hash(hash, static_cast<std::uint32_t>(value));
  return hash;
}

std::uint64_t TransitionMemory::pair_key(std::uint32_t observation, Action action) {
  return (static_cast<std::uint64_t>(observation) << 32) | static_cast<std::uint32_t>(action);
}

std::uint64_t TransitionMemory::step_key(std::size_t step, std::uint32_t observation) {
  return (static_cast<std::uint64_t>(step) << 32) | observation;
}

void TransitionMemory::clear() { *this = TransitionMemory(); }

std::uint32_t TransitionMemory::intern(const Observation& observation) {
  const auto fresh = static_cast<std::uint32_t>(same_hash_.size());
  auto [newest, added] = ids_.try_emplace(hash_of(observation), fresh);
  if (!added) {
    for (std::uint32_t id = *newest; id != kUnknown; id = same_hash_[id]) {
      const std::int32_t* values = observation_values_.data() + observation_start_[id];
      const std::size_t size = observation_start_[id + 1] - observation_start_[id];
      if (size == observation.size() && std::equal(observation.begin(), observation.end(), values)) return id;
    }
  }
  same_hash_.push_back(added ? kUnknown : *newest);
  *newest = fresh;
  observation_values_.insert(observation_values_.end(), observation.begin(), observation.end());
  observation_start_.push_back(static_cast<std::uint32_t>(observation_values_.size()));
  return fresh;
}

void TransitionMemory::see(std::size_t step, const Observation& observation) {
  current_ = intern(observation);
  // The runner only lets an episode reach `step` after every earlier step
  // matched, so what is seen there is the demonstrated observation.
  if (demonstrated_.size() <= step) demonstrated_.resize(step + 1, kUnknown);
  demonstrated_[step] = current_;
}

void TransitionMemory::record(std::size_t step, Action action, const Observation& next, bool matched) {
  assert(current_ != kUnknown);
  const std::uint32_t outcome = intern(next);
  if (matched) {
    if (demonstrated_.size() <= step + 1) demonstrated_.resize(step + 2, kUnknown);
    demonstrated_[step + 1] = outcome;
    ChoiceList& list = *matched_from_.try_emplace(current_, ChoiceList{}).first;
    bool known = false;
    for (std::uint32_t c = list.first; c != kUnknown && !known; c = choices_[c].next) known = choices_[c].action == action;
    if (!known) {
      const auto added = static_cast<std::uint32_t>(choices_.size());
      choices_.push_back(Choice{action, kUnknown});
      if (list.last == kUnknown) {
        list.first = added;
      } else {
        choices_[list.last].next = added;
      }
      list.last = added;
    }
  } else {
    rejected_.try_emplace(step_key(step + 1, outcome), true);
  }
  auto [pair, fresh] = transitions_.try_emplace(pair_key(current_, action), Outcome{outcome, false});
  if (!fresh && !pair->aliased && pair->next != outcome) {
    // The same observation and action gave two next observations: a hidden
    // state differs, and the pair's memory would mislead in either
    // direction.
    pair->aliased = true;
    ++aliased_pairs_;
  }
}

TransitionMemory::Prediction TransitionMemory::predict(std::size_t step, Action action) const {
  const Outcome* pair = transitions_.find(pair_key(current_, action));
  if (pair == nullptr || pair->aliased) return Prediction::unknown;
  const std::uint32_t wanted = demonstrated(step + 1);
  if (wanted != kUnknown) return pair->next == wanted ? Prediction::matches : Prediction::fails;
  return rejected_.find(step_key(step + 1, pair->next)) != nullptr ? Prediction::fails : Prediction::unknown;
}

std::optional<Action> TransitionMemory::known_to_match(std::size_t step, const std::vector<bool>& failed) const {
  if (demonstrated(step + 1) == kUnknown) return std::nullopt;
  for (std::size_t a = 0; a < failed.size(); ++a) {
    if (!failed[a] && predict(step, static_cast<Action>(a)) == Prediction::matches) return static_cast<Action>(a);
  }
  return std::nullopt;
}

std::optional<Action> TransitionMemory::earlier_choice(std::size_t step, const std::vector<bool>& failed) const {
  const ChoiceList* list = matched_from_.find(current_);
  if (list == nullptr) return std::nullopt;
  for (std::uint32_t c = list->first; c != kUnknown; c = choices_[c].next) {
    const Action action = choices_[c].action;
    const auto a = static_cast<std::size_t>(action);
    if (a < failed.size() && failed[a]) continue;
    if (predict(step, action) == Prediction::fails) continue;
    return action;
  }
  return std::nullopt;
}

// --- PlotsAuto ---

const char* PlotsAuto::source_name(std::size_t source) {
  switch (source) {
    case transition: return "transition";
    case alignment: return "alignment";
    case assignment: return "from_assignment";
    case repeats: return "repeats";
    case revisit: return "revisit";
    case optimistic: return "optimistic";
    default: return "?";
  }
}

unsigned PlotsAuto::parse_groups(const std::string& text, const std::string& owner) {
  if (text == "all") return kAllGroups;
  unsigned groups = 0;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = std::min(text.find('.', begin), text.size());
    const std::string name = text.substr(begin, end - begin);
    if (name == "sketch") {
      groups |= sketch_group;
    } else if (name == "alignment") {
      groups |= alignment_group;
    } else if (name == "repeats") {
      groups |= repeats_group;
    } else if (name == "memory") {
      groups |= memory_group;
    } else {
      throw InputError(owner + ": unknown source '" + name + "' in '" + text +
                       "' (expected 'all' or sketch, alignment, repeats, memory separated by '.')");
    }
    if (end == text.size()) break;
    begin = end + 1;
  }
  return groups;
}

PlotsAuto::PlotsAuto(std::size_t active_hypotheses, unsigned groups)
    : active_hypotheses_(active_hypotheses), groups_(groups) {}

void PlotsAuto::start(const Task& task) {
  tracker_.reset();
  if ((groups_ & sketch_group) && task.structure.sketch && !task.structure.sketch->empty()) {
    tracker_.emplace(*task.structure.sketch, task.horizon, active_hypotheses_);
  }
  alignment_.reset();
  if ((groups_ & alignment_group) && task.structure.sketch && task.structure.alignment) {
    alignment_.emplace();
    alignment_->start(task);  // validates the alignment against the sketch
  }
  subsequences_ = RepeatedSubsequences();
  memory_.clear();
  sources_.fill(SuggestionSource{});
  fail_predictions_ = SuggestionSource{};
  pending_ = Pending{};
}

std::optional<Action> PlotsAuto::suggest(const std::vector<Action>& plan, const std::vector<bool>& failed, Rng& rng) {
  const std::size_t step = plan.size();
  pending_ = Pending{};
  pending_.step = step;
  pending_.valid = true;
  if (tracker_) {
    if (const std::optional<SketchSuggestion> best = tracker_->best_suggestion(failed)) {
      // Exact and inexact guesses are one source: splitting them was
      // measured and not kept (docs/agents.md, "PLOTS-Auto").
      pending_.action[best->kind == SuggestionKind::from_assignment ? assignment : optimistic] = best->action;
    }
  }
  if (groups_ & repeats_group) pending_.action[repeats] = subsequences_.suggest(failed);
  if (alignment_) pending_.action[alignment] = alignment_->suggest(plan, failed, rng);
  const bool use_memory = (groups_ & memory_group) != 0;
  if (use_memory) {
    pending_.action[transition] = memory_.known_to_match(step, failed);
    pending_.action[revisit] = memory_.earlier_choice(step, failed);
  }

  // Without the alignment, the sketch's hypothesis is the most informed
  // source there is: follow it as `sketch` does, unless the memory knows
  // the answer (the simulator gave it before, from this observation).
  if (!alignment_ && !pending_.action[transition]) {
    for (std::size_t s : {assignment, optimistic}) {
      if (pending_.action[s]) return pending_.action[s];
    }
  }

  // Each untried action's chance of being right: the best hit rate among
  // the sources suggesting it, but never below a uniform guess among the
  // untried actions (a source worse than that is ignored), and discounted
  // by the memory's "will fail" record when the memory expects it to fail.
  std::size_t untried = 0;
  for (bool f : failed) untried += f ? 0 : 1;
  if (untried == 0) return std::nullopt;  // the search backtracks before asking; nothing to order
  const double uniform = 1.0 / static_cast<double>(untried);
  const double fails_discount = 1.0 - fail_predictions_.hit_rate();

  struct Candidate {
    double chance = 0;
    std::size_t agreeing = 0;  // sources that suggest it and beat a uniform guess
    std::size_t first_source = kSources;
  };
  std::vector<Candidate> candidates(failed.size());
  bool any_preference = false;
  for (std::size_t a = 0; a < failed.size(); ++a) {
    if (failed[a]) continue;
    Candidate& candidate = candidates[a];
    candidate.chance = uniform;
    for (std::size_t s = 0; s < kSources; ++s) {
      if (!pending_.action[s] || static_cast<std::size_t>(*pending_.action[s]) != a) continue;
      const double rate = sources_[s].hit_rate();
      if (rate <= uniform) continue;
      candidate.chance = std::max(candidate.chance, rate);
      ++candidate.agreeing;
      candidate.first_source = std::min(candidate.first_source, s);
    }
    if (use_memory && memory_.predict(step, static_cast<Action>(a)) == TransitionMemory::Prediction::fails) {
      candidate.chance *= fails_discount;
    }
    if (candidate.agreeing > 0 || candidate.chance != uniform) any_preference = true;
  }
  if (!any_preference) {
    // No source beats a uniform guess here. The sketch's hypothesis, else the
    // plan's repeats, still carries what a uniform guess lacks (which subtask
    // a step is likely in), so follow it as `sketch` or `nosketch` would;
    // without either, the search's own choice.
    for (std::size_t s : {assignment, optimistic, repeats}) {
      if (pending_.action[s]) return pending_.action[s];
    }
    return std::nullopt;
  }

  auto better = [](const Candidate& x, const Candidate& y) {
    if (x.chance != y.chance) return x.chance > y.chance;
    if (x.agreeing != y.agreeing) return x.agreeing > y.agreeing;
    return x.first_source < y.first_source;
  };
  std::vector<Action> best;
  for (std::size_t a = 0; a < failed.size(); ++a) {
    if (failed[a]) continue;
    if (best.empty() || better(candidates[a], candidates[static_cast<std::size_t>(best.front())])) {
      best.assign(1, static_cast<Action>(a));
    } else if (!better(candidates[static_cast<std::size_t>(best.front())], candidates[a])) {
      best.push_back(static_cast<Action>(a));
    }
  }
  return best.size() == 1 ? best.front() : best[uniform_index(rng, best.size())];
}

void PlotsAuto::see(std::size_t step, const Observation& observation) { memory_.see(step, observation); }

void PlotsAuto::heard(std::size_t step, Action action, const Observation& next, bool matched, bool frontier) {
  if (frontier && pending_.valid && pending_.step == step) {
    // A source whose suggestion was tried learns whether it was right. One
    // that suggested another action learns it was wrong when this one
    // matched: on a deterministic procedure the step is then resolved. (If
    // two actions give the same observation this counts a right suggestion
    // as wrong; it only makes that source look worse than it is.) After a
    // mismatch of another action its suggestion is still open.
    for (std::size_t s = 0; s < kSources; ++s) {
      if (!pending_.action[s]) continue;
      const bool tried = *pending_.action[s] == action;
      if (!tried && !matched) continue;
      ++sources_[s].suggested;
      if (tried && matched) ++sources_[s].matched;
    }
    if (memory_.predict(step, action) == TransitionMemory::Prediction::fails) {
      ++fail_predictions_.suggested;
      if (!matched) ++fail_predictions_.matched;
    }
    pending_.valid = false;
  }
  memory_.record(step, action, next, matched);
}

void PlotsAuto::on_extend(const std::vector<Action>& plan) {
  if (tracker_) tracker_->extend(plan.back());
  subsequences_.extend(plan.back());
}

void PlotsAuto::on_backtrack(const std::vector<Action>& plan) {
  if (tracker_) tracker_->backtrack();
  subsequences_.backtrack();
  assert(subsequences_.plan() == plan);
  (void)plan;
}

void PlotsAuto::add_stats(AgentStats& stats) const {
  for (std::size_t s = 0; s < kSources; ++s) {
    const std::string name = std::string("suggestions_") + source_name(s);
    stats[name] = sources_[s].suggested;
    stats[name + "_matched"] = sources_[s].matched;
  }
  stats["memory_pairs"] = static_cast<long long>(memory_.pairs());
  stats["memory_aliased_pairs"] = memory_.aliased_pairs();
  stats["memory_fail_predictions"] = fail_predictions_.suggested;
  stats["memory_fail_predictions_right"] = fail_predictions_.matched;
  if (tracker_) stats["hypotheses_created"] = tracker_->stats().created;
  stats["subtasks_hypothesised"] = static_cast<long long>(subsequences_.size());
}

// --- PlotsAutoAgent ---

PlotsAutoAgent::PlotsAutoAgent(std::size_t active_hypotheses, unsigned groups)
    : PlotsAutoAgent(std::make_unique<PlotsAuto>(active_hypotheses, groups)) {}

PlotsAutoAgent::PlotsAutoAgent(std::unique_ptr<PlotsAuto> strategy)
    : strategy_(strategy.get()), search_(std::move(strategy)) {}

void PlotsAutoAgent::start(const Task& task) { search_.start(task); }

Action PlotsAutoAgent::propose(std::size_t step, const Observation& observation, Rng& rng) {
  strategy_->see(step, observation);
  return search_.propose(step, observation, rng);
}

void PlotsAutoAgent::observe(std::size_t step, Action action, const Observation& next, bool matched) {
  // Before the search hears it: the strategy judges its pending suggestions
  // at the frontier the search still stands on.
  strategy_->heard(step, action, next, matched, step == search_.plan().size());
  search_.observe(step, action, next, matched);
}

namespace registrars {

void register_auto_agent(Registry& registry) {
  AgentEntry entry{
      "auto",
      "PLOTS-Auto: BPS following whichever source has been right most often in this run (sketch hypotheses, "
      "repeated subsequences, the alignment, the simulator's earlier answers)",
      [](const Parameters& parameters) {
        const std::uint64_t active = parameters.unsigned_integer("hypotheses");
        if (active == 0) throw InputError("parameter 'hypotheses' of agent 'auto' must be at least 1");
        const unsigned groups =
            PlotsAuto::parse_groups(parameters.string("sources"), "parameter 'sources' of agent 'auto'");
        return std::make_unique<PlotsAutoAgent>(static_cast<std::size_t>(active), groups);
      },
      {unsigned_parameter("hypotheses", SketchHypothesisTracker::kDefaultActiveHypotheses,
                          "active hypotheses N1 of the sketch source (also --hypotheses)"),
       string_parameter("sources", "all",
                        "sources to use: 'all' or sketch, alignment, repeats, memory separated by '.'")},
      /*needs=*/{}, /*table1_column=*/std::nullopt,
      // Not in the default benchmark: only the variant with the alignment
      // meets every target against the paper agents of its information
      // (docs/notebook.md, "PLOTS-Auto measured"); run it by name.
      /*benchmarked_by_default=*/false, AgentFamily::plan_search};
  // With every source it reads the alignment when the demo has one, so it
  // is the oracle's peer; `sources` without alignment (sketch) lowers that.
  entry.reads = DemonstrationUse::alignment;
  entry.reads_with = [](const Parameters& parameters) {
    const unsigned groups = PlotsAuto::parse_groups(parameters.string("sources"), "parameter 'sources' of agent 'auto'");
    if (groups & PlotsAuto::alignment_group) return DemonstrationUse::alignment;
    if (groups & PlotsAuto::sketch_group) return DemonstrationUse::sketch;
    return DemonstrationUse::observations;
  };
  registry.add(std::move(entry));
}

}  // namespace registrars
}  // namespace plots

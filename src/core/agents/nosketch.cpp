#include "plots/agents/nosketch.h"

#include <algorithm>
#include <cassert>
#include <limits>
#include <set>
#include <unordered_map>

#include "hash_mix.h"
#include "plots/agents/plan_repeats.h"
#include "plots/errors.h"
#include "plots/registry.h"

namespace plots {

namespace {

using detail::mix_hash;

// A hypothesised subtask: the plan stretch where it was first seen
// repeating stands for its action sequence (that stretch outlives the entry,
// since backtracking below it removes the entry).
struct Entry {
  std::uint32_t start = 0;
  std::uint32_t length = 0;
  std::uint32_t repeats = 0;
  std::uint32_t found_at = 0;
  std::uint64_t key = 0;
};

struct StepLog {
  std::size_t entries_before = 0;
  std::vector<std::uint32_t> repeated;  // entries whose count this step raised
};

// The consultation order: more repeats first, then longer, then found
// earlier (a lower index).
struct Rank {
  std::uint32_t repeats;
  std::uint32_t length;
  std::uint32_t index;
  bool operator<(const Rank& other) const {
    if (repeats != other.repeats) return repeats > other.repeats;
    if (length != other.length) return length > other.length;
    return index < other.index;
  }
};

}  // namespace

struct RepeatedSubsequences::State {
  PlanRepeatIndex plan;
  std::vector<Entry> entries;
  std::unordered_multimap<std::uint64_t, std::uint32_t> by_content;
  std::set<Rank> order;  // every entry, in consultation order, kept up to date as counts change
  std::vector<StepLog> logs;
  // The predictions met so far in consultation order at the current plan,
  // first occurrence of each action only, and where that walk stopped.
  // suggest() resumes the walk only as far as it needs an action that has
  // not failed.
  mutable std::uint64_t walk_epoch = 0;
  mutable std::vector<Action> distinct_actions;
  mutable std::set<Rank>::const_iterator walked;
  mutable std::size_t longest_match = 0;  // no prediction can align more actions than this
  std::uint64_t epoch = 1;

  Rank rank_of(std::uint32_t index) const { return Rank{entries[index].repeats, entries[index].length, index}; }

  void set_repeats(std::uint32_t index, std::uint32_t repeats) {
    order.erase(rank_of(index));
    entries[index].repeats = repeats;
    order.insert(rank_of(index));
  }

  // The action the entry predicts for step n: the one after the longest
  // non-empty proper beginning of it that the plan ends with. Without one
  // the subtask is not aligned with the plan's end and predicts nothing:
  // "it might start now" would hold for every subtask at every step, and
  // following it lets the most frequent single actions, which rank first by
  // count, dictate the order; that guesses worse than uniform (Island 115
  // episodes instead of 80).
  std::optional<Action> prediction(const Entry& entry, std::size_t longest) const {
    const std::size_t n = plan.size();
    for (std::size_t done = std::min<std::size_t>({entry.length - 1, n, longest}); done > 0; --done) {
      if (plan.same(entry.start, n - done, done)) return plan[entry.start + done];
    }
    return std::nullopt;
  }

  // A beginning of an entry that the plan ends with also occurs earlier (at
  // the entry's own span, which ends before n), so it is no longer than the
  // longest suffix that occurs earlier.
  std::size_t longest_alignable() const {
    return plan.size() < 2 ? 0 : plan.longest_suffix_ending_in(1, plan.size());
  }
};

RepeatedSubsequences::RepeatedSubsequences() : state_(std::make_unique<State>()) {}
RepeatedSubsequences::~RepeatedSubsequences() = default;
RepeatedSubsequences::RepeatedSubsequences(RepeatedSubsequences&&) noexcept = default;
RepeatedSubsequences& RepeatedSubsequences::operator=(RepeatedSubsequences&&) noexcept = default;

void RepeatedSubsequences::extend(Action action) {
  State& st = *state_;
  st.plan.push(action);
  ++st.epoch;
  const std::size_t n = st.plan.size();
  // The longest suffix that also occurs earlier without overlapping it;
  // every shorter suffix repeats too.
  const std::size_t longest = st.plan.longest_nonoverlapping_repeat();

  StepLog log;
  log.entries_before = st.entries.size();
  std::uint64_t hash = 0x4e53;
  for (std::size_t length = 1; length <= longest; ++length) {
    hash = mix_hash(hash, static_cast<std::uint64_t>(st.plan[n - length]));
    const std::uint64_t key = mix_hash(hash, length);
    bool known = false;
    auto range = st.by_content.equal_range(key);
    for (auto it = range.first; it != range.second; ++it) {
      const Entry& entry = st.entries[it->second];
      if (entry.length == length && st.plan.same(entry.start, n - length, length)) {
        st.set_repeats(it->second, entry.repeats + 1);
        log.repeated.push_back(it->second);
        known = true;
        break;
      }
    }
    if (!known) {
      // First seen repeating: the earlier occurrence and this one.
      const auto index = static_cast<std::uint32_t>(st.entries.size());
      st.entries.push_back(Entry{static_cast<std::uint32_t>(n - length), static_cast<std::uint32_t>(length), 2,
                                 static_cast<std::uint32_t>(n), key});
      st.by_content.emplace(key, index);
      st.order.insert(st.rank_of(index));
    }
  }
  st.logs.push_back(std::move(log));
}

void RepeatedSubsequences::backtrack() {
  State& st = *state_;
  if (st.plan.empty()) throw Error("repeated subsequences: backtrack past the empty plan");
  const StepLog& log = st.logs.back();
  for (std::uint32_t index : log.repeated) st.set_repeats(index, st.entries[index].repeats - 1);
  for (std::size_t index = st.entries.size(); index-- > log.entries_before;) {
    st.order.erase(st.rank_of(static_cast<std::uint32_t>(index)));
    auto range = st.by_content.equal_range(st.entries[index].key);
    for (auto it = range.first; it != range.second; ++it) {
      if (it->second == index) {
        st.by_content.erase(it);
        break;
      }
    }
  }
  st.entries.resize(log.entries_before);
  st.logs.pop_back();
  st.plan.pop();
  ++st.epoch;
}

const std::vector<Action>& RepeatedSubsequences::plan() const { return state_->plan.plan(); }

std::size_t RepeatedSubsequences::size() const { return state_->entries.size(); }

std::vector<RepeatedSubsequences::Subtask> RepeatedSubsequences::subtasks() const {
  const State& st = *state_;
  const std::size_t longest = st.longest_alignable();
  std::vector<Subtask> result;
  result.reserve(st.order.size());
  for (const Rank& rank : st.order) {
    const Entry& entry = st.entries[rank.index];
    Subtask subtask;
    for (std::uint32_t k = 0; k < entry.length; ++k) subtask.actions.push_back(st.plan[entry.start + k]);
    subtask.repeats = entry.repeats;
    subtask.found_at = entry.found_at;
    subtask.prediction = st.prediction(entry, longest);
    result.push_back(std::move(subtask));
  }
  return result;
}

std::optional<Action> RepeatedSubsequences::suggest(const std::vector<bool>& failed) const {
  const State& st = *state_;
  auto usable = [&](Action action) {
    const auto a = static_cast<std::size_t>(action);
    return a >= failed.size() || !failed[a];
  };
  if (st.walk_epoch != st.epoch) {
    st.walk_epoch = st.epoch;
    st.distinct_actions.clear();
    st.walked = st.order.begin();
    st.longest_match = st.longest_alignable();
    if (st.longest_match == 0) st.walked = st.order.end();  // nothing is aligned with the plan's end
  }
  for (Action action : st.distinct_actions) {
    if (usable(action)) return action;
  }
  for (; st.walked != st.order.end(); ++st.walked) {
    const Entry& entry = st.entries[st.walked->index];
    if (entry.length < 2) continue;  // no proper beginning to continue
    const std::optional<Action> action = st.prediction(entry, st.longest_match);
    if (!action || std::find(st.distinct_actions.begin(), st.distinct_actions.end(), *action) !=
                       st.distinct_actions.end()) {
      continue;
    }
    st.distinct_actions.push_back(*action);
    if (usable(*action)) {
      ++st.walked;
      return action;
    }
  }
  return std::nullopt;
}

void PlotsNoSketch::start(const Task&) {
  subsequences_ = RepeatedSubsequences();
  peak_ = 0;
}

std::optional<Action> PlotsNoSketch::suggest(const std::vector<Action>& plan, const std::vector<bool>& failed, Rng&) {
  assert(subsequences_.plan().size() == plan.size());
  (void)plan;
  return subsequences_.suggest(failed);
}

void PlotsNoSketch::on_extend(const std::vector<Action>& plan) {
  subsequences_.extend(plan.back());
  peak_ = std::max(peak_, subsequences_.size());
}

void PlotsNoSketch::on_backtrack(const std::vector<Action>& plan) {
  subsequences_.backtrack();
  assert(subsequences_.plan() == plan);
  (void)plan;
}

void PlotsNoSketch::add_stats(AgentStats& stats) const {
  stats["subtasks_hypothesised"] = static_cast<long long>(subsequences_.size());
  stats["subtasks_peak"] = static_cast<long long>(peak_);
}

namespace registrars {

void register_nosketch_agent(Registry& registry) {
  registry.add(AgentEntry{"nosketch",
                          "PLOTS-NoSketch: BPS guided by the plan's own repeated action sequences (no sketch needed)",
                          [](const Parameters&) {
                            return std::make_unique<PlanSearchAgent>(std::make_unique<PlotsNoSketch>());
                          },
                          /*parameters=*/{}, /*needs=*/{}, /*table1_column=*/2,
                          /*benchmarked_by_default=*/true, AgentFamily::plan_search});
}

}  // namespace registrars
}  // namespace plots

#include "plots/agents/nosketch.h"

#include <algorithm>
#include <cassert>
#include <limits>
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

}  // namespace

struct RepeatedSubsequences::State {
  PlanRepeatIndex plan;
  std::vector<Entry> entries;
  std::unordered_multimap<std::uint64_t, std::uint32_t> by_content;
  std::vector<StepLog> logs;
  // Consultation order and predictions, recomputed once per plan change.
  mutable bool order_valid = false;
  mutable std::vector<std::uint32_t> order;
  mutable std::vector<std::optional<Action>> predictions;  // by entry
  mutable std::vector<Action> distinct_actions; // predictions in order, first occurrence only

  void refresh() const {
    if (order_valid) return;
    order.resize(entries.size());
    for (std::uint32_t i = 0; i < entries.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [this](std::uint32_t a, std::uint32_t b) {
      const Entry& x = entries[a];
      const Entry& y = entries[b];
      if (x.repeats != y.repeats) return x.repeats > y.repeats;
      if (x.length != y.length) return x.length > y.length;
      return a < b;
    });
    const std::size_t n = plan.size();
    predictions.assign(entries.size(), std::nullopt);
    distinct_actions.clear();
    for (std::uint32_t index : order) {
      const Entry& entry = entries[index];
      // The longest proper beginning of the subtask that the plan ends with.
      // Without one the subtask is not aligned with the plan's end and
      // predicts nothing: "it might start now" would hold for every subtask
      // at every step, and following it lets the most frequent single
      // actions, which rank first by count, dictate the order; that guesses
      // worse than uniform (Island 115 episodes instead of 80).
      std::size_t done = std::min<std::size_t>(entry.length - 1, n);
      while (done > 0 && !plan.same(entry.start, n - done, done)) --done;
      if (done == 0) continue;
      const Action action = plan[entry.start + done];
      predictions[index] = action;
      if (std::find(distinct_actions.begin(), distinct_actions.end(), action) == distinct_actions.end()) {
        distinct_actions.push_back(action);
      }
    }
    order_valid = true;
  }
};

RepeatedSubsequences::RepeatedSubsequences() : state_(std::make_unique<State>()) {}
RepeatedSubsequences::~RepeatedSubsequences() = default;
RepeatedSubsequences::RepeatedSubsequences(RepeatedSubsequences&&) noexcept = default;
RepeatedSubsequences& RepeatedSubsequences::operator=(RepeatedSubsequences&&) noexcept = default;

void RepeatedSubsequences::extend(Action action) {
  State& st = *state_;
  st.plan.push(action);
  st.order_valid = false;
  const std::size_t n = st.plan.size();
  // The longest suffix that also occurs earlier, ending at x <= n - length
  // so the two occurrences do not overlap; every shorter suffix repeats too.
  std::size_t longest = 0;
  for (std::size_t x = 1; x < n; ++x) longest = std::max(longest, std::min(st.plan.common_suffix(x, n), n - x));

  StepLog log;
  log.entries_before = st.entries.size();
  std::uint64_t hash = 0x4e53;
  for (std::size_t length = 1; length <= longest; ++length) {
    hash = mix_hash(hash, static_cast<std::uint64_t>(st.plan[n - length]));
    const std::uint64_t key = mix_hash(hash, length);
    bool known = false;
    auto range = st.by_content.equal_range(key);
    for (auto it = range.first; it != range.second; ++it) {
      Entry& entry = st.entries[it->second];
      if (entry.length == length && st.plan.same(entry.start, n - length, length)) {
        ++entry.repeats;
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
    }
  }
  st.logs.push_back(std::move(log));
}

void RepeatedSubsequences::backtrack() {
  State& st = *state_;
  if (st.plan.empty()) throw Error("repeated subsequences: backtrack past the empty plan");
  const StepLog& log = st.logs.back();
  for (std::uint32_t index : log.repeated) --st.entries[index].repeats;
  for (std::size_t index = st.entries.size(); index-- > log.entries_before;) {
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
  st.order_valid = false;
}

const std::vector<Action>& RepeatedSubsequences::plan() const { return state_->plan.plan(); }

std::size_t RepeatedSubsequences::size() const { return state_->entries.size(); }

std::vector<RepeatedSubsequences::Subtask> RepeatedSubsequences::subtasks() const {
  const State& st = *state_;
  st.refresh();
  std::vector<Subtask> result;
  result.reserve(st.order.size());
  for (std::uint32_t index : st.order) {
    const Entry& entry = st.entries[index];
    Subtask subtask;
    for (std::uint32_t k = 0; k < entry.length; ++k) subtask.actions.push_back(st.plan[entry.start + k]);
    subtask.repeats = entry.repeats;
    subtask.found_at = entry.found_at;
    subtask.prediction = st.predictions[index];
    result.push_back(std::move(subtask));
  }
  return result;
}

std::optional<Action> RepeatedSubsequences::suggest(const std::vector<bool>& failed) const {
  const State& st = *state_;
  st.refresh();
  for (Action action : st.distinct_actions) {
    const auto a = static_cast<std::size_t>(action);
    if (a < failed.size() && failed[a]) continue;
    return action;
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
                          [](const AgentConfig&) {
                            return std::make_unique<PlanSearchAgent>(std::make_unique<PlotsNoSketch>());
                          }});
}

}  // namespace registrars
}  // namespace plots

#include "plots/agents/nosketch.h"

#include <algorithm>
#include <cassert>
#include <limits>

#include "hash_mix.h"
#include "plots/internal/plan_repeats.h"
#include "plots/errors.h"
#include "plots/registry.h"

namespace plots {

namespace {

using detail::mix_hash;

// A hypothesised subtask: the plan stretch where it was first seen
// repeating stands for its action sequence (that stretch outlives the entry,
// since backtracking below it removes the entry).
constexpr std::uint32_t kNoEntry = 0xffffffffu;

struct Entry {
  std::uint32_t start = 0;
  std::uint32_t length = 0;
  std::uint32_t repeats = 0;
  std::uint32_t found_at = 0;
  std::uint64_t key = 0;
  std::uint32_t next_same_key = kNoEntry;  // the entry before it with the same key
};

// What one extension did: the entries it added are those from
// entries_before on, and the ones whose count it raised are
// repeated_log[repeated_before..] (one flat log for all steps, so a step
// allocates nothing).
struct StepLog {
  std::size_t entries_before = 0;
  std::size_t repeated_before = 0;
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

// Entries by content key: an open-addressing table (linear probing, at most
// half full) from a key to the newest entry with it; older ones chain
// through Entry::next_same_key. Entries are added and removed newest first
// (extend, backtrack), so the one removed is always its chain's head.
class EntriesByKey {
 public:
  EntriesByKey() : slots_(16) {}

  // Starts loading the slot `key` is looked up in.
  void prefetch(std::uint64_t key) const { __builtin_prefetch(&slots_[home(key)]); }

  std::uint32_t head(std::uint64_t key) const {
    for (std::size_t i = home(key);; i = (i + 1) & mask()) {
      if (slots_[i].entry == kNoEntry) return kNoEntry;
      if (slots_[i].key == key) return slots_[i].entry;
    }
  }

  // Makes `entry` the head for `key`; returns the previous head (kNoEntry if none).
  std::uint32_t push(std::uint64_t key, std::uint32_t entry) {
    if (2 * (used_ + 1) > slots_.size()) grow();
    std::size_t i = home(key);
    for (; slots_[i].entry != kNoEntry; i = (i + 1) & mask()) {
      if (slots_[i].key == key) {
        const std::uint32_t previous = slots_[i].entry;
        slots_[i].entry = entry;
        return previous;
      }
    }
    slots_[i] = Slot{key, entry};
    ++used_;
    return kNoEntry;
  }

  // The head for `key` is removed and `previous` (kNoEntry: none) takes its place.
  void pop(std::uint64_t key, std::uint32_t previous) {
    std::size_t i = home(key);
    while (slots_[i].key != key || slots_[i].entry == kNoEntry) i = (i + 1) & mask();
    if (previous != kNoEntry) {
      slots_[i].entry = previous;
      return;
    }
    // Backward-shift deletion: later slots of the probe run move up, so no
    // lookup meets a hole before its key.
    --used_;
    for (std::size_t j = (i + 1) & mask();; j = (j + 1) & mask()) {
      if (slots_[j].entry == kNoEntry) break;
      const std::size_t wanted = home(slots_[j].key);
      // Slot j may move to i only if its home is not cyclically in (i, j].
      const bool stays = i <= j ? (wanted > i && wanted <= j) : (wanted > i || wanted <= j);
      if (stays) continue;
      slots_[i] = slots_[j];
      i = j;
    }
    slots_[i].entry = kNoEntry;
  }

  void clear() {
    slots_.assign(16, Slot{});
    used_ = 0;
  }

 private:
  struct Slot {
    std::uint64_t key = 0;
    std::uint32_t entry = kNoEntry;
  };
  std::size_t mask() const { return slots_.size() - 1; }
  std::size_t home(std::uint64_t key) const { return static_cast<std::size_t>(key) & mask(); }  // keys are mixed
  void grow() {
    std::vector<Slot> old(slots_.size() * 2);
    old.swap(slots_);
    for (const Slot& slot : old) {
      if (slot.entry == kNoEntry) continue;
      std::size_t i = home(slot.key);
      while (slots_[i].entry != kNoEntry) i = (i + 1) & mask();
      slots_[i] = slot;
    }
  }

  std::vector<Slot> slots_;
  std::size_t used_ = 0;
};

// The entries in consultation order: a sorted sequence of Ranks cut into
// blocks of at most 2 * kBlock, found by binary search over the blocks'
// last elements. An insertion or removal moves at most a block's elements
// and touches a few cache lines, where a balanced tree chases a pointer a
// level (the order changes several times a step).
class RankOrder {
 public:
  struct Cursor {
    std::size_t block = 0;
    std::size_t offset = 0;
  };

  void insert(const Rank& rank) {
    if (blocks_.empty()) {
      blocks_.emplace_back(1, rank);
      lasts_.push_back(rank);
      return;
    }
    const std::size_t b = std::min(block_of(rank), blocks_.size() - 1);
    std::vector<Rank>& block = blocks_[b];
    block.insert(std::upper_bound(block.begin(), block.end(), rank), rank);
    lasts_[b] = block.back();
    if (block.size() > 2 * kBlock) {
      std::vector<Rank> upper(block.begin() + static_cast<std::ptrdiff_t>(kBlock), block.end());
      block.resize(kBlock);
      lasts_[b] = block.back();
      lasts_.insert(lasts_.begin() + static_cast<std::ptrdiff_t>(b + 1), upper.back());
      blocks_.insert(blocks_.begin() + static_cast<std::ptrdiff_t>(b + 1), std::move(upper));
    }
    ++size_;
  }

  // Requires `rank` to be in the order.
  void erase(const Rank& rank) {
    const std::size_t b = block_of(rank);
    assert(b < blocks_.size());
    std::vector<Rank>& block = blocks_[b];
    auto it = std::lower_bound(block.begin(), block.end(), rank);
    assert(it != block.end() && !(rank < *it));
    block.erase(it);
    if (block.empty()) {
      blocks_.erase(blocks_.begin() + static_cast<std::ptrdiff_t>(b));
      lasts_.erase(lasts_.begin() + static_cast<std::ptrdiff_t>(b));
    } else {
      lasts_[b] = block.back();
    }
    --size_;
  }

  std::size_t size() const { return size_; }
  Cursor begin() const { return Cursor{}; }
  bool at_end(const Cursor& cursor) const { return cursor.block >= blocks_.size(); }
  const Rank& at(const Cursor& cursor) const { return blocks_[cursor.block][cursor.offset]; }
  void advance(Cursor& cursor) const {
    if (++cursor.offset == blocks_[cursor.block].size()) {
      ++cursor.block;
      cursor.offset = 0;
    }
  }
  Cursor end() const { return Cursor{blocks_.size(), 0}; }

  template <class Visit>
  void for_each(Visit visit) const {
    for (const std::vector<Rank>& block : blocks_) {
      for (const Rank& rank : block) visit(rank);
    }
  }

  void clear() {
    blocks_.clear();
    lasts_.clear();
    size_ = 0;
  }

 private:
  static constexpr std::size_t kBlock = 64;
  // The first block whose last element is not before `rank`.
  std::size_t block_of(const Rank& rank) const {
    return static_cast<std::size_t>(std::lower_bound(lasts_.begin(), lasts_.end(), rank) - lasts_.begin());
  }

  std::vector<std::vector<Rank>> blocks_;
  std::vector<Rank> lasts_;
  std::size_t size_ = 0;
};

}  // namespace

struct RepeatedSubsequences::State {
  // NoSketch only compares stretches of the plan; the questions about its
  // end go to `suffixes`.
  PlanRepeatIndex plan{PlanRepeatIndex::Lookups::comparisons_only};
  RepeatedSuffixes suffixes;
  std::vector<Entry> entries;
  EntriesByKey by_content;
  RankOrder order;  // every entry, in consultation order, kept up to date as counts change
  std::vector<StepLog> logs;
  std::vector<std::uint32_t> repeated_log;
  std::vector<std::uint64_t> scratch_keys;   // for extend()
  std::vector<std::uint32_t> scratch_heads;  // for extend()
  // The predictions met so far in consultation order at the current plan,
  // first occurrence of each action only, and where that walk stopped.
  // suggest() resumes the walk only as far as it needs an action that has
  // not failed.
  mutable std::uint64_t walk_epoch = 0;
  mutable std::vector<Action> distinct_actions;
  mutable RankOrder::Cursor walked;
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
    return plan.size() < 2 ? 0 : suffixes.longest_repeated_suffix();
  }
};

RepeatedSubsequences::RepeatedSubsequences() : state_(std::make_unique<State>()) {}
RepeatedSubsequences::~RepeatedSubsequences() = default;
RepeatedSubsequences::RepeatedSubsequences(RepeatedSubsequences&&) noexcept = default;
RepeatedSubsequences& RepeatedSubsequences::operator=(RepeatedSubsequences&&) noexcept = default;

void RepeatedSubsequences::extend(Action action) {
  State& st = *state_;
  st.plan.push(action);
  st.suffixes.push(action);
  ++st.epoch;
  const std::size_t n = st.plan.size();
  // The longest suffix that also occurs earlier without overlapping it;
  // every shorter suffix repeats too.
  const std::size_t longest = st.suffixes.longest_nonoverlapping_repeat();

  StepLog log;
  log.entries_before = st.entries.size();
  log.repeated_before = st.repeated_log.size();
  // If the l-suffix is not an entry, no longer suffix is: an entry's every
  // suffix repeated when it did and was entered then (or before), and
  // backtracking removes it no earlier than the entry. So after the first
  // new length the rest are new without looking them up.
  bool known_so_far = true;
  // The lookups are independent cache misses in tables too large for the
  // cache: the keys first, then the heads, then the entries, each pass
  // prefetching for the next, so the misses overlap instead of queueing.
  std::vector<std::uint64_t>& keys = st.scratch_keys;
  std::vector<std::uint32_t>& heads = st.scratch_heads;
  keys.resize(longest + 1);
  heads.assign(longest + 1, kNoEntry);
  std::uint64_t hash = 0x4e53;
  for (std::size_t length = 1; length <= longest; ++length) {
    hash = mix_hash(hash, static_cast<std::uint64_t>(st.plan[n - length]));
    keys[length] = mix_hash(hash, length);
    st.by_content.prefetch(keys[length]);
  }
  for (std::size_t length = 1; length <= longest; ++length) {
    heads[length] = st.by_content.head(keys[length]);
    if (heads[length] == kNoEntry) break;  // neither this suffix nor a longer one is an entry
    __builtin_prefetch(&st.entries[heads[length]]);
  }
  for (std::size_t length = 1; length <= longest; ++length) {
    const std::uint64_t key = keys[length];
    bool known = false;
    for (std::uint32_t index = known_so_far ? heads[length] : kNoEntry; index != kNoEntry;
         index = st.entries[index].next_same_key) {
      const Entry& entry = st.entries[index];
      if (entry.length == length && st.plan.same(entry.start, n - length, length)) {
        st.set_repeats(index, entry.repeats + 1);
        st.repeated_log.push_back(index);
        known = true;
        break;
      }
    }
    if (!known) {
      known_so_far = false;
      // First seen repeating: the earlier occurrence and this one.
      const auto index = static_cast<std::uint32_t>(st.entries.size());
      st.entries.push_back(Entry{static_cast<std::uint32_t>(n - length), static_cast<std::uint32_t>(length), 2,
                                 static_cast<std::uint32_t>(n), key, st.by_content.push(key, index)});
      st.order.insert(st.rank_of(index));
    }
  }
  st.logs.push_back(log);
}

void RepeatedSubsequences::backtrack() {
  State& st = *state_;
  if (st.plan.empty()) throw Error("repeated subsequences: backtrack past the empty plan");
  const StepLog& log = st.logs.back();
  for (std::size_t i = log.repeated_before; i < st.repeated_log.size(); ++i) {
    const std::uint32_t index = st.repeated_log[i];
    st.set_repeats(index, st.entries[index].repeats - 1);
  }
  st.repeated_log.resize(log.repeated_before);
  for (std::size_t index = st.entries.size(); index-- > log.entries_before;) {
    st.order.erase(st.rank_of(static_cast<std::uint32_t>(index)));
    st.by_content.pop(st.entries[index].key, st.entries[index].next_same_key);
  }
  st.entries.resize(log.entries_before);
  st.logs.pop_back();
  st.plan.pop();
  st.suffixes.pop();
  ++st.epoch;
}

const std::vector<Action>& RepeatedSubsequences::plan() const { return state_->plan.plan(); }

std::size_t RepeatedSubsequences::size() const { return state_->entries.size(); }

std::vector<RepeatedSubsequences::Subtask> RepeatedSubsequences::subtasks() const {
  const State& st = *state_;
  const std::size_t longest = st.longest_alignable();
  std::vector<Subtask> result;
  result.reserve(st.order.size());
  st.order.for_each([&](const Rank& rank) {
    const Entry& entry = st.entries[rank.index];
    Subtask subtask;
    for (std::uint32_t k = 0; k < entry.length; ++k) subtask.actions.push_back(st.plan[entry.start + k]);
    subtask.repeats = entry.repeats;
    subtask.found_at = entry.found_at;
    subtask.prediction = st.prediction(entry, longest);
    result.push_back(std::move(subtask));
  });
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
  for (; !st.order.at_end(st.walked); st.order.advance(st.walked)) {
    const Entry& entry = st.entries[st.order.at(st.walked).index];
    if (entry.length < 2) continue;  // no proper beginning to continue
    const std::optional<Action> action = st.prediction(entry, st.longest_match);
    if (!action || std::find(st.distinct_actions.begin(), st.distinct_actions.end(), *action) !=
                       st.distinct_actions.end()) {
      continue;
    }
    st.distinct_actions.push_back(*action);
    if (usable(*action)) {
      st.order.advance(st.walked);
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

#include "plots/agents/nosketch.h"

#include <algorithm>
#include <cassert>
#include <limits>

#include "plots/internal/plan_repeats.h"
#include "plots/errors.h"
#include "plots/registry.h"

namespace plots {

namespace {

// A hypothesised subtask: the plan stretch where it was first seen
// repeating stands for its action sequence (that stretch outlives the entry,
// since backtracking below it removes the entry).
constexpr std::uint32_t kNoEntry = 0xffffffffu;

struct Entry {
  std::uint32_t start = 0;
  std::uint32_t length = 0;
  std::uint32_t repeats = 0;
  std::uint32_t found_at = 0;
  // The entry of its sequence less the last action (kNoEntry for a single
  // action), whose child it is under that action.
  std::uint32_t parent = kNoEntry;
};

// What one extension did: the entries it added are those from
// entries_before on, and the ones whose count it raised are
// repeated_log[repeated_before..] (one flat log for all steps, so a step
// allocates nothing).
struct StepLog {
  std::size_t entries_before = 0;
  std::size_t repeated_before = 0;
};

// Entries with one repeat count, in no order: their indices, some stale.
struct CountBucket {
  std::vector<std::uint32_t> items;
  std::size_t live = 0;
};

// The most extensions that pass between two rises of the ordered part's
// floor, and the fewest repeats read when no walk has read any.
constexpr std::size_t kRaiseEveryMost = 256;
constexpr std::uint32_t kNothingRead = std::numeric_limits<std::uint32_t>::max();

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

// The entry of every sequence "entry + action": each entry (and the empty
// sequence) lists its children, newest first, each under its last action.
// Every prefix of an entry is an entry entered no later (it repeated when
// the entry did), so the entries of the plan's suffixes after an extension
// by `a` are the children under `a` of the previous plan's: found by
// following links from entries the previous extension touched, with no
// hashing and no comparison of plan stretches. An entry has few children
// (on a periodic plan mostly one), so lists beat a row of a slot per
// action, which on CPR's 23 actions was most of the memory a run touched.
class ChildLinks {
 public:
  static constexpr std::uint32_t kRoot = kNoEntry;  // the empty sequence

  std::uint32_t child(std::uint32_t entry, Action action) const {
    const std::size_t row = row_of(entry);
    std::uint32_t c = row < first_child_.size() ? first_child_[row] : kNoEntry;
    while (c != kNoEntry && nodes_[c].action != action) c = nodes_[c].next_sibling;
    return c;
  }
  // `child` is a new entry, numbered after every entry added before.
  void add(std::uint32_t entry, Action action, std::uint32_t child) {
    const std::size_t row = row_of(entry);
    if (first_child_.size() <= row) first_child_.resize(row + 1, kNoEntry);
    if (nodes_.size() <= child) nodes_.resize(static_cast<std::size_t>(child) + 1);
    nodes_[child] = Node{action, first_child_[row]};
    first_child_[row] = child;
  }
  // Removes `child`, the newest entry still listed: entries go in the
  // reverse of the order they came, so it heads its parent's list.
  void remove_newest(std::uint32_t entry, std::uint32_t child) {
    const std::size_t row = row_of(entry);
    assert(row < first_child_.size() && first_child_[row] == child);
    first_child_[row] = nodes_[child].next_sibling;
  }
  // Starts loading the list head of `entry`, which the next extension reads.
  void prefetch(std::uint32_t entry) const {
    const std::size_t row = row_of(entry);
    if (row < first_child_.size()) __builtin_prefetch(&first_child_[row]);
  }
 private:
  struct Node {
    Action action;
    std::uint32_t next_sibling;
  };
  static std::size_t row_of(std::uint32_t entry) {
    return entry == kRoot ? 0 : static_cast<std::size_t>(entry) + 1;
  }

  std::vector<std::uint32_t> first_child_;  // by row: 0 the empty sequence, e + 1 entry e
  std::vector<Node> nodes_;                 // by entry
};

// The entries in consultation order: a sorted sequence of Ranks cut into
// blocks of at most 2 * kBlock, found by binary search over the blocks'
// last elements. An insertion or removal moves at most a block's elements
// and touches a few cache lines, where a balanced tree chases a pointer a
// level (the order changes several times a step). Ranks are kept as
// integers in the same order (key_of), so that every search is free of
// branches: its comparisons are coin flips a branch predictor gets wrong
// half the time, and there are several searches an extension.
class RankOrder {
 public:
  struct Cursor {
    std::size_t block = 0;
    std::size_t offset = 0;
  };

  void insert(const Rank& rank) {
    const Key key = key_of(rank);
    if (blocks_.empty()) {
      blocks_.emplace_back(1, key);
      lasts_.push_back(key);
      ++size_;
      return;
    }
    const std::size_t b = std::min(block_of(key), blocks_.size() - 1);
    std::vector<Key>& block = blocks_[b];
    block.insert(block.begin() + (lower_bound(block.data(), block.size(), key) - block.data()), key);
    lasts_[b] = block.back();
    if (block.size() > 2 * kBlock) {
      std::vector<Key> upper(block.begin() + static_cast<std::ptrdiff_t>(kBlock), block.end());
      block.resize(kBlock);
      lasts_[b] = block.back();
      lasts_.insert(lasts_.begin() + static_cast<std::ptrdiff_t>(b + 1), upper.back());
      blocks_.insert(blocks_.begin() + static_cast<std::ptrdiff_t>(b + 1), std::move(upper));
    }
    ++size_;
  }

  // Requires `rank` to be in the order.
  void erase(const Rank& rank) {
    const Key key = key_of(rank);
    const std::size_t b = block_of(key);
    assert(b < blocks_.size());
    std::vector<Key>& block = blocks_[b];
    const auto at = block.begin() + (lower_bound(block.data(), block.size(), key) - block.data());
    assert(at != block.end() && *at == key);
    block.erase(at);
    if (block.empty()) {
      blocks_.erase(blocks_.begin() + static_cast<std::ptrdiff_t>(b));
      lasts_.erase(lasts_.begin() + static_cast<std::ptrdiff_t>(b));
    } else {
      lasts_[b] = block.back();
    }
    --size_;
  }

  // Replaces `from` (in the order) by `to`. A count that changes by one
  // often keeps its entry in the same block: then the elements between the
  // two places shift by one, in one pass, and no block is searched twice.
  void replace(const Rank& from, const Rank& to) {
    const Key old_key = key_of(from);
    const Key new_key = key_of(to);
    const std::size_t b = block_of(old_key);
    assert(b < blocks_.size());
    std::vector<Key>& block = blocks_[b];
    Key* const begin = block.data();
    Key* const end = begin + block.size();
    Key* const at = lower_bound(begin, block.size(), old_key);
    assert(at != end && *at == old_key);
    if (new_key < old_key) {
      if (b == 0 || !(new_key < *begin)) {
        Key* const place = lower_bound(begin, static_cast<std::size_t>(at - begin), new_key);
        std::move_backward(place, at, at + 1);
        *place = new_key;
        lasts_[b] = block.back();
        return;
      }
    } else if (at + 1 != end && new_key < end[-1]) {
      Key* const place = lower_bound(at + 1, static_cast<std::size_t>(end - at - 1), new_key);
      std::move(at + 1, place, at);
      place[-1] = new_key;
      return;
    }
    erase(from);
    insert(to);
  }

  // Adds `rank`, which must come after every rank in the order.
  void append(const Rank& rank) {
    const Key key = key_of(rank);
    assert(blocks_.empty() || lasts_.back() < key);
    if (blocks_.empty() || blocks_.back().size() >= 2 * kBlock) {
      blocks_.emplace_back();
      blocks_.back().reserve(2 * kBlock);
      lasts_.push_back(key);
    }
    blocks_.back().push_back(key);
    lasts_.back() = key;
    ++size_;
  }
  // The last rank; requires a non-empty order.
  Rank back() const { return rank_of(lasts_.back()); }
  void pop_back() {
    blocks_.back().pop_back();
    if (blocks_.back().empty()) {
      blocks_.pop_back();
      lasts_.pop_back();
    } else {
      lasts_.back() = blocks_.back().back();
    }
    --size_;
  }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  Cursor begin() const { return Cursor{}; }
  // Where a rank appended now will be; valid across appends only.
  Cursor past_last() const {
    return blocks_.empty() ? Cursor{} : Cursor{blocks_.size() - 1, blocks_.back().size()};
  }
  // A cursor from past_last() once appends may have started a new block.
  void settle(Cursor& cursor) const {
    if (cursor.block < blocks_.size() && cursor.offset == blocks_[cursor.block].size()) {
      ++cursor.block;
      cursor.offset = 0;
    }
  }
  bool at_end(const Cursor& cursor) const { return cursor.block >= blocks_.size(); }
  Rank at(const Cursor& cursor) const { return rank_of(blocks_[cursor.block][cursor.offset]); }
  void advance(Cursor& cursor) const {
    if (++cursor.offset == blocks_[cursor.block].size()) {
      ++cursor.block;
      cursor.offset = 0;
    }
  }
  Cursor end() const { return Cursor{blocks_.size(), 0}; }

  template <class Visit>
  void for_each(Visit visit) const {
    for (const std::vector<Key>& block : blocks_) {
      for (Key key : block) visit(rank_of(key));
    }
  }

 private:
  static constexpr std::size_t kBlock = 64;
  __extension__ typedef unsigned __int128 Key;  // GCC and Clang; -Wpedantic knows it only as an extension

  // More repeats, then longer, then a lower index first: ascending keys.
  static Key key_of(const Rank& rank) {
    return (static_cast<Key>(~rank.repeats) << 64) | (static_cast<std::uint64_t>(~rank.length) << 32) | rank.index;
  }
  static Rank rank_of(Key key) {
    return Rank{~static_cast<std::uint32_t>(key >> 64), ~static_cast<std::uint32_t>(key >> 32),
                static_cast<std::uint32_t>(key)};
  }

  // The first of the `count` keys from `first` that is not below `key`
  // (first + count if none), without branching on the comparisons.
  static Key* lower_bound(Key* first, std::size_t count, Key key) {
    if (count == 0) return first;
    while (count > 1) {
      const std::size_t half = count / 2;
      first += static_cast<std::size_t>(first[half - 1] < key) * half;
      count -= half;
    }
    return first + (*first < key ? 1 : 0);
  }
  // The first block whose last element is not below `key`.
  std::size_t block_of(Key key) {
    return static_cast<std::size_t>(lower_bound(lasts_.data(), lasts_.size(), key) - lasts_.data());
  }

  std::vector<std::vector<Key>> blocks_;
  std::vector<Key> lasts_;  // of every block
  std::size_t size_ = 0;
};

}  // namespace

struct RepeatedSubsequences::State {
  // NoSketch only compares stretches of the plan; the questions about its
  // end go to `suffixes`.
  PlanRepeatIndex plan{PlanRepeatIndex::Lookups::comparisons_only};
  RepeatedSuffixes suffixes;
  std::vector<Entry> entries;
  ChildLinks children;
  // The consultation order is read from the top, and only as far as a
  // suggestion needs; most of each extension's count changes are to long,
  // rare sequences far below that. So only entries with at least
  // `ordered_from` repeats are kept in order; the others wait in a bucket
  // per count, unordered, where a change of count is an append. A walk that
  // reaches the end of the ordered entries orders the next bucket down
  // (lowering ordered_from); every raise_every extensions ordered_from
  // rises to the fewest repeats a walk has read since, returning the
  // entries below it to their buckets. The order read is the same. A rise
  // pays when walks then stay above it (CPR: most walks read the top two
  // entries, one in about forty reads them all), and costs a sort of the
  // buckets when a walk soon goes below it again, so raise_every shrinks
  // by a quarter after a rise that held and doubles after one that did not
  // (slower down than up: halving measured slower on the long sketched
  // chains).
  RankOrder order;
  std::uint32_t ordered_from = 2;  // every entry has at least 2 repeats
  std::vector<CountBucket> buckets;  // by repeat count, below ordered_from
  std::uint32_t fewest_read = kNothingRead;  // repeats, since ordered_from last rose
  std::size_t raise_every = 1;
  std::size_t extensions_to_raise = 1;
  std::uint32_t raised_to = 2;  // ordered_from as the last rise left it
  mutable std::vector<std::uint64_t> bucket_keys;  // scratch for for_each_in_bucket()
  std::vector<StepLog> logs;
  std::vector<std::uint32_t> repeated_log;
  // The entries of the plan's suffixes, by length (index 0 unused), as the
  // last extension or backtrack left them; scratch_suffixes for extend().
  std::vector<std::uint32_t> suffix_entries{kNoEntry};
  std::vector<std::uint32_t> scratch_suffixes;
  // The predictions met so far in consultation order at the current plan,
  // first occurrence of each action only, and where that walk stopped.
  // suggest() resumes the walk only as far as it needs an action that has
  // not failed.
  mutable std::uint64_t walk_epoch = 0;
  mutable std::vector<Action> distinct_actions;
  mutable RankOrder::Cursor walked;
  mutable std::size_t longest_match = 0;  // no prediction can align more actions than this
  std::uint64_t epoch = 1;

  // suffix_entries as the last extension left them: the entries it found
  // (its stretch of repeated_log, shortest first), then those it added.
  void load_suffix_entries() {
    suffix_entries.assign(1, kNoEntry);
    if (logs.empty()) return;
    const StepLog& log = logs.back();
    suffix_entries.insert(suffix_entries.end(), repeated_log.begin() + static_cast<std::ptrdiff_t>(log.repeated_before),
                          repeated_log.end());
    for (std::size_t index = log.entries_before; index < entries.size(); ++index) {
      suffix_entries.push_back(static_cast<std::uint32_t>(index));
    }
  }

  Rank rank_of(std::uint32_t index) const { return Rank{entries[index].repeats, entries[index].length, index}; }

  void set_repeats(std::uint32_t index, std::uint32_t repeats) {
    if (entries[index].repeats >= ordered_from && repeats >= ordered_from) {
      const Rank before = rank_of(index);
      entries[index].repeats = repeats;
      order.replace(before, rank_of(index));
      return;
    }
    unplace(index);
    entries[index].repeats = repeats;
    place(index);
  }

  // Puts the entry, at its count, into the order or its bucket.
  void place(std::uint32_t index) {
    const std::uint32_t repeats = entries[index].repeats;
    if (repeats >= ordered_from) {
      order.insert(rank_of(index));
      return;
    }
    CountBucket& bucket = buckets[repeats];
    bucket.items.push_back(index);
    ++bucket.live;
    if (bucket.items.size() > 2 * bucket.live + 64) bucket.items = live_items(repeats);
  }
  // Takes the entry, at its count, out of the order or its bucket (where
  // its item goes stale: no longer counted live, dropped when the bucket
  // is next filtered).
  void unplace(std::uint32_t index) {
    const std::uint32_t repeats = entries[index].repeats;
    if (repeats >= ordered_from) {
      order.erase(rank_of(index));
    } else {
      --buckets[repeats].live;
    }
  }

  // The entries with `repeats` repeats (below ordered_from), each once, by
  // index. An item of a bucket is stale if its entry has since changed
  // count or been removed; an entry can have left and come back, so an
  // index can be there more than once.
  std::vector<std::uint32_t> live_items(std::uint32_t repeats) const {
    std::vector<std::uint32_t> items;
    items.reserve(buckets[repeats].live);
    for (std::uint32_t index : buckets[repeats].items) {
      if (index < entries.size() && entries[index].repeats == repeats) items.push_back(index);
    }
    std::sort(items.begin(), items.end());
    items.erase(std::unique(items.begin(), items.end()), items.end());
    assert(items.size() == buckets[repeats].live);
    return items;
  }
  // The live entries of a bucket in consultation order: within a count,
  // longer first, then a lower index. One sort of integer keys in that
  // order; an index there twice has the same key, so duplicates are
  // adjacent.
  template <class Visit>
  void for_each_in_bucket(std::uint32_t repeats, Visit visit) const {
    std::vector<std::uint64_t>& keys = bucket_keys;
    keys.clear();
    for (std::uint32_t index : buckets[repeats].items) {
      if (index < entries.size() && entries[index].repeats == repeats) {
        keys.push_back((static_cast<std::uint64_t>(~entries[index].length) << 32) | index);
      }
    }
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    assert(keys.size() == buckets[repeats].live);
    for (std::uint64_t key : keys) {
      visit(Rank{repeats, ~static_cast<std::uint32_t>(key >> 32), static_cast<std::uint32_t>(key)});
    }
  }

  // Orders the fullest-count bucket that has entries, moving ordered_from
  // down to its count; false if every entry is ordered.
  bool order_next_bucket() {
    std::uint32_t repeats = ordered_from;
    while (repeats > 2 && buckets[repeats - 1].live == 0) --repeats;
    if (repeats == 2) return false;
    --repeats;
    for_each_in_bucket(repeats, [this](const Rank& rank) { order.append(rank); });
    buckets.resize(repeats);  // the buckets above held only stale items
    ordered_from = repeats;
    return true;
  }
  // Returns the ordered entries with fewer than `repeats` repeats to their
  // buckets (they are the last in the order).
  void raise_ordered_from(std::uint32_t repeats) {
    if (repeats <= ordered_from) return;
    buckets.resize(repeats);
    while (!order.empty() && order.back().repeats < repeats) {
      const Rank last = order.back();
      order.pop_back();
      buckets[last.repeats].items.push_back(last.index);
      ++buckets[last.repeats].live;
    }
    ordered_from = repeats;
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
    const std::vector<Action>& actions = plan.plan();
    const Action last = actions[n - 1];
    const Action first = actions[entry.start];
    // The end actions are compared here first, so that most lengths are
    // ruled out without a call.
    for (std::size_t done = std::min<std::size_t>({entry.length - 1, n, longest}); done > 0; --done) {
      if (actions[entry.start + done - 1] != last || actions[n - done] != first) continue;
      if (plan.same(entry.start, n - done, done)) return actions[entry.start + done];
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
  // The l-suffix is the (l-1)-suffix of the plan before this action,
  // followed by it: its entry, if any, is that one's child. The previous
  // plan's (l-1)-suffix repeated without overlap if the l-suffix does, so
  // it has an entry. If the l-suffix is not an entry no longer suffix is
  // (an entry's every suffix repeated when it did and was entered then or
  // before, and backtracking removes it no earlier than the entry), so after
  // the first new length the rest are new without looking them up. The
  // children first, prefetching the entries, so their misses overlap.
  const std::vector<std::uint32_t>& previous = st.suffix_entries;
  assert(longest <= previous.size());
  std::vector<std::uint32_t>& found = st.scratch_suffixes;
  found.assign(longest + 1, kNoEntry);
  std::size_t known = 0;
  for (std::size_t length = 1; length <= longest; ++length) {
    const std::uint32_t parent = length == 1 ? ChildLinks::kRoot : previous[length - 1];
    const std::uint32_t index = st.children.child(parent, action);
    if (index == kNoEntry) break;
    found[length] = index;
    known = length;
    __builtin_prefetch(&st.entries[index]);
  }
  for (std::size_t length = 1; length <= known; ++length) {
    st.set_repeats(found[length], st.entries[found[length]].repeats + 1);
    st.repeated_log.push_back(found[length]);
  }
  for (std::size_t length = known + 1; length <= longest; ++length) {
    // First seen repeating: the earlier occurrence and this one.
    const auto index = static_cast<std::uint32_t>(st.entries.size());
    const std::uint32_t parent = length == 1 ? ChildLinks::kRoot : previous[length - 1];
    st.entries.push_back(Entry{static_cast<std::uint32_t>(n - length), static_cast<std::uint32_t>(length), 2,
                               static_cast<std::uint32_t>(n), parent});
    assert(st.children.child(parent, action) == kNoEntry);
    st.children.add(parent, action, index);
    st.place(index);
    found[length] = index;
  }
  // The next extension reads these entries' lists of children.
  for (std::size_t length = 1; length <= longest; ++length) st.children.prefetch(found[length]);
  st.suffix_entries.swap(found);
  st.logs.push_back(log);
  if (--st.extensions_to_raise == 0) {
    if (st.fewest_read != kNothingRead) {
      st.raise_every = st.fewest_read < st.raised_to ? std::min(2 * st.raise_every, kRaiseEveryMost)
                                                     : std::max<std::size_t>(st.raise_every * 3 / 4, 1);
      st.raise_ordered_from(st.fewest_read);
      st.raised_to = st.ordered_from;
    }
    st.extensions_to_raise = st.raise_every;
    st.fewest_read = kNothingRead;
  }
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
    st.unplace(static_cast<std::uint32_t>(index));
    st.children.remove_newest(st.entries[index].parent, static_cast<std::uint32_t>(index));
  }
  st.entries.resize(log.entries_before);
  st.logs.pop_back();
  st.plan.pop();
  st.suffixes.pop();
  st.load_suffix_entries();
  ++st.epoch;
}

const std::vector<Action>& RepeatedSubsequences::plan() const { return state_->plan.plan(); }

std::size_t RepeatedSubsequences::size() const { return state_->entries.size(); }

std::vector<RepeatedSubsequences::Subtask> RepeatedSubsequences::subtasks() const {
  const State& st = *state_;
  const std::size_t longest = st.longest_alignable();
  std::vector<Subtask> result;
  result.reserve(st.entries.size());
  auto add = [&](const Rank& rank) {
    const Entry& entry = st.entries[rank.index];
    Subtask subtask;
    for (std::uint32_t k = 0; k < entry.length; ++k) subtask.actions.push_back(st.plan[entry.start + k]);
    subtask.repeats = entry.repeats;
    subtask.found_at = entry.found_at;
    subtask.prediction = st.prediction(entry, longest);
    result.push_back(std::move(subtask));
  };
  st.order.for_each(add);
  for (std::uint32_t repeats = st.ordered_from; repeats-- > 2;) {
    st.for_each_in_bucket(repeats, add);
  }
  return result;
}

std::optional<Action> RepeatedSubsequences::suggest(const std::vector<bool>& failed) const {
  // Reading further down the order may order another bucket: the order
  // read is the same, so this is not a visible change.
  State& st = *state_;
  auto usable = [&](Action action) {
    const auto a = static_cast<std::size_t>(action);
    return a >= failed.size() || !failed[a];
  };
  if (st.walk_epoch != st.epoch) {
    st.walk_epoch = st.epoch;
    st.distinct_actions.clear();
    st.walked = st.order.begin();
    st.longest_match = st.longest_alignable();
  }
  if (st.longest_match == 0) return std::nullopt;  // nothing is aligned with the plan's end
  for (Action action : st.distinct_actions) {
    if (usable(action)) return action;
  }
  for (;;) {
    for (; !st.order.at_end(st.walked); st.order.advance(st.walked)) {
      const Rank rank = st.order.at(st.walked);
      st.fewest_read = std::min(st.fewest_read, rank.repeats);
      const Entry& entry = st.entries[rank.index];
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
    RankOrder::Cursor next = st.order.past_last();
    if (!st.order_next_bucket()) return std::nullopt;
    st.order.settle(next);
    st.walked = next;
  }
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

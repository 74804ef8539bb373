#include "plots/internal/plan_repeats.h"

#include <algorithm>
#include <cassert>
#include <iterator>

namespace plots {

namespace {

constexpr std::uint64_t kModulus = (1ull << 61) - 1;
constexpr std::uint64_t kBase = 0x1f2e3d4c5b6a7988ull % kModulus;

__extension__ typedef unsigned __int128 Wide;  // GCC and Clang; -Wpedantic knows it only as an extension

std::uint64_t multiply(std::uint64_t a, std::uint64_t b) {
  const Wide product = static_cast<Wide>(a) * b;
  std::uint64_t result = static_cast<std::uint64_t>(product & kModulus) + static_cast<std::uint64_t>(product >> 61);
  if (result >= kModulus) result -= kModulus;
  return result;
}

std::uint64_t add(std::uint64_t a, std::uint64_t b) {
  std::uint64_t result = a + b;
  if (result >= kModulus) result -= kModulus;
  return result;
}

std::uint64_t symbol(Action action) {
  // Actions are small non-negative integers; + 1 keeps 0 from hashing like
  // an empty position.
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(action)) + 1) % kModulus;
}

}  // namespace

std::uint64_t PlanRepeatIndex::hash(std::size_t x, std::size_t length) const {
  return add(prefix_hash_[x + length], kModulus - multiply(prefix_hash_[x], power_[length]));
}

bool PlanRepeatIndex::same(std::size_t x, std::size_t y, std::size_t length) const {
  assert(x + length <= plan_.size() && y + length <= plan_.size());
  if (x == y || length == 0) return true;
  // The end actions first: most comparisons of unequal sequences stop there
  // without hashing.
  if (plan_[x] != plan_[y] || plan_[x + length - 1] != plan_[y + length - 1]) return false;
  if (hash(x, length) != hash(y, length)) return false;
  auto equal_from = [&](std::size_t offset) {
    return std::equal(plan_.begin() + static_cast<std::ptrdiff_t>(x + offset),
                      plan_.begin() + static_cast<std::ptrdiff_t>(x + length),
                      plan_.begin() + static_cast<std::ptrdiff_t>(y + offset));
  };
  if (length < kVerifiedAtLeast) return equal_from(0);
  // The same pair is often asked again step after step with a length one
  // action longer (an instance that goes on repeating an earlier one): the
  // part confirmed last time is not compared again while neither range has
  // changed since. Every position of both ranges comes at or before the
  // later range's last one, so that position's stamp vouches for both.
  if (x > y) std::swap(x, y);
  VerifiedPair& pair = verified_[(x * 0x9e3779b97f4a7c15ull ^ y) % kVerifiedPairs];
  std::size_t confirmed = 0;
  if (pair.x == x && pair.y == y && pair.length > 0 && y + pair.length <= plan_.size() &&
      push_stamp_[y + pair.length - 1] == pair.stamp) {
    confirmed = std::min(pair.length, length);
  }
  if (!equal_from(confirmed)) return false;
  if (length > confirmed) pair = VerifiedPair{x, y, length, push_stamp_[y + length - 1]};
  return true;
}

void PlanRepeatIndex::push(Action action) {
  ++plan_generation_;
  plan_.push_back(action);
  const std::size_t n = plan_.size();
  prefix_hash_.push_back(add(multiply(prefix_hash_.back(), kBase), symbol(action)));
  if (power_.size() <= n) power_.push_back(multiply(power_.back(), kBase));
  push_stamp_.push_back(++pushes_);
  if (lookups_ == Lookups::comparisons_only) return;
  for (std::size_t q = 1; q <= kGramLength && q <= n; ++q) gram_ends_[q - 1][hash(n - q, q)].push_back(static_cast<std::uint32_t>(n));
}

void PlanRepeatIndex::pop() {
  assert(!plan_.empty());
  ++plan_generation_;
  const std::size_t n = plan_.size();
  for (std::size_t q = 1; lookups_ == Lookups::all && q <= kGramLength && q <= n; ++q) {
    auto it = gram_ends_[q - 1].find(hash(n - q, q));
    it->second.pop_back();
    if (it->second.empty()) gram_ends_[q - 1].erase(it);
  }
  plan_.pop_back();
  prefix_hash_.pop_back();
  push_stamp_.pop_back();
}

void PlanRepeatIndex::clear() {
  ++plan_generation_;
  plan_.clear();
  prefix_hash_.assign(1, 0);
  for (auto& ends : gram_ends_) ends.clear();
  push_stamp_.clear();
  long_matches_.clear();
  long_matches_stamp_ = 0;
  borders_.clear();
  borders_swept_at_ = pushes_;
}

const std::vector<std::uint32_t>* PlanRepeatIndex::ends_of(std::size_t length, std::size_t start) const {
  return ends_of_hash(length, hash(start, length));
}

const std::vector<std::uint32_t>* PlanRepeatIndex::ends_of_sequence(const Action* sequence, std::size_t length) const {
  // The hash of p[x..x+length) is that of its actions by Horner's rule.
  std::uint64_t key = 0;
  for (std::size_t i = 0; i < length; ++i) key = add(multiply(key, kBase), symbol(sequence[i]));
  return ends_of_hash(length, key);
}

const std::vector<std::uint32_t>* PlanRepeatIndex::ends_of_hash(std::size_t length, std::uint64_t key) const {
  assert(length >= 1 && length <= kGramLength && lookups_ == Lookups::all);
  // The search for a run's first occurrence asks for the same few lists
  // again and again at one plan length: recent answers stand until the
  // plan changes.
  EndsLookup& recent = recent_ends_[(key ^ length) % kRecentEnds];
  if (recent.generation == plan_generation_ && recent.length == length && recent.key == key) return recent.ends;
  const auto& lists = gram_ends_[length - 1];
  auto it = lists.find(key);
  recent = EndsLookup{plan_generation_, length, key, it == lists.end() ? nullptr : &it->second};
  return recent.ends;
}

std::size_t PlanRepeatIndex::common_suffix_up_to(std::size_t x, std::size_t y, std::size_t limit) const {
  std::size_t length = 0;
  while (length < limit && length < x && length < y && plan_[x - 1 - length] == plan_[y - 1 - length]) ++length;
  return length;
}

const std::vector<PlanRepeatIndex::LongMatch>& PlanRepeatIndex::long_matches() const {
  const std::size_t n = plan_.size();
  if (n < kGramLength) {
    long_matches_.clear();
    long_matches_stamp_ = 0;
    return long_matches_;
  }
  if (long_matches_stamp_ == push_stamp_[n - 1]) return long_matches_;
  // The occurrences of the last kGramLength actions, found through their
  // position list. An occurrence ending at x agrees with the plan's end
  // one action further than the occurrence ending at x - 1 agreed with the
  // previous end, so when the list of the previous end is at hand every
  // length is one lookup in it (both lists ascend); otherwise (first use,
  // or after a backtrack) the lengths are counted directly.
  const bool previous_at_hand = n > kGramLength && long_matches_stamp_ != 0 && long_matches_stamp_ == push_stamp_[n - 2];
  scratch_.clear();
  const std::vector<std::uint32_t>* ends = ends_of(kGramLength, n - kGramLength);
  std::size_t previous = 0;
  for (std::uint32_t end : *ends) {
    if (end >= n) break;
    if (!std::equal(plan_.begin() + (end - kGramLength), plan_.begin() + end, plan_.end() - kGramLength)) {
      continue;  // another sequence with the same hash
    }
    std::size_t length = 0;
    if (previous_at_hand) {
      while (previous < long_matches_.size() && long_matches_[previous].end < end - 1) ++previous;
      const bool extends = previous < long_matches_.size() && long_matches_[previous].end == end - 1;
      length = extends ? long_matches_[previous].length + 1 : kGramLength;
    } else {
      length = kGramLength + common_suffix_up_to(end - kGramLength, n - kGramLength, n);
    }
    scratch_.push_back(LongMatch{end, static_cast<std::uint32_t>(length)});
  }
  long_matches_.swap(scratch_);
  long_matches_stamp_ = push_stamp_[n - 1];
  return long_matches_;
}

bool PlanRepeatIndex::long_matches_current() const {
  const std::size_t n = plan_.size();
  return n >= kGramLength && long_matches_stamp_ != 0 && long_matches_stamp_ == push_stamp_[n - 1];
}

std::size_t PlanRepeatIndex::suffix_match(std::size_t x) const {
  const std::size_t n = plan_.size();
  assert(x <= n);
  if (x == n) return n;
  // Most agreements are short: counting them directly is cheaper than the
  // LongMatch list, whose upkeep is the number of occurrences of the plan's
  // end a step (which grows with the plan when a subtask repeats). Only a
  // long agreement is looked up there.
  constexpr std::size_t kCountedDirectly = 64;
  if (!long_matches_current()) {
    const std::size_t direct = common_suffix_up_to(x, n, kCountedDirectly);
    if (direct < kCountedDirectly) return direct;
  } else {
    const std::size_t direct = common_suffix_up_to(x, n, kGramLength);
    if (direct < kGramLength) return direct;
  }
  const std::vector<LongMatch>& matches = long_matches();
  auto it = std::lower_bound(matches.begin(), matches.end(), x,
                             [](const LongMatch& match, std::size_t end) { return match.end < end; });
  assert(it != matches.end() && it->end == x);
  return it->length;
}

std::size_t PlanRepeatIndex::next_suffix_occurrence(std::size_t length, std::size_t from, std::size_t to) const {
  const std::size_t n = plan_.size();
  assert(length >= 1 && to <= n);
  if (length > n) return npos;
  from = std::max(from, length);
  if (from >= to) return npos;
  if (length <= kGramLength || !long_matches_current()) {
    // An occurrence of the l-suffix ends where its last min(l, kGramLength)
    // actions do: those ends, in [from, to), each checked by hash.
    const std::size_t gram = std::min(length, kGramLength);
    const std::vector<std::uint32_t>* ends = ends_of(gram, n - gram);
    for (auto it = std::lower_bound(ends->begin(), ends->end(), from); it != ends->end() && *it < to; ++it) {
      if (same(*it - length, n - length, length)) return *it;
    }
    return npos;
  }
  const std::vector<LongMatch>& matches = long_matches();
  auto it = std::lower_bound(matches.begin(), matches.end(), from,
                             [](const LongMatch& match, std::size_t end) { return match.end < end; });
  for (; it != matches.end() && it->end < to; ++it) {
    if (it->length >= length) return it->end;
  }
  return npos;
}

const PlanRepeatIndex::BorderTable& PlanRepeatIndex::borders_from(std::size_t start) const {
  // Tables are kept while asked about within about kSweepEvery pushes.
  constexpr std::uint64_t kSweepEvery = 4096;
  if (pushes_ >= borders_swept_at_ + kSweepEvery) {
    for (auto it = borders_.begin(); it != borders_.end();) {
      it = it->second.used < borders_swept_at_ ? borders_.erase(it) : std::next(it);
    }
    borders_swept_at_ = pushes_;
  }
  const std::size_t n = plan_.size();
  BorderTable& table = borders_[start];
  table.used = pushes_;
  // Stamps grow with every push, so an entry whose position kept its stamp
  // has every position before it unchanged too: only a stale tail goes.
  while (!table.border.empty() &&
         (start + table.border.size() > n || table.stamp.back() != push_stamp_[start + table.border.size() - 1])) {
    table.border.pop_back();
    table.stamp.pop_back();
  }
  const Action* text = plan_.data() + start;
  for (std::size_t i = table.border.size(); start + i < n; ++i) {
    std::uint32_t k = 0;
    if (i > 0) {
      k = table.border[i - 1];
      while (k > 0 && text[k] != text[i]) k = table.border[k - 1];
      if (text[k] == text[i]) ++k;
    }
    table.border.push_back(k);
    table.stamp.push_back(push_stamp_[start + i]);
  }
  const std::uint64_t end_stamp = push_stamp_[n - 1];
  if (table.chain_stamp != end_stamp) {
    table.chain.clear();
    for (std::uint32_t k = table.border.back(); k > 0; k = table.border[k - 1]) table.chain.push_back(k);
    std::reverse(table.chain.begin(), table.chain.end());
    table.chain_stamp = end_stamp;
  }
  return table;
}

std::size_t PlanRepeatIndex::next_suffix_starting_at(std::size_t start, std::size_t min_length,
                                                     std::size_t max_length) const {
  const std::size_t n = plan_.size();
  assert(start < n && min_length >= 1);
  max_length = std::min(max_length, n - start - 1);  // an occurrence ending before n, not the suffix itself
  if (min_length > max_length) return npos;
  // p[start..start+l) == p[n-l..n) says that l is a border of p[start..n).
  const std::vector<std::uint32_t>& chain = borders_from(start).chain;
  auto it = std::lower_bound(chain.begin(), chain.end(), min_length);
  return it != chain.end() && *it <= max_length ? *it : npos;
}

std::size_t PlanRepeatIndex::longest_suffix_ending_in(std::size_t from, std::size_t to) const {
  const std::size_t n = plan_.size();
  assert(to <= n);
  std::size_t longest = 0;
  if (n > kGramLength) {
    // The occurrences of the last kGramLength actions ending in [from, to),
    // not the whole LongMatch list: each is one hash comparison, whether it
    // agrees further back than the longest so far, and only a longer one is
    // counted out.
    const std::vector<std::uint32_t>* ends = ends_of(kGramLength, n - kGramLength);
    for (auto it = std::lower_bound(ends->begin(), ends->end(), from); it != ends->end() && *it < to; ++it) {
      const std::size_t x = *it;
      const std::size_t wanted = std::max(longest, kGramLength - 1) + 1;
      if (x < wanted || !same(x - wanted, n - wanted, wanted)) continue;
      longest = wanted + common_suffix_up_to(x - wanted, n - wanted, n);
    }
  }
  if (longest > 0) return longest;
  for (std::size_t length = kGramLength; length > 0; --length) {
    if (next_suffix_occurrence(length, from, to) != npos) return length;
  }
  return 0;
}

std::size_t PlanRepeatIndex::longest_nonoverlapping_repeat() const {
  const std::size_t n = plan_.size();
  std::size_t longest = 0;
  for (const LongMatch& match : long_matches()) longest = std::max<std::size_t>(longest, std::min<std::size_t>(match.length, n - match.end));
  for (std::size_t length = std::min(kGramLength, n / 2); length > longest; --length) {
    if (next_suffix_occurrence(length, length, n - length + 1) != npos) return length;
  }
  return longest;
}

std::size_t PlanRepeatIndex::next_occurrence(std::size_t start, std::size_t length, std::size_t from,
                                             std::size_t to) const {
  const std::size_t n = plan_.size();
  assert(length >= 1 && start + length <= n);
  // The same window is often asked about again with the sequence grown by
  // the actions pushed since (an instance so far, looked for in a gap's
  // window step after step). An occurrence of the longer sequence is one of
  // the shorter: none lies before the last answer, and if there was none,
  // there is none now, as long as the plan then is unchanged and no start
  // is open now that the last scan did not see.
  OccurrenceMemo& memo = occurrences_[(start * 0x9e3779b97f4a7c15ull ^ from) % kOccurrenceMemos];
  std::size_t scan_from = from;
  if (memo.plan_size > 0 && memo.start == start && memo.from == from && memo.length <= length &&
      memo.plan_size <= n && push_stamp_[memo.plan_size - 1] == memo.stamp) {
    if (memo.answer != npos) {
      scan_from = memo.answer;
    } else if (to <= memo.to && n - length <= memo.plan_size - memo.length) {
      return npos;
    }
  }
  const std::size_t gram = std::min(length, kGramLength);
  const std::vector<std::uint32_t>* ends = ends_of(gram, start);
  std::size_t answer = npos;
  for (auto it = std::lower_bound(ends->begin(), ends->end(), scan_from + gram); it != ends->end(); ++it) {
    const std::size_t y = *it - gram;
    if (y + length > n || y >= to) break;
    if (same(start, y, length)) {
      answer = y;
      break;
    }
  }
  memo = OccurrenceMemo{start, from, to, length, answer, n, push_stamp_[n - 1]};
  return answer;
}

RepeatedSuffixes::RepeatedSuffixes() { clear(); }

void RepeatedSuffixes::clear() {
  states_.assign(1, State{0, kNone, 0, kNone});
  transitions_.clear();
  last_ = 0;
  undo_.clear();
  changes_.clear();
}

std::uint32_t* RepeatedSuffixes::transition(std::uint32_t state, Action action) {
  for (std::uint32_t t = states_[state].transitions; t != kNone; t = transitions_[t].next) {
    if (transitions_[t].action == action) return &transitions_[t].target;
  }
  return nullptr;
}

void RepeatedSuffixes::add_transition(std::uint32_t state, Action action, std::uint32_t target) {
  transitions_.push_back(Transition{action, target, states_[state].transitions});
  states_[state].transitions = static_cast<std::uint32_t>(transitions_.size() - 1);
}

void RepeatedSuffixes::push(Action action) {
  undo_.push_back(PushLog{last_, static_cast<std::uint32_t>(states_.size()),
                          static_cast<std::uint32_t>(transitions_.size()), changes_.size()});
  const std::uint32_t length = states_[last_].length + 1;
  const auto current = static_cast<std::uint32_t>(states_.size());
  states_.push_back(State{length, 0, length, kNone});
  std::uint32_t p = last_;
  for (; p != kNone && transition(p, action) == nullptr; p = states_[p].link) {
    add_transition(p, action, current);
    changes_.push_back(Change{p, action, kNone});
  }
  if (p != kNone) {
    const std::uint32_t q = *transition(p, action);
    if (states_[p].length + 1 == states_[q].length) {
      states_[current].link = q;
    } else {
      // q also stands for longer strings that do not end here: split off
      // the ones that do into a clone with q's transitions and first end.
      const auto clone = static_cast<std::uint32_t>(states_.size());
      states_.push_back(State{states_[p].length + 1, states_[q].link, states_[q].first_end, kNone});
      // Copied oldest first, so the clone's list is in q's order.
      copy_scratch_.clear();
      for (std::uint32_t t = states_[q].transitions; t != kNone; t = transitions_[t].next) copy_scratch_.push_back(t);
      for (std::size_t i = copy_scratch_.size(); i-- > 0;) {
        add_transition(clone, transitions_[copy_scratch_[i]].action, transitions_[copy_scratch_[i]].target);
      }
      for (; p != kNone; p = states_[p].link) {
        std::uint32_t* target = transition(p, action);
        if (target == nullptr || *target != q) break;
        *target = clone;
        changes_.push_back(Change{p, action, q});
      }
      changes_.push_back(Change{q, kLinkChange, states_[q].link});
      states_[q].link = clone;
      states_[current].link = clone;
    }
  }
  last_ = current;
}

void RepeatedSuffixes::pop() {
  assert(!undo_.empty());
  const PushLog log = undo_.back();
  undo_.pop_back();
  // Undone newest first, so an added transition is its state's newest.
  for (std::size_t i = changes_.size(); i-- > log.changes;) {
    const Change& change = changes_[i];
    State& state = states_[change.state];
    if (change.action == kLinkChange) {
      state.link = change.old_target;
    } else if (change.old_target == kNone) {
      assert(state.transitions != kNone && transitions_[state.transitions].action == change.action);
      state.transitions = transitions_[state.transitions].next;
    } else {
      *transition(change.state, change.action) = change.old_target;
    }
  }
  changes_.resize(log.changes);
  states_.resize(log.states);
  transitions_.resize(log.transitions);
  last_ = log.last;
}

std::size_t RepeatedSuffixes::longest_repeated_suffix() const {
  const std::uint32_t link = states_[last_].link;
  return link == kNone ? 0 : states_[link].length;
}

std::size_t RepeatedSuffixes::longest_nonoverlapping_repeat() const {
  const std::size_t n = size();
  // A state stands for the suffixes of lengths (its link's length, its
  // length], all first ending at first_end; the longest of them that ends
  // by n - l there is min(length, n - first_end). Further down the links
  // lengths only shrink, so the first state where that exceeds its link's
  // length holds the answer.
  for (std::uint32_t v = states_[last_].link; v != kNone && v != 0; v = states_[v].link) {
    const State& state = states_[v];
    const std::size_t fits = std::min<std::size_t>(state.length, n - state.first_end);
    if (fits > states_[state.link].length) return fits;
  }
  return 0;
}

}  // namespace plots

// Internal (docs/developer-guide.md, "Public and internal"): machinery of the
// library, not exported and not a stable API. plots/internal/ is installed
// because public classes hold some of it as members.
// The matched plan together with an index of where it repeats itself, shared
// by the agents that look for repeated subtasks (PLOTS-Sketch and
// PLOTS-NoSketch). They ask two kinds of questions many times per step:
// "does the action sequence p[x..x+l) equal p[y..y+l)?", and "where else does
// the plan's end, p[n-l..n), occur?" (the earlier instances of a subtask that
// has just repeated). The index follows the plan search exactly, one push per
// extension and one pop per backtrack, and holds O(H) memory for a plan of H
// actions:
//
//  * prefix hashes (polynomial, modulo 2^61 - 1) filter comparisons in O(1);
//    equal hashes are confirmed action by action, so every answer is exact;
//  * for every length q <= kGramLength, the end positions of each q-action
//    sequence, in order, to find the occurrences of a short suffix;
//  * the occurrences of the plan's last kGramLength actions together with
//    how far back each one agrees with the plan's end (the common-suffix
//    lengths of the current end), updated from the previous end in time
//    proportional to their number. Their number grows with the plan when a
//    subtask repeats, so they are built only for a long agreement (over 64
//    actions, which suffix_match does not count directly); the other
//    queries about longer suffixes check the position list of the last
//    kGramLength actions over the range they ask about;
//  * for each start that next_suffix_starting_at is asked about, the
//    borders of p[start..n) (the Knuth-Morris-Pratt failure function),
//    extended as the plan grows: asked at the same start step after step
//    (a hypothesis's anchor), it costs amortised O(1) a step, where the
//    occurrences of the plan's end grow with the plan.
//
// A user that only compares stretches of the plan (PLOTS-NoSketch) builds it
// with Lookups::comparisons_only: then push() keeps the hashes alone, and
// the suffix queries are not available. RepeatedSuffixes, below, answers
// the two questions NoSketch asks about the plan's end.
#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "plots/environment.h"

namespace plots {

class PlanRepeatIndex {
 public:
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);
  // Suffixes up to this length are found through the per-length position
  // lists; longer ones through the occurrences of the last kGramLength actions.
  static constexpr std::size_t kGramLength = 4;

  enum class Lookups {
    all,               // comparisons and every suffix query
    comparisons_only,  // same() and the plan itself; no position lists are kept
  };
  explicit PlanRepeatIndex(Lookups lookups = Lookups::all) : lookups_(lookups) {}

  // The plan grew by `action`.
  void push(Action action);
  // The plan lost its last action. Requires size() > 0.
  void pop();
  void clear();

  std::size_t size() const { return plan_.size(); }
  bool empty() const { return plan_.empty(); }
  Action operator[](std::size_t position) const { return plan_[position]; }
  const std::vector<Action>& plan() const { return plan_; }

  // Whether p[x..x+length) == p[y..y+length); both ranges lie in the plan.
  // O(1) when they differ, O(length) when they are equal (O(1) plus the
  // new part for a long pair confirmed before with a shorter length).
  bool same(std::size_t x, std::size_t y, std::size_t length) const;

  // In what follows n = size() and "the l-suffix" is p[n-l..n).

  // Length of the longest common suffix of p[0..x) and the whole plan;
  // x <= n, and suffix_match(n) == n.
  std::size_t suffix_match(std::size_t x) const;

  // The smallest x in [from, to) at which an occurrence of the l-suffix
  // ends (suffix_match(x) >= length), or npos. Requires length >= 1 and
  // to <= n: the suffix itself, ending at n, is never reported.
  std::size_t next_suffix_occurrence(std::size_t length, std::size_t from, std::size_t to) const;

  // The shortest l in [min_length, max_length] such that the l-suffix also
  // occurs starting at `start` (p[start..start+l) == p[n-l..n)) and ending
  // before n, or npos. Requires start < n and min_length >= 1.
  std::size_t next_suffix_starting_at(std::size_t start, std::size_t min_length, std::size_t max_length) const;

  // The largest suffix_match(x) over x in [from, to), to <= n; 0 if none.
  std::size_t longest_suffix_ending_in(std::size_t from, std::size_t to) const;

  // The longest l such that the l-suffix also occurs ending at some
  // x <= n - l, that is without overlapping itself; 0 if none.
  std::size_t longest_nonoverlapping_repeat() const;

  // The positions where the actions sequence[0..length) end in the plan,
  // ascending, or nullptr if nowhere; 1 <= length <= kGramLength. A list
  // may also hold another sequence with the same hash: a use checks the
  // actions.
  const std::vector<std::uint32_t>* ends_of_sequence(const Action* sequence, std::size_t length) const;

  // The smallest y in [from, to) with y + length <= n and
  // p[y..y+length) == p[start..start+length), or npos. Requires length >= 1
  // and start + length <= n. A caller that wants an occurrence inside a
  // window passes its end as `to`: the scan stops there, where without it
  // it would check every occurrence of the first actions up to the plan's
  // end (which grows with the plan when a subtask repeats).
  std::size_t next_occurrence(std::size_t start, std::size_t length, std::size_t from, std::size_t to = npos) const;

 private:
  // An occurrence of the plan's last kGramLength actions ending at `end`
  // (< n), and suffix_match(end).
  struct LongMatch {
    std::uint32_t end;
    std::uint32_t length;
  };

  std::uint64_t hash(std::size_t x, std::size_t length) const;  // of p[x..x+length)
  const std::vector<std::uint32_t>* ends_of(std::size_t length, std::size_t start) const;
  const std::vector<std::uint32_t>* ends_of_hash(std::size_t length, std::uint64_t key) const;
  // The current end's LongMatch list, brought up to date lazily.
  const std::vector<LongMatch>& long_matches() const;
  // Whether the LongMatch list is already the current end's.
  bool long_matches_current() const;

  // The failure function of p[start..): border[i] is the length of the
  // longest proper border (a prefix that is also a suffix) of
  // p[start..start+i], computed when p[start+i] had push stamp stamp[i].
  // An entry whose stamp no longer matches was computed for a plan since
  // backtracked, and is recomputed.
  struct BorderTable {
    std::vector<std::uint32_t> border;
    std::vector<std::uint64_t> stamp;
    // Every border of the whole p[start..n), ascending, for the plan end
    // with push stamp chain_stamp.
    std::vector<std::uint32_t> chain;
    std::uint64_t chain_stamp = 0;
    std::uint64_t used = 0;  // pushes_ when last asked about
  };
  // The table for `start`, brought up to the current plan.
  const BorderTable& borders_from(std::size_t start) const;
  // Longest common suffix of p[0..x) and p[0..y), counted up to `limit`.
  std::size_t common_suffix_up_to(std::size_t x, std::size_t y, std::size_t limit) const;

  Lookups lookups_;
  std::vector<Action> plan_;
  std::vector<std::uint64_t> prefix_hash_{0};  // prefix_hash_[i]: hash of p[0..i)
  std::vector<std::uint64_t> power_{1};        // power_[i]: base^i
  // gram_ends_[q - 1][hash of a q-action sequence]: the positions where such
  // a sequence ends, ascending (distinct sequences may share a list; every
  // use re-checks the actions).
  std::vector<std::unordered_map<std::uint64_t, std::vector<std::uint32_t>>> gram_ends_ =
      std::vector<std::unordered_map<std::uint64_t, std::vector<std::uint32_t>>>(kGramLength);
  // push_stamp_[i]: a number unique to the push that wrote p[i], so a list
  // computed for one plan is never taken for another of the same length.
  std::vector<std::uint64_t> push_stamp_;
  std::uint64_t pushes_ = 0;
  // ends_of's recent answers, for the plan as it is now: an entry counts
  // while its generation is plan_generation_, which push, pop and clear
  // advance.
  struct EndsLookup {
    std::uint64_t generation = 0;
    std::size_t length = 0;
    std::uint64_t key = 0;
    const std::vector<std::uint32_t>* ends = nullptr;
  };
  static constexpr std::size_t kRecentEnds = 8;
  // same()'s recent confirmations of long equal ranges: p[x..x+length) ==
  // p[y..y+length) (x < y) held when p[y+length-1] had push stamp `stamp`.
  struct VerifiedPair {
    std::size_t x = 0;
    std::size_t y = 0;
    std::size_t length = 0;
    std::uint64_t stamp = 0;
  };
  static constexpr std::size_t kVerifiedAtLeast = 32;  // shorter ones are compared directly
  static constexpr std::size_t kVerifiedPairs = 64;
  mutable VerifiedPair verified_[kVerifiedPairs];
  // next_occurrence's recent answers: for p[start..start+length) at or
  // after `from` and before `to`, on the plan of plan_size actions whose
  // last one had push stamp `stamp`.
  struct OccurrenceMemo {
    std::size_t start = 0;
    std::size_t from = 0;
    std::size_t to = 0;
    std::size_t length = 0;
    std::size_t answer = 0;
    std::size_t plan_size = 0;  // 0: empty
    std::uint64_t stamp = 0;
  };
  static constexpr std::size_t kOccurrenceMemos = 256;
  mutable OccurrenceMemo occurrences_[kOccurrenceMemos];
  mutable EndsLookup recent_ends_[kRecentEnds];
  std::uint64_t plan_generation_ = 1;
  mutable std::vector<LongMatch> long_matches_;
  mutable std::uint64_t long_matches_stamp_ = 0;  // push_stamp_ of the end it was computed for; 0: none
  mutable std::vector<LongMatch> scratch_;
  // By start. Tables not asked about since the sweep before the last are
  // dropped, so only the starts in use hold memory.
  mutable std::unordered_map<std::size_t, BorderTable> borders_;
  mutable std::uint64_t borders_swept_at_ = 0;  // pushes_ at the last sweep
};

// The repeated suffixes of a plan that grows and shrinks at its end, kept as
// a suffix automaton (Blumer et al. 1985; the online construction) whose
// every push is logged and undone exactly by pop(). A push costs amortised
// O(1) transitions along a run of pushes (a pop restores the automaton as
// it was, so pushing and popping the same action alternately repeats one
// push's cost); memory is O(n) states. Every state records the end of its
// strings' first occurrence, which is what the non-overlap question needs.
class RepeatedSuffixes {
 public:
  RepeatedSuffixes();

  void push(Action action);
  // Requires size() > 0.
  void pop();
  void clear();
  std::size_t size() const { return undo_.size(); }

  // The longest l such that the plan's last l actions also occur ending
  // before its end; 0 if none. O(1). Equals
  // PlanRepeatIndex::longest_suffix_ending_in(1, n) for n >= 2.
  std::size_t longest_repeated_suffix() const;
  // The longest l such that the last l actions also occur ending at some
  // x <= n - l (without overlapping them); 0 if none. As
  // PlanRepeatIndex::longest_nonoverlapping_repeat(). It walks the suffix
  // links from the longest repeated suffix to the first whose earliest
  // occurrence lies far enough back: one or two states on a plan without
  // short periods, about n / (2p) on a plan of period p.
  std::size_t longest_nonoverlapping_repeat() const;

 private:
  // A state's transitions are a list through transitions_, newest first.
  // A push only adds transitions (at the end of transitions_, at the head
  // of their state's list), so pop() frees them by truncating: no state
  // owns a heap block, and a push allocates nothing once the vectors have
  // grown.
  struct Transition {
    Action action;
    std::uint32_t target;
    std::uint32_t next;  // the state's older transition; kNone after the oldest
  };
  struct State {
    std::uint32_t length;       // of the longest string it stands for
    std::uint32_t link;         // suffix link; kNone for the root
    std::uint32_t first_end;    // where its strings first end (a plan length)
    std::uint32_t transitions;  // its newest transition; kNone if none
  };
  // What one push changed, to undo it: the state that was last, how many
  // states and transitions there were, and where the changes start in
  // changes_.
  struct PushLog {
    std::uint32_t last;
    std::uint32_t states;
    std::uint32_t transitions;
    std::size_t changes;
  };
  // A transition added (old_target == kNone), redirected, or a suffix link
  // changed (action == kLinkChange).
  struct Change {
    std::uint32_t state;
    Action action;
    std::uint32_t old_target;
  };
  static constexpr std::uint32_t kNone = 0xffffffffu;
  static constexpr Action kLinkChange = -1;

  std::uint32_t* transition(std::uint32_t state, Action action);
  void add_transition(std::uint32_t state, Action action, std::uint32_t target);

  std::vector<State> states_;
  std::vector<Transition> transitions_;
  std::uint32_t last_ = 0;
  std::vector<PushLog> undo_;
  std::vector<Change> changes_;
  std::vector<std::uint32_t> copy_scratch_;  // for push()
};

}  // namespace plots

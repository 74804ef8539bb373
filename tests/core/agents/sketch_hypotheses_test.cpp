// PLOTS-Sketch's hypothesis tracker, driven without an environment: the
// paper's worked examples (phrased in plan lengths), suggestions, scores,
// dropping, the beam, backtracking and the O(H^2) memory bound.
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "plots/agents/sketch_hypotheses.h"
#include "plots/domains/synthetic_chain.h"
#include "support/test_support.h"

using namespace plots;

namespace {

// The paper's action names.
constexpr Action e = 0, f = 1, g = 2, h = 3, i = 4;

using Assignment = std::map<std::string, std::vector<Action>>;

SketchHypothesisTracker tracker_after(const std::vector<std::string>& sketch, std::size_t horizon,
                                      const std::vector<Action>& plan, std::size_t active = 64) {
  SketchHypothesisTracker tracker(sketch, horizon, active);
  for (Action a : plan) tracker.extend(a);
  return tracker;
}

// A copy, so that it outlives the vector it came from.
std::optional<SketchHypothesis> find(const std::vector<SketchHypothesis>& hypotheses, const Assignment& assignment) {
  for (const SketchHypothesis& hypothesis : hypotheses) {
    if (hypothesis.assignment == assignment) return hypothesis;
  }
  return std::nullopt;
}

std::vector<Assignment> assignments_created_at(const std::vector<SketchHypothesis>& hypotheses, std::size_t length,
                                               std::uint64_t parent) {
  std::vector<Assignment> result;
  for (const SketchHypothesis& hypothesis : hypotheses) {
    if (hypothesis.created_at == length && hypothesis.parent == parent) result.push_back(hypothesis.assignment);
  }
  std::sort(result.begin(), result.end());
  return result;
}

const std::vector<std::string> kFirstSketch = {"b1", "b2", "b1", "b3", "b1"};

}  // namespace

TEST_CASE("Worked example 1 after plan length 4: only [b1 = e, b2 = f g], the empty hypothesis suggests f") {
  // Sketch (b1, b2, b1, b3, b1), plan (e, f, g, e). The only repeat ending at
  // the plan's end that fits the sketch is e: b1 = e, and the single element
  // between its instances, b2, must be f g. b1 = e f has not repeated yet.
  const SketchHypothesisTracker tracker = tracker_after(kFirstSketch, 12, {e, f, g, e});
  const std::vector<SketchHypothesis> hypotheses = tracker.hypotheses();
  REQUIRE(hypotheses.size() == 2);

  const std::optional<SketchHypothesis> instantiated = find(hypotheses, {{"b1", {e}}, {"b2", {f, g}}});
  REQUIRE(instantiated.has_value());
  CHECK(instantiated->complete_elements == 3);  // b1 b2 b1 done, b3 starts at position 4
  CHECK(instantiated->in_progress_start == 4);
  CHECK(instantiated->created_at == 4);
  CHECK_FALSE(instantiated->inside_assigned_subtask);
  CHECK_FALSE(find(hypotheses, {{"b1", {e, f}}, {"b2", {g}}}).has_value());

  // The empty hypothesis assumes b1 repeats as soon as possible (the second
  // e) and is as long as possible (e f), so f comes next.
  const std::optional<SketchHypothesis> empty = find(hypotheses, {});
  REQUIRE(empty.has_value());
  CHECK(empty->id == 0);
  REQUIRE(empty->suggestion.has_value());
  CHECK(*empty->suggestion == f);
  CHECK(empty->suggestion_kind == SuggestionKind::optimistic);
  // [b1 = e, b2 = f g] knows nothing of b3, which has no action yet, so the
  // tracker follows the empty hypothesis.
  CHECK_FALSE(instantiated->suggestion.has_value());
  CHECK(tracker.suggest({}) == f);
}

TEST_CASE("Worked example 1 after plan length 5: [b1 = e f, b2 = g] joins, with C = 2 against C = 1") {
  const SketchHypothesisTracker tracker = tracker_after(kFirstSketch, 12, {e, f, g, e, f});
  const std::vector<SketchHypothesis> hypotheses = tracker.hypotheses();
  REQUIRE(hypotheses.size() == 3);
  const std::optional<SketchHypothesis> longer = find(hypotheses, {{"b1", {e, f}}, {"b2", {g}}});
  const std::optional<SketchHypothesis> shorter = find(hypotheses, {{"b1", {e}}, {"b2", {f, g}}});
  REQUIRE(longer.has_value());
  REQUIRE(shorter.has_value());
  CHECK(longer->created_at == 5);
  CHECK(shorter->created_at == 4);  // not re-instantiated: its repeat does not end at the plan's end
  // Remaining sketch (b3, b1) with b3 unassigned: C = N_b1 * l(b1).
  CHECK(longer->score == 2);
  CHECK(shorter->score == 1);
  CHECK(hypotheses.front().assignment == longer->assignment);  // the best-ranked comes first
}

TEST_CASE("The next assigned subtask is expected as soon as the sketch and horizon allow") {
  // [b1 = e, b2 = f g] has b3 under way since position 4. When something
  // follows the last b1 it could start right away, so after (e, f, g, e, f)
  // it expects b1 = e at once.
  const SketchHypothesisTracker open_end =
      tracker_after({"b1", "b2", "b1", "b3", "b1", "b4"}, 12, {e, f, g, e, f});
  const std::optional<SketchHypothesis> stretching = find(open_end.hypotheses(), {{"b1", {e}}, {"b2", {f, g}}});
  REQUIRE(stretching.has_value());
  CHECK(stretching->suggestion == e);
  CHECK(stretching->suggestion_kind == SuggestionKind::optimistic);

  // When the last b1 ends the procedure (8 actions), it must occupy the
  // last position: no suggestion at position 5 or 6, e at position 7.
  SketchHypothesisTracker fixed_end = tracker_after(kFirstSketch, 8, {e, f, g, e, f});
  CHECK_FALSE(find(fixed_end.hypotheses(), {{"b1", {e}}, {"b2", {f, g}}})->suggestion.has_value());
  fixed_end.extend(h);
  CHECK_FALSE(find(fixed_end.hypotheses(), {{"b1", {e}}, {"b2", {f, g}}})->suggestion.has_value());
  fixed_end.extend(i);
  const std::optional<SketchHypothesis> last = find(fixed_end.hypotheses(), {{"b1", {e}}, {"b2", {f, g}}});
  REQUIRE(last.has_value());
  CHECK(last->suggestion == e);
}

TEST_CASE("The empty hypothesis expects its main subtask to repeat where the horizon allows") {
  // Plan (e, f, g, e). With something after the second b1 (sketch b1 b2 b1
  // b3), the paper's reasoning holds: the second e starts b1 again, b1 = e f,
  // so f.
  const SketchHypothesisTracker open_end = tracker_after({"b1", "b2", "b1", "b3"}, 12, {e, f, g, e});
  CHECK(find(open_end.hypotheses(), {})->suggestion == f);
  // If the second b1 ends the procedure of 6 actions, starting it at the
  // second e would make b1 = e f g with no room for b2; b1 = e f, b2 = g e
  // fits, with b1 starting now: e.
  const SketchHypothesisTracker six = tracker_after({"b1", "b2", "b1"}, 6, {e, f, g, e});
  CHECK(find(six.hypotheses(), {})->suggestion == e);
  // Over 12 actions the second b1 cannot start before position 7.
  const SketchHypothesisTracker twelve = tracker_after({"b1", "b2", "b1"}, 12, {e, f, g, e});
  CHECK_FALSE(find(twelve.hypotheses(), {})->suggestion.has_value());
}

TEST_CASE("Exact cover: a guess whose alignment can cover the whole demo comes before one that cannot") {
  // Sketch (u a b a b) over 8 actions, plan (h h e f g): a's second
  // instance could start now with a's first at q = 1 (u = h), the earliest,
  // which the horizon check alone allows: a = h e f or shorter, b = g...
  // But one length per label must give u + 2 (a + b) = 8 with a + b = 5 - q,
  // so only q = 2 (u = h h, a + b = 3) covers the demo exactly: guess e.
  const SketchHypothesisTracker tracker = tracker_after({"u", "a", "b", "a", "b"}, 8, {h, h, e, f, g});
  const std::optional<SketchSuggestion> best = tracker.best_suggestion({});
  REQUIRE(best.has_value());
  CHECK(best->action == e);
  CHECK(best->kind == SuggestionKind::optimistic);
  // Without the horizon's help (a loose end: a unique last element takes
  // any length) q = 1 is exact too, and the earliest start comes first.
  const SketchHypothesisTracker open_end = tracker_after({"u", "a", "b", "a", "b", "z"}, 20, {h, h, e, f, g});
  CHECK(find(open_end.hypotheses(), {})->suggestion == h);
  // Once e fails, the inexact guess h is still offered, after every exact one.
  std::vector<bool> failed(5, false);
  failed[static_cast<std::size_t>(e)] = true;
  const std::optional<SketchSuggestion> next = tracker.best_suggestion(failed);
  REQUIRE(next.has_value());
  CHECK(next->action == h);
  CHECK(next->kind == SuggestionKind::inexact);
}

TEST_CASE("Exact cover is off for a sketch no lengths can fit, so its guesses stay optimistic") {
  // Sketch (a b a b), plan (e f g): guess that a's second instance starts
  // now, e. Then a b fills the 3 actions so far and a b the rest, so over 8
  // actions that guess is inexact (3 + 3 != 8, though a b a b itself fits
  // 8); over 7 no lengths fit a b a b at all (a loose sketch), exact cover
  // is off, and the guess is the plain optimistic one, as before exact cover.
  const SketchHypothesisTracker eight = tracker_after({"a", "b", "a", "b"}, 8, {e, f, g});
  const std::optional<SketchSuggestion> over_eight = eight.best_suggestion({});
  REQUIRE(over_eight.has_value());
  CHECK(over_eight->action == e);
  CHECK(over_eight->kind == SuggestionKind::inexact);
  const SketchHypothesisTracker seven = tracker_after({"a", "b", "a", "b"}, 7, {e, f, g});
  const std::optional<SketchSuggestion> over_seven = seven.best_suggestion({});
  REQUIRE(over_seven.has_value());
  CHECK(over_seven->action == e);
  CHECK(over_seven->kind == SuggestionKind::optimistic);
}

TEST_CASE("Worked example 2: three assignments of b1 arise from the empty hypothesis at plan length 8") {
  // Sketch (b3, b1, b2, b1, ...), plan (e, f, g, h, i, f, g, h). The repeats
  // of b1 ending at the plan's end are h, g h and f g h; each forces b3 (the
  // one element before the first instance) and b2 (the one element between).
  const SketchHypothesisTracker tracker =
      tracker_after({"b3", "b1", "b2", "b1", "b4"}, 12, {e, f, g, h, i, f, g, h});
  const std::vector<SketchHypothesis> hypotheses = tracker.hypotheses();
  const std::vector<Assignment> expected = [] {
    std::vector<Assignment> three = {
        {{"b1", {h}}, {"b2", {i, f, g}}, {"b3", {e, f, g}}},
        {{"b1", {g, h}}, {"b2", {i, f}}, {"b3", {e, f}}},
        {{"b1", {f, g, h}}, {"b2", {i}}, {"b3", {e}}},
    };
    std::sort(three.begin(), three.end());
    return three;
  }();
  CHECK(assignments_created_at(hypotheses, 8, 0) == expected);
  for (const Assignment& assignment : expected) {
    const std::optional<SketchHypothesis> hypothesis = find(hypotheses, assignment);
    REQUIRE(hypothesis.has_value());
    CHECK(hypothesis->complete_elements == 4);
    CHECK(hypothesis->in_progress_start == 8);
  }
}

TEST_CASE("Inside an assigned subtask a hypothesis suggests its next action, a contradiction drops it") {
  // Sketch (b1, b2, b1, b2) over 6 actions: after (e, f, g, e) the
  // hypothesis [b1 = e, b2 = f g] is inside the second b2.
  SketchHypothesisTracker tracker = tracker_after({"b1", "b2", "b1", "b2"}, 6, {e, f, g, e});
  const std::optional<SketchHypothesis> inside = find(tracker.hypotheses(), {{"b1", {e}}, {"b2", {f, g}}});
  REQUIRE(inside.has_value());
  CHECK(inside->inside_assigned_subtask);
  CHECK(inside->suggestion == f);
  CHECK(inside->suggestion_kind == SuggestionKind::from_assignment);
  CHECK(inside->score == 2);  // both actions of the last b2 are still ahead
  CHECK(tracker.suggest({}) == f);
  std::vector<bool> failed(5, false);
  failed[f] = true;
  CHECK(tracker.suggest(failed) != f);  // a failed suggestion is skipped

  tracker.extend(f);
  REQUIRE(find(tracker.hypotheses(), {{"b1", {e}}, {"b2", {f, g}}}).has_value());
  CHECK(tracker.suggest({}) == g);

  const long long dropped_before = tracker.stats().dropped;
  tracker.backtrack();
  tracker.extend(h);  // (e, f, g, e, h) contradicts b2 = f g
  CHECK_FALSE(find(tracker.hypotheses(), {{"b1", {e}}, {"b2", {f, g}}}).has_value());
  CHECK(tracker.stats().dropped == dropped_before + 1);
}

TEST_CASE("A repeat of an assigned subtask anchors the alignment after it") {
  // [b1 = e, b2 = f g] leaves b3 open; when the plan ends with b1 = e again
  // after one more action, b3 is that action and the sketch is complete.
  const SketchHypothesisTracker tracker = tracker_after(kFirstSketch, 6, {e, f, g, e, h, e});
  const std::optional<SketchHypothesis> complete = find(tracker.hypotheses(), {{"b1", {e}}, {"b2", {f, g}}, {"b3", {h}}});
  REQUIRE(complete.has_value());
  CHECK(complete->complete_elements == 5);
  CHECK(complete->in_progress_start == 6);
}

TEST_CASE("Hypotheses that cannot fit the horizon are not kept") {
  // With 7 actions, [b1 = e f, b2 = g] needs 5 + |b3| + 2 >= 8: impossible.
  const SketchHypothesisTracker tight = tracker_after(kFirstSketch, 7, {e, f, g, e, f});
  CHECK_FALSE(find(tight.hypotheses(), {{"b1", {e, f}}, {"b2", {g}}}).has_value());
  CHECK(find(tight.hypotheses(), {{"b1", {e}}, {"b2", {f, g}}}).has_value());
  // A sketch longer than the procedure has no instantiation at all.
  SketchHypothesisTracker impossible({"a", "b", "a"}, 2, 4);
  CHECK(impossible.live_count() == 0);
  impossible.extend(e);
  CHECK_FALSE(impossible.suggest({}).has_value());
}

TEST_CASE("The beam keeps N1 active, freezes the rest and unfreezes when no active one is consistent") {
  // Sketch (b1, b2, b1, b2) over 8 actions, N1 = 1. After (f, f, e, f, f)
  // three assignments fit: [b1 = f f, b2 = e] (its second b1 repeats two
  // actions; C = 1), [b1 = f, b2 = f e f] (one action repeated; C = 3) and
  // [b1 = f, b2 = f e] (one; C = 1). The beam ranks by the actions
  // explained as repeats first, so the first is the one of N1; ranked by C
  // alone, the second would be. The second is kept too: it has the first's
  // anchor (element 3 at 5) and labels, and splits the plan differently with
  // one action less explained (a sibling). The third, anchored inside its
  // second b2, is frozen; the empty hypothesis never is.
  SketchHypothesisTracker tracker = tracker_after({"b1", "b2", "b1", "b2"}, 8, {f, f, e, f, f}, /*active=*/1);
  std::vector<SketchHypothesis> hypotheses = tracker.hypotheses();
  REQUIRE(hypotheses.size() == 4);
  const std::optional<SketchHypothesis> best = find(hypotheses, {{"b1", {f, f}}, {"b2", {e}}});
  REQUIRE(best.has_value());
  CHECK(best->active);
  CHECK(best->score == 1);
  CHECK(find(hypotheses, {})->active);
  const std::optional<SketchHypothesis> sibling = find(hypotheses, {{"b1", {f}}, {"b2", {f, e, f}}});
  REQUIRE(sibling.has_value());
  CHECK(sibling->score == 3);
  CHECK(sibling->active);
  CHECK_FALSE(find(hypotheses, {{"b1", {f}}, {"b2", {f, e}}})->active);
  CHECK(tracker.stats().frozen == 1);
  // The best one's second b2 = e; but an assignment that cannot cover the
  // 8 actions (2 x (2 + 1) = 6) is not the demonstration's, so its
  // suggestion comes after those resting on the sketch: first the
  // sibling's, from its assignment (2 x (1 + 3) = 8), b2 = f e f.
  const std::optional<SketchSuggestion> first = tracker.best_suggestion({});
  REQUIRE(first.has_value());
  CHECK(first->hypothesis == sibling->id);
  CHECK(first->kind == SuggestionKind::from_assignment);
  CHECK(first->action == f);
  std::vector<bool> failed(5, false);
  failed[static_cast<std::size_t>(first->action)] = true;
  const std::optional<SketchSuggestion> next = tracker.best_suggestion(failed);
  CHECK(next->action == e);

  // g contradicts both active ones; the frozen one is brought up to date
  // and contradicted too (its b2 = f e wants e), so only the empty
  // hypothesis is left, and g repeats nothing, so nothing new is made.
  tracker.extend(g);
  hypotheses = tracker.hypotheses();
  CHECK(tracker.stats().dropped == 3);
  CHECK(tracker.stats().unfrozen == 1);
  REQUIRE(hypotheses.size() == 1);
  CHECK(hypotheses.front().id == 0);
  CHECK(hypotheses.front().active);

  // f instead contradicts the best one (it wants e) but not the sibling.
  // The plan's new end, f f repeating b1 = f f, makes the child
  // [b1 = f f, b2 = e f] (its second b2 at 6..7), whose repeat explains
  // more than the sibling's one action (evidence 1 against 0: a repeated
  // instance counts its length less one) at another anchor, so the sibling
  // is frozen.
  tracker.backtrack();
  tracker.extend(f);
  hypotheses = tracker.hypotheses();
  const std::optional<SketchHypothesis> survivor = find(hypotheses, {{"b1", {f}}, {"b2", {f, e, f}}});
  REQUIRE(survivor.has_value());
  CHECK_FALSE(survivor->active);
  CHECK_FALSE(find(hypotheses, {{"b1", {f, f}}, {"b2", {e}}}).has_value());
  const std::optional<SketchHypothesis> child = find(hypotheses, {{"b1", {f, f}}, {"b2", {e, f}}});
  REQUIRE(child.has_value());
  CHECK(child->active);
  CHECK(child->complete_elements == 3);
  CHECK(child->in_progress_start == 6);
  CHECK(tracker.suggest({}) == e);
}

TEST_CASE("Instances of one label between two repeats split the stretch equally, so that label is implied") {
  // Sketch (r c c r) over 8 actions, plan r = 0 1, c = 2 3. When r repeats,
  // c c covers [2, 6) between its instances: all instances of a label are
  // one sequence, so each c is 2 actions and c = 2 3 is implied, as a single
  // element between the instances would be.
  const SketchHypothesisTracker tracker = tracker_after({"r", "c", "c", "r"}, 8, {0, 1, 2, 3, 2, 3, 0, 1});
  const std::optional<SketchHypothesis> truth = find(tracker.hypotheses(), {{"r", {0, 1}}, {"c", {2, 3}}});
  REQUIRE(truth.has_value());
  CHECK(truth->complete_elements == 4);
  // Where the split fails (c c over 2 3 2 4 is no repeat) c stays open.
  const SketchHypothesisTracker broken = tracker_after({"r", "c", "c", "r"}, 8, {0, 1, 2, 3, 2, 4, 0, 1});
  CHECK(find(broken.hypotheses(), {{"r", {0, 1}}}).has_value());
  CHECK_FALSE(find(broken.hypotheses(), {{"r", {0, 1}}, {"c", {2, 3}}}).has_value());
}

TEST_CASE("A label repeating before the main subtask's next instance is expected and assigned") {
  // Sketch (r c c r c c) over 16 actions, r = 0 1, c = 2 3 4. After
  // 0 1 2 3 4 the main subtask r cannot repeat now (r + 2c = 5 and
  // 2r + 4c = 16 have no solution), but c's second instance can: r + c = 5
  // with 2r + 4c = 16 gives r = 2, c = 3, so it repeats the c at 2.
  SketchHypothesisTracker tracker({"r", "c", "c", "r", "c", "c"}, 16, 8);
  const std::vector<Action> plan = {0, 1, 2, 3, 4, 2, 3, 4, 0, 1, 2, 3, 4, 2, 3, 4};
  for (std::size_t t = 0; t < 5; ++t) tracker.extend(plan[t]);
  for (std::size_t t = 5; t < 8; ++t) {
    const std::optional<SketchSuggestion> guess = tracker.best_suggestion({});
    REQUIRE(guess.has_value());
    CHECK(guess->action == plan[t]);
    CHECK(guess->kind == SuggestionKind::optimistic);
    tracker.extend(plan[t]);
  }
  // c's repeat, with r the one element before it, makes [r = 0 1, c = 2 3 4]
  // before r has repeated: r's second instance is a suggestion from it.
  const std::optional<SketchHypothesis> truth = find(tracker.hypotheses(), {{"r", {0, 1}}, {"c", {2, 3, 4}}});
  REQUIRE(truth.has_value());
  const std::optional<SketchSuggestion> next = tracker.best_suggestion({});
  REQUIRE(next.has_value());
  CHECK(next->action == plan[8]);
  CHECK(next->kind == SuggestionKind::from_assignment);
}

TEST_CASE("A subtask whose first instance lies in a gap is assigned when it repeats") {
  // Sketch (a b c a b c), plan (01 23 45) x 2. Once a = 0 1 has repeated,
  // b and c lie in a gap over [2, 6) that starts with b, so b's first
  // instance starts at 2. When b's second instance (2 3 at positions 8..9)
  // repeats it, b is assigned, and c, the gap's one element left, is
  // implied: c = 4 5. Before the gap rule only a was ever assigned and no
  // hypothesis said anything at the last two steps.
  const std::vector<std::string> sketch = {"a", "b", "c", "a", "b", "c"};
  const std::vector<Action> plan = {0, 1, 2, 3, 4, 5, 0, 1, 2, 3, 4, 5};
  SketchHypothesisTracker tracker(sketch, plan.size(), 64);
  for (std::size_t t = 0; t < 10; ++t) tracker.extend(plan[t]);
  const std::optional<SketchHypothesis> truth = find(tracker.hypotheses(), {{"a", {0, 1}}, {"b", {2, 3}}, {"c", {4, 5}}});
  REQUIRE(truth.has_value());
  CHECK(truth->complete_elements == 5);  // a b c a b done; the second c starts at 10
  CHECK(truth->in_progress_start == 10);
  for (std::size_t t = 10; t < plan.size(); ++t) {
    const std::optional<SketchSuggestion> best = tracker.best_suggestion({});
    REQUIRE(best.has_value());
    CHECK(best->action == plan[t]);
    CHECK(best->kind == SuggestionKind::from_assignment);
    tracker.extend(plan[t]);
  }
}

TEST_CASE("A hypothesis expects its current subtask to repeat the instance in its gap") {
  // At plan length 7 of the reproducer, [a = 0] has just seen a repeat: b
  // is the current element, and its first instance starts at 1, right after
  // the first a. The hypothesis assumes b repeats it: 1.
  const SketchHypothesisTracker tracker = tracker_after({"a", "b", "c", "a", "b", "c"}, 12, {0, 1, 2, 3, 4, 5, 0});
  const std::optional<SketchHypothesis> a_only = find(tracker.hypotheses(), {{"a", {0}}});
  REQUIRE(a_only.has_value());
  CHECK(a_only->suggestion == Action{1});
  CHECK(a_only->suggestion_kind == SuggestionKind::optimistic);
}

TEST_CASE("The gap rule takes an earlier instance only where the hypothesis fixes its start or its end") {
  constexpr Action x = 0, p = 1, q = 2, r = 3, t = 4;
  SECTION("first in its gap: its start is fixed") {
    // Sketch (a b v a b v), plan (x r t x r): [a = x] leaves b v in a gap
    // over [1, 3), b first, so b starts at 1 and b = r repeats; v is
    // implied.
    const SketchHypothesisTracker tracker = tracker_after({"a", "b", "v", "a", "b", "v"}, 6, {x, r, t, x, r});
    const std::optional<SketchHypothesis> child = find(tracker.hypotheses(), {{"a", {x}}, {"b", {r}}, {"v", {t}}});
    REQUIRE(child.has_value());
    CHECK(child->suggestion == t);
    CHECK(child->suggestion_kind == SuggestionKind::from_assignment);
  }
  SECTION("last in its gap: its end is fixed") {
    // Sketch (a u b a b), plan (x p q r x r): the gap u b over [1, 4) ends
    // with b, so b ends at 4; b = r repeats, and u = p q is implied.
    const SketchHypothesisTracker tracker = tracker_after({"a", "u", "b", "a", "b"}, 6, {x, p, q, r, x, r});
    CHECK(find(tracker.hypotheses(), {{"a", {x}}, {"b", {r}}, {"u", {p, q}}}).has_value());
  }
  SECTION("between two open elements: anywhere, so no evidence") {
    // Sketch (a u b v a b v), plan (x p q r t x r): b's first instance lies
    // in the gap u b v over [1, 5) with u and v open on both sides. r does
    // occur in that gap, but b could be put on any stretch there, so its
    // match proves nothing and no hypothesis assigns b.
    const SketchHypothesisTracker tracker = tracker_after({"a", "u", "b", "v", "a", "b", "v"}, 9, {x, p, q, r, t, x, r});
    for (const SketchHypothesis& hypothesis : tracker.hypotheses()) CHECK(hypothesis.assignment.count("b") == 0);
    CHECK(find(tracker.hypotheses(), {{"a", {x}}}).has_value());
  }
}

namespace {

// Mean episodes of `agent` over 100 procedures of one sketch shape (their
// subtasks drawn by the chain's seed) x 10 learning seeds.
double mean_over_procedures(const std::vector<std::string>& sketch, const std::string& agent) {
  double total = 0;
  for (std::uint64_t procedure = 1; procedure <= 100; ++procedure) {
    ChainSpec spec;
    spec.seed = procedure;
    spec.sketch = sketch;
    const Demonstration demo = SyntheticChain(spec).record("shape");
    const EnvironmentFactory factory = [spec] { return std::make_unique<SyntheticChain>(spec); };
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      total += static_cast<double>(plots::testing::learn_with(factory, demo, agent, seed).episodes);
    }
  }
  return total / 1000;
}

}  // namespace

TEST_CASE("With the gap rule and exact cover the sketch agent comes within 5% of the oracle on gapped procedures") {
  // Averaged over 100 procedures x 10 learning seeds: a run's standard
  // deviation is about 7 episodes, so each mean's standard error is about
  // 0.22 and their difference's (paired by procedure, positively
  // correlated) below 0.3, while 5% of the oracle's ~30-37 is 1.5-1.8.
  std::vector<std::string> gapped;
  for (int block = 0; block < 3; ++block) gapped.insert(gapped.end(), {"b1", "b2", "b3", "b4"});
  SECTION("(b1 b2 b3 b4) x 3") {
    // Three subtasks lie between the first two instances of b1, so their
    // first instances are in a gap of every hypothesis that assigns b1;
    // before the gap rule they could be assigned only from their third
    // instances (sketch needed 71% more episodes than the oracle here).
    // Measured gap about 0.5, more than 3 standard errors on either side.
    const double sketch = mean_over_procedures(gapped, "sketch");
    const double oracle = mean_over_procedures(gapped, "oracle");
    INFO("sketch " << sketch << ", oracle " << oracle);
    CHECK(sketch <= 1.05 * oracle);
  }
  SECTION("u (b1 b2 b3 b4) x 3") {
    // After the unique u only the horizon says where b1's first instance
    // starts (u + 3 (b1 + b2 + b3 + b4) = H): without exact cover the
    // earliest start was guessed first, 7.7% above the oracle (about 2.8
    // episodes); with it the gap is about 0.1.
    std::vector<std::string> unique = gapped;
    unique.insert(unique.begin(), "u");
    const double sketch = mean_over_procedures(unique, "sketch");
    const double oracle = mean_over_procedures(unique, "oracle");
    INFO("sketch " << sketch << ", oracle " << oracle);
    CHECK(sketch <= 1.05 * oracle);
  }
}

namespace {

// Independent check that a hypothesis reproduces the plan: some split of
// the plan's first `in_progress_start` actions into the first
// `complete_elements` sketch elements gives every assigned element exactly
// its sequence, and the plan since then is a proper prefix of the current
// element's sequence if that is assigned.
bool reproduces_plan(const std::vector<std::string>& sketch, const std::vector<Action>& plan,
                     const SketchHypothesis& hypothesis) {
  const std::size_t j = hypothesis.complete_elements;
  const std::size_t s = hypothesis.in_progress_start;
  if (j > sketch.size() || s > plan.size()) return false;
  std::vector<char> reach(s + 1, 0);
  reach[0] = 1;
  for (std::size_t element = 0; element < j; ++element) {
    std::vector<char> next(s + 1, 0);
    auto assigned = hypothesis.assignment.find(sketch[element]);
    for (std::size_t x = 0; x <= s; ++x) {
      if (!reach[x]) continue;
      if (assigned == hypothesis.assignment.end()) {
        for (std::size_t y = x + 1; y <= s; ++y) next[y] = 1;
      } else {
        const std::vector<Action>& actions = assigned->second;
        if (x + actions.size() <= s && std::equal(actions.begin(), actions.end(), plan.begin() + x)) {
          next[x + actions.size()] = 1;
        }
      }
    }
    reach.swap(next);
  }
  if (!reach[s]) return false;
  if (j == sketch.size()) return s == plan.size();
  auto current = hypothesis.assignment.find(sketch[j]);
  if (current == hypothesis.assignment.end()) return true;
  const std::vector<Action>& actions = current->second;
  return plan.size() - s < actions.size() && std::equal(plan.begin() + s, plan.end(), actions.begin());
}

bool same_views(const std::vector<SketchHypothesis>& a, const std::vector<SketchHypothesis>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const SketchHypothesis& x = a[k];
    const SketchHypothesis& y = b[k];
    if (x.id != y.id || x.parent != y.parent || x.created_at != y.created_at || x.assignment != y.assignment ||
        x.complete_elements != y.complete_elements || x.in_progress_start != y.in_progress_start ||
        x.score != y.score || x.suggestion != y.suggestion || x.suggestion_kind != y.suggestion_kind ||
        x.active != y.active) {
      return false;
    }
  }
  return true;
}

// Runs PlotsSketch inside the plan search and, after every extension and
// backtrack, checks the tracker against the plan and against a tracker that
// saw only the current plan, extended from scratch.
class CheckedSketch final : public ExplorationStrategy {
 public:
  explicit CheckedSketch(std::size_t active) : inner_(active) {}
  void start(const Task& task) override {
    inner_.start(task);
    sketch_ = *task.structure.sketch;
    horizon_ = task.horizon;
  }
  std::optional<Action> suggest(const std::vector<Action>& plan, const std::vector<bool>& failed, Rng& rng) override {
    return inner_.suggest(plan, failed, rng);
  }
  void on_extend(const std::vector<Action>& plan) override {
    inner_.on_extend(plan);
    check(plan);
  }
  void on_backtrack(const std::vector<Action>& plan) override {
    inner_.on_backtrack(plan);
    ++backtracks;
    check(plan);
    SketchHypothesisTracker replay(sketch_, horizon_, inner_.tracker().active_limit());
    for (Action a : plan) replay.extend(a);
    if (!same_views(replay.hypotheses(), inner_.tracker().hypotheses())) ++differs_from_replay;
  }
  void add_stats(AgentStats& stats) const override { inner_.add_stats(stats); }

  long long backtracks = 0;
  long long differs_from_replay = 0;
  long long inconsistent = 0;
  long long checks = 0;

 private:
  void check(const std::vector<Action>& plan) {
    if (inner_.tracker().plan() != plan) ++inconsistent;
    for (const SketchHypothesis& hypothesis : inner_.tracker().hypotheses()) {
      if (!hypothesis.active) continue;  // frozen ones are not updated by design
      ++checks;
      if (!reproduces_plan(sketch_, plan, hypothesis)) ++inconsistent;
    }
  }

  PlotsSketch inner_;
  std::vector<std::string> sketch_;
  std::size_t horizon_ = 0;
};

}  // namespace

TEST_CASE("After backtracking on an aliased chain the tracker equals one built from the current plan") {
  // Subtasks repeat, and every 4th step has a decoy that matches but dooms
  // the run 3 steps later, so the search backtracks through hypotheses made
  // for plans that turn out wrong.
  long long backtracks = 0;
  // Twelve chains: the sketch agent follows its hypotheses past most
  // decoys, and of seeds 1..12 only 7 and 12 make it backtrack.
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    ChainSpec spec;
    spec.num_actions = 4;
    spec.seed = seed;
    spec.sketch = {"a", "b", "a", "c", "b", "a", "a", "c", "b", "a"};
    spec.min_subtask_length = 1;
    spec.max_subtask_length = 4;
    spec.alias_every = 4;
    spec.alias_depth = 3;
    const Demonstration demo = SyntheticChain(spec).record("chain-sketch");
    for (std::size_t active : {1, 4}) {
      auto strategy = std::make_unique<CheckedSketch>(active);
      CheckedSketch* checked = strategy.get();
      PlanSearchAgent agent(std::move(strategy));
      RunnerOptions options;
      options.seed = seed;
      EpisodeRunner runner([spec] { return std::make_unique<SyntheticChain>(spec); }, demo, options);
      const LearnResult result = runner.learn(agent, "sketch");
      REQUIRE(result.learned());
      CHECK(checked->inconsistent == 0);
      CHECK(checked->differs_from_replay == 0);
      CHECK(checked->checks > 0);
      backtracks += checked->backtracks;
    }
  }
  CHECK(backtracks > 0);  // the test exercised backtracking at all
}

namespace {

// 130 sketch elements drawn from 8 labels, subtasks of 2 to 6 actions,
// k = 5; the subtasks' lengths decide H (544 here, at least 500).
ChainSpec long_sketched_chain() {
  ChainSpec spec;
  spec.num_actions = 5;
  spec.seed = 11;
  spec.min_subtask_length = 2;
  spec.max_subtask_length = 6;
  Rng sketch_rng = make_rng(7, 0x736b);
  while (true) {
    spec.sketch.clear();
    for (int k = 0; k < 130; ++k) spec.sketch.push_back("s" + std::to_string(uniform_index(sketch_rng, 8)));
    if (SyntheticChain(spec).expert_plan().size() >= 500) break;
  }
  return spec;
}

}  // namespace

TEST_CASE("Ranked by evidence, a beam of one to four keeps the true hypothesis on the 500-step procedure") {
  // Ranked by C alone, one-action chance repeats of frequent labels, which
  // imply long assignments and so predict much, took the few places and
  // froze the true hypothesis: about 850 episodes for N1 = 1, 2, 4, BPS's
  // rate. Half of BPS's expected 1 + H(k-1)/2 lies more than 15 of a BPS
  // run's standard deviations below it (see the next test).
  const ChainSpec spec = long_sketched_chain();
  const Demonstration demo = SyntheticChain(spec).record("chain-sketch");
  const double half_of_bps = (1.0 + static_cast<double>(demo.observations.size() - 1) * 2.0) / 2.0;
  for (const char* agent : {"sketch(hypotheses=1)", "sketch(hypotheses=2)", "sketch(hypotheses=4)"}) {
    const LearnResult result =
        plots::testing::learn_with([spec] { return std::make_unique<SyntheticChain>(spec); }, demo, agent, 3);
    INFO(agent << ": " << result.episodes << " episodes");
    REQUIRE(result.learned());
    CHECK(static_cast<double>(result.episodes) < half_of_bps);
  }
}

TEST_CASE("Live hypotheses stay within the O(H^2) bound on a 500-step procedure") {
  const ChainSpec spec = long_sketched_chain();
  SyntheticChain chain(spec);
  const std::size_t horizon = chain.expert_plan().size();
  REQUIRE(horizon >= 500);
  const Demonstration demo = chain.record("chain-sketch");

  const std::size_t active = SketchHypothesisTracker::kDefaultActiveHypotheses;
  const LearnResult result = plots::testing::learn_with([spec] { return std::make_unique<SyntheticChain>(spec); },
                                                        demo, "sketch", 3);
  REQUIRE(result.learned());
  const auto peak = static_cast<std::size_t>(result.agent_stats.at("hypotheses_peak_live"));
  const std::size_t bound = SketchHypothesisTracker::hypothesis_bound(horizon, active);
  INFO("H = " << horizon << ", peak live hypotheses " << peak << ", bound " << bound);
  CHECK(peak <= bound);
  CHECK(result.agent_stats.at("hypotheses_created") > 1);  // the bound was not met by doing nothing
  // With the true sketch it must at least halve BPS's expected
  // 1 + H(k-1)/2 episodes: one BPS run's standard deviation is
  // sqrt(H (k^2-1)/12) ~ 33 here, so half the mean lies > 15 deviations
  // below what an agent that lost track of the structure would need.
  CHECK(static_cast<double>(result.episodes) < (1.0 + static_cast<double>(horizon) * 2.0) / 2.0);
}

TEST_CASE("The sketch agent refuses a demo without a sketch, naming it") {
  Task task;
  task.num_actions = 3;
  task.horizon = 5;
  task.demo_source = "demos/no-sketch.json";
  PlotsSketch strategy;
  try {
    strategy.start(task);
    FAIL("start() accepted a task without a sketch");
  } catch (const InputError& error) {
    CHECK(std::string(error.what()).find("demos/no-sketch.json") != std::string::npos);
    CHECK(std::string(error.what()).find("sketch") != std::string::npos);
  }
  CHECK_THROWS_AS(PlanSearchAgent(std::make_unique<PlotsSketch>()).start(task), InputError);
}

// PLOTS-Sketch as published (`sketch-paper`): its rules on the paper's own
// worked examples and on small hand-derived plans, then that it learns every
// Table 1 domain. Each expected value below is derived by hand from the
// rule quoted in src/core/agents/sketch_paper.cpp.
#include <catch2/catch.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "plots/agents/sketch_paper.h"
#include "plots/errors.h"
#include "plots/registry.h"
#include "support/test_support.h"

using namespace plots;

namespace {

// The paper's running example: sketch (b1, b2, b1, b3, b1), actions e f g as 0 1 2.
const std::vector<std::string> kExample = {"b1", "b2", "b1", "b3", "b1"};
constexpr Action e = 0, f = 1, g = 2;

PaperSketchTracker fed(const std::vector<std::string>& sketch, std::size_t horizon, std::size_t limit,
                       const std::vector<Action>& plan) {
  PaperSketchTracker tracker(sketch, horizon, limit);
  for (Action action : plan) tracker.extend(action);
  return tracker;
}

using Assignment = std::map<std::string, std::vector<Action>>;

std::vector<Assignment> assignments(const PaperSketchTracker& tracker) {
  std::vector<Assignment> out;
  for (const auto& hypothesis : tracker.hypotheses()) out.push_back(hypothesis.assignment);
  return out;
}

std::optional<PaperSketchHypothesis> find(const PaperSketchTracker& tracker, const Assignment& assignment) {
  for (const auto& hypothesis : tracker.hypotheses()) {
    if (hypothesis.assignment == assignment) return hypothesis;
  }
  return std::nullopt;
}

}  // namespace

TEST_CASE("Paper example at t = 4: only [b1 = e, b2 = f g] is created, and the empty hypothesis suggests f") {
  const auto tracker = fed(kExample, 8, 8, {e, f, g, e});
  // "we do not instantiate M1 = [b1 = {e, f}, b2 = {g}] [...] because at t = 4
  // we have not yet seen those sequences for b1 repeating".
  CHECK(assignments(tracker) == std::vector<Assignment>{Assignment{{"b1", {e}}, {"b2", {f, g}}}, Assignment{}});
  const auto m2 = find(tracker, {{"b1", {e}}, {"b2", {f, g}}});
  REQUIRE(m2);
  CHECK(m2->element == 3);  // b1 b2 b1 cover e f g e
  CHECK(m2->start == 4);
  // M2 stands in b3, unassigned, and no unassigned subtask repeats after it:
  // NULL. The empty hypothesis assumes b1 = e f repeating at t = 4: f.
  CHECK(tracker.suggest({}) == std::optional<Action>(f));
  CHECK_FALSE(tracker.last_suggestion_from_assignment());
  // A failed f leaves no hypothesis in H_{A',t}: no suggestion.
  CHECK_FALSE(tracker.suggest({false, true, false}));
}

TEST_CASE("Paper example at t = 5: [b1 = e f, b2 = g] joins with C = 2, M2 scores 1") {
  const auto tracker = fed(kExample, 8, 8, {e, f, g, e, f});
  const auto m1 = find(tracker, {{"b1", {e, f}}, {"b2", {g}}});
  const auto m2 = find(tracker, {{"b1", {e}}, {"b2", {f, g}}});
  REQUIRE(m1);
  REQUIRE(m2);
  CHECK(m1->score == 2);  // the paper's C(M1, t = 5) = N(b1) l({e, f}) + N(b3) l() = 2
  CHECK(m2->score == 1);  // remaining (b3, b1) with b1 = e
  CHECK(tracker.score({{"b1", {e, f}}, {"b2", {g}}}, 3) == 2);
  CHECK(tracker.score({{"b1", {e, f}}, {"b2", {g}}}, 0) == 2 + 1 + 2 + 2);  // the whole sketch: b1 b2 b1 (b3) b1
  // Ranked by C: M1 first.
  CHECK(tracker.hypotheses().front().assignment == Assignment{{"b1", {e, f}}, {"b2", {g}}});
  CHECK(tracker.hypotheses().size() == 3);  // one child per length: no second copy of M2
}

TEST_CASE("sketch-paper: inside an assigned subtask a hypothesis suggests its next action, a contradiction drops it") {
  // (a b a b): after 0 1 0 the child [a = 0, b = 1] stands in b's second instance.
  auto tracker = fed({"a", "b", "a", "b"}, 4, 8, {0, 1, 0});
  REQUIRE(find(tracker, {{"a", {0}}, {"b", {1}}}));
  CHECK(tracker.suggest({}) == std::optional<Action>(1));
  CHECK(tracker.last_suggestion_from_assignment());
  const long long dropped = tracker.stats().dropped;
  tracker.extend(2);
  CHECK_FALSE(find(tracker, {{"a", {0}}, {"b", {1}}}));
  CHECK(tracker.stats().dropped == dropped + 1);
}

TEST_CASE("N1 = 1 keeps the best by C active and freezes the empty hypothesis, it comes back when the best is dropped") {
  // (a b a b a): after 0 1 0 the child [a = 0, b = 1] has C = l(b) + l(a) = 2 > 0.
  auto tracker = fed({"a", "b", "a", "b", "a"}, 5, 1, {0, 1, 0});
  auto live = tracker.hypotheses();
  REQUIRE(live.size() == 2);
  CHECK(live[0].active);
  CHECK(live[0].score == 2);
  CHECK_FALSE(live[1].active);
  CHECK(live[1].assignment.empty());
  CHECK(tracker.stats().frozen == 1);
  CHECK(tracker.suggest({}) == std::optional<Action>(1));  // only the active one speaks
  // 2 contradicts b = 1: no active hypothesis is left, so the frozen empty one
  // is brought up to the plan and made active.
  tracker.extend(2);
  live = tracker.hypotheses();
  REQUIRE(live.size() == 1);
  CHECK(live[0].active);
  CHECK(live[0].assignment.empty());
  CHECK(tracker.stats().unfrozen == 1);
  // Its optimistic guess: a (= 0, as long as possible: q - 1 with b at its
  // shortest) repeats as soon as possible; the earliest q where the plan
  // since q is a prefix of a is q = 4, so it suggests a's first action.
  CHECK(tracker.suggest({}) == std::optional<Action>(0));
}

TEST_CASE("Ties in C keep the older hypothesis active") {
  // (a b a c): the child [a = 0, b = 1] leaves only c, unassigned: C = 0, as the empty one.
  const auto tracker = fed({"a", "b", "a", "c"}, 6, 1, {0, 1, 0});
  const auto live = tracker.hypotheses();
  REQUIRE(live.size() == 2);
  CHECK(live[0].active);
  CHECK(live[0].assignment.empty());
}

TEST_CASE("A unique subtask before the main one: the latest copy of the repeat, and no optimistic guess") {
  // (u a b a): 7 1 1 2 1 ends with a repeat of a = 1 whose earlier copies are
  // at 1 and 2; the latest (shortest gap) gives u = 7 1, b = 2.
  const auto tracker = fed({"u", "a", "b", "a"}, 5, 8, {7, 1, 1, 2, 1});
  CHECK(find(tracker, {{"u", {7, 1}}, {"a", {1}}, {"b", {2}}}));
  CHECK_FALSE(find(tracker, {{"u", {7}}, {"a", {1}}, {"b", {1, 2}}}));
  // Where a's first instance starts is unknown to the empty hypothesis, so
  // it makes no optimistic guess.
  const auto early = fed({"u", "a", "b", "a"}, 9, 8, {7, 1, 2});
  CHECK_FALSE(early.suggest({}));
}

TEST_CASE("Two unassigned subtasks between the repeats are not implied, only the main one is assigned") {
  const auto tracker = fed({"a", "b", "c", "a", "b"}, 6, 8, {0, 1, 2, 0});
  const auto child = find(tracker, {{"a", {0}}});
  REQUIRE(child);
  CHECK(child->element == 4);
  CHECK(child->start == 4);
  // One label twice between the repeats is implied: (a c c a) with 0 5 5 0.
  const auto twice = fed({"a", "c", "c", "a"}, 4, 8, {0, 5, 5, 0});
  CHECK(find(twice, {{"a", {0}}, {"c", {5}}}));
}

TEST_CASE("A backtrack rebuilds the set the shortened plan makes") {
  auto tracker = fed(kExample, 8, 2, {e, f, g, e, f, e});
  tracker.backtrack();
  const auto fresh = fed(kExample, 8, 2, {e, f, g, e, f});
  CHECK(tracker.plan() == fresh.plan());
  CHECK(assignments(tracker) == assignments(fresh));
  CHECK(tracker.suggest({}) == fresh.suggest({}));
}

TEST_CASE("sketch-paper learns every Table 1 domain, and refuses a demo without a sketch") {
  const Registry& registry = Registry::builtin();
  for (const std::string environment : {"island", "gem", "piano", "cpr"}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const LearnResult result = plots::testing::learn_registered(environment, "sketch-paper", seed, 30000);
      INFO(environment << " seed " << seed);
      CHECK(result.outcome == Outcome::learned);
    }
  }
  const auto& chain = registry.environment("chain");
  CHECK_THROWS_AS(plots::testing::learn_with(chain.make, chain.record_demo(), "sketch-paper", 1), InputError);
  CHECK_THROWS_AS(registry.choose_agent("sketch-paper(hypotheses=0)").make(), InputError);
}

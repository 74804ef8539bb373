// PLOTS-Sketch's alignment fitting (src/core/agents/sketch_alignment.h)
// against brute force: the horizon check and the tiling of a stretch are
// fast searches that lean on the structure of the problem (unassigned
// elements take any non-empty stretch), so they are compared, on many random
// small sketches, plans and assignments, with a direct reachability over
// every (element, position) pair.
#include <catch2/catch.hpp>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "core/agents/sketch_alignment.h"
#include "plots/rng.h"

using namespace plots;
using namespace plots::detail;

namespace {

struct Setup {
  std::vector<std::string> sketch;
  std::vector<Action> plan;
};

// Positions reachable after covering elements [from, i) from `start`, for
// every i in [from, to]; positions stay <= limit.
std::vector<std::set<std::size_t>> reachable(const SketchLabels& labels, const std::vector<Span>& assignment,
                                             const std::vector<Action>& plan, std::uint32_t from, std::uint32_t to,
                                             std::size_t start, std::size_t limit) {
  std::vector<std::set<std::size_t>> reach(to - from + 1);
  reach[0] = {start};
  for (std::uint32_t i = from; i < to; ++i) {
    const Span& span = assignment[labels.of_element[i]];
    for (std::size_t x : reach[i - from]) {
      if (!span.assigned()) {
        for (std::size_t y = x + 1; y <= limit; ++y) reach[i + 1 - from].insert(y);
      } else if (x + span.length <= limit &&
                 std::equal(plan.begin() + span.start, plan.begin() + span.start + span.length, plan.begin() + x)) {
        reach[i + 1 - from].insert(x + span.length);
      }
    }
  }
  return reach;
}

std::size_t min_length_direct(const SketchLabels& labels, const std::vector<Span>& assignment, std::uint32_t from) {
  std::size_t total = 0;
  for (std::uint32_t i = from; i < labels.length(); ++i) {
    const Span& span = assignment[labels.of_element[i]];
    total += span.assigned() ? span.length : 1;
  }
  return total;
}

// The definition: some element i >= j can be in progress at n from a
// reachable start with the rest at its minimum length within the horizon, or
// the whole sketch ends exactly at n. An assigned element j is pinned at s.
bool fits_direct(const SketchLabels& labels, const std::vector<Span>& assignment, const std::vector<Action>& plan,
                 std::uint32_t j, std::size_t s, std::size_t n, std::size_t horizon) {
  const std::uint32_t length = labels.length();
  if (j == length) return s == n;
  const auto reach = reachable(labels, assignment, plan, j, length, s, n);
  for (std::uint32_t i = j; i < length; ++i) {
    const Span& span = assignment[labels.of_element[i]];
    const std::size_t rest = min_length_direct(labels, assignment, i + 1);
    for (std::size_t x : reach[i - j]) {
      if (!span.assigned()) {
        if (std::max(n, x + 1) + rest <= horizon) return true;
      } else if (x + span.length > n &&
                 std::equal(plan.begin() + x, plan.begin() + n, plan.begin() + span.start) &&
                 x + span.length + rest <= horizon) {
        return true;
      }
    }
    if (span.assigned() && i == j) return false;  // pinned: it must be the one in progress
  }
  return reach[length - j].count(n) > 0;
}

std::vector<Span> random_assignment(Rng& rng, std::size_t labels, std::size_t plan_length) {
  std::vector<Span> assignment(labels);
  for (Span& span : assignment) {
    if (plan_length == 0 || uniform_unit(rng) < 0.4) continue;
    const std::size_t length = 1 + uniform_index(rng, std::min<std::size_t>(plan_length, 4));
    span = Span{static_cast<std::uint32_t>(uniform_index(rng, plan_length - length + 1)),
                static_cast<std::uint32_t>(length)};
  }
  return assignment;
}

std::string describe(const std::vector<std::string>& sketch, const std::vector<Action>& plan,
                     const std::vector<Span>& assignment) {
  std::string text = "sketch";
  for (const std::string& label : sketch) text += " " + label;
  text += ", plan ";
  for (Action a : plan) text += std::to_string(a);
  text += ", M";
  for (const Span& span : assignment) text += " [" + std::to_string(span.start) + "+" + std::to_string(span.length) + "]";
  return text;
}

}  // namespace

TEST_CASE("fits_horizon and tile agree with a direct reachability over (element, position)") {
  Rng rng = make_rng(5, 0x616c);
  // Cases the check cannot settle from the open element alone (it cannot
  // still be in progress), by their answer.
  long long beyond_true = 0, beyond_false = 0, tiles_feasible = 0, tiles_with_runs = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    const std::size_t label_count = 1 + uniform_index(rng, 3);
    const std::uint32_t sketch_length = 1 + static_cast<std::uint32_t>(uniform_index(rng, 10));
    std::vector<std::string> sketch;
    for (std::uint32_t i = 0; i < sketch_length; ++i) sketch.push_back("b" + std::to_string(uniform_index(rng, label_count)));
    const SketchLabels labels(sketch);
    const std::size_t horizon = sketch_length + uniform_index(rng, 3 * sketch_length + 4);
    // Two actions only: the plan repeats itself a lot, so runs of assigned
    // elements occur in many places.
    PlanRepeatIndex plan;
    std::vector<Action> actions;
    std::vector<std::uint64_t> stamps;
    const std::size_t plan_length = 1 + uniform_index(rng, horizon);
    for (std::size_t k = 0; k < plan_length; ++k) actions.push_back(static_cast<Action>(uniform_index(rng, 2)));
    auto grow_to = [&](std::size_t n) {
      while (plan.size() < n) {
        plan.push(actions[plan.size()]);
        stamps.push_back(plan.size());
      }
    };
    grow_to(plan_length);
    const AlignmentFitter fitter(labels, plan, stamps, horizon);
    // Assigned sequences come from before the anchor, as a hypothesis's do.
    std::size_t s = uniform_index(rng, plan_length + 1);
    const std::vector<Span> assignment = random_assignment(rng, labels.names.size(), s);

    // Tiling of a random stretch by a random run of elements.
    const std::uint32_t from = static_cast<std::uint32_t>(uniform_index(rng, sketch_length + 1));
    const std::uint32_t to = from + static_cast<std::uint32_t>(uniform_index(rng, sketch_length + 1 - from));
    const std::size_t x0 = uniform_index(rng, plan_length + 1);
    const std::size_t x1 = x0 + uniform_index(rng, plan_length + 1 - x0);
    const bool tile_expected = reachable(labels, assignment, actions, from, to, x0, x1).back().count(x1) > 0;
    INFO("trial " << trial << ": " << describe(sketch, actions, assignment) << ", tile " << from << ".." << to << " over "
                  << x0 << ".." << x1);
    REQUIRE(fitter.tile(assignment, from, to, x0, x1).feasible == tile_expected);
    tiles_feasible += tile_expected;
    tiles_with_runs += tile_expected && to - from >= 3;

    // The horizon check from an anchor, as the tracker calls it: with the
    // plan growing one action at a time from the anchor on, after walking
    // the assigned elements the plan completes, with one walk cache carried
    // along (and a fresh one, which must give the same answer).
    std::uint32_t j = static_cast<std::uint32_t>(uniform_index(rng, sketch_length + 1));
    while (plan.size() > s) {
      plan.pop();
      stamps.pop_back();
    }
    HorizonWalk walk;
    for (std::size_t n = s; n <= plan_length; ++n) {
      grow_to(n);
      if (!fitter.walk_assigned(assignment, j, s, n)) break;
      const bool expected = fits_direct(labels, assignment, actions, j, s, n, horizon);
      INFO("trial " << trial << ": " << describe(sketch, actions, assignment) << ", H = " << horizon << ", element " << j
                    << " from " << s << ", n = " << n);
      HorizonWalk fresh;
      REQUIRE(fitter.fits_horizon(assignment, j, s, n, walk) == expected);
      REQUIRE(fitter.fits_horizon(assignment, j, s, n, fresh) == expected);
      const bool open = j < sketch_length && !assignment[labels.of_element[j]].assigned();
      if (open && std::max(n, s + 1) + min_length_direct(labels, assignment, j + 1) > horizon) {
        (expected ? beyond_true : beyond_false) += 1;
      }
    }
  }
  // The cases were not all of one kind.
  INFO("beyond " << beyond_true << " / " << beyond_false << ", tiles " << tiles_feasible << " / " << tiles_with_runs);
  CHECK(beyond_true > 100);
  CHECK(beyond_false > 100);
  CHECK(tiles_feasible > 200);
  CHECK(tiles_with_runs > 50);
}

TEST_CASE("The horizon check requires the last run to end at the plan's end with every open element non-empty") {
  // Sketch (x a y b), x and y unassigned, a = f and b = e f taken from the
  // plan's start; x opens at position 3 and the procedure has H actions. At
  // the plan's end neither y nor b can still be in progress within H, so the
  // sketch fits only if b ends exactly at the end with y non-empty before it.
  constexpr Action e = 0, f = 1;
  const SketchLabels labels({"x", "a", "y", "b"});
  const std::vector<Span> assignment = {Span{}, Span{0, 1}, Span{}, Span{1, 2}};
  auto fits = [&](const std::vector<Action>& actions, std::size_t horizon) {
    PlanRepeatIndex plan;
    std::vector<std::uint64_t> stamps;
    for (Action a : actions) {
      plan.push(a);
      stamps.push_back(stamps.size() + 1);
    }
    const AlignmentFitter fitter(labels, plan, stamps, horizon);
    HorizonWalk walk;
    return fitter.fits_horizon(assignment, 0, 3, actions.size(), walk);
  };
  // f e f | e f e f: x = e, a = f, and b = e f ends the plan, but then y is
  // empty; a later a (the last f) leaves no room for b.
  CHECK_FALSE(fits({f, e, f, e, f, e, f}, 8));
  // f e f | e f e e f: x = e, a = f, y = e, b = e f.
  CHECK(fits({f, e, f, e, f, e, e, f}, 9));
}

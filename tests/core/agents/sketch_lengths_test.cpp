// Exact cover's length solver (src/core/agents/sketch_lengths.h): worked
// systems, and random small systems against brute force over every value.
#include <catch2/catch.hpp>

#include <functional>
#include <vector>

#include "core/agents/sketch_lengths.h"
#include "plots/rng.h"

using namespace plots;
using namespace plots::detail;

namespace {

struct Equation {
  std::vector<std::pair<std::uint32_t, std::int64_t>> terms;  // (unknown, coefficient)
  std::int64_t total = 0;
};

Equation equation(std::vector<std::pair<std::uint32_t, std::int64_t>> terms, std::int64_t total) {
  return Equation{std::move(terms), total};
}

LengthAnswer solve_lengths(const std::vector<Equation>& equations, const std::vector<std::int64_t>& at_least,
                           std::size_t node_budget = 4096) {
  // Built into one reused system, as the fitter does, so leftovers of an
  // earlier system would show.
  static LengthSystem system;
  system.clear();
  for (std::int64_t bound : at_least) system.add_unknown(bound);
  for (const Equation& e : equations) {
    system.add_equation(e.total);
    for (const auto& [unknown, coefficient] : e.terms) system.add_term(unknown, coefficient);
  }
  return system.solve(node_budget);
}

// Whether some x_u in [at_least[u], limit] satisfies every equation.
bool brute_force(const std::vector<Equation>& equations, const std::vector<std::int64_t>& at_least,
                 std::int64_t limit) {
  std::vector<std::int64_t> x(at_least.size(), 0);
  std::function<bool(std::size_t)> next = [&](std::size_t u) {
    if (u == x.size()) {
      for (const Equation& e : equations) {
        std::int64_t sum = 0;
        for (const auto& [unknown, coefficient] : e.terms) sum += coefficient * x[unknown];
        if (sum != e.total) return false;
      }
      return true;
    }
    for (x[u] = at_least[u]; x[u] <= limit; ++x[u]) {
      if (next(u + 1)) return true;
    }
    return false;
  };
  return next(0);
}

}  // namespace

TEST_CASE("Exact cover: one length per label decides whether a sketch can cover the demonstration") {
  SECTION("(a b c d) x 3 over 36 actions: the lengths can sum to 12, so it covers") {
    CHECK(solve_lengths({equation({{0, 3}, {1, 3}, {2, 3}, {3, 3}}, 36)}, {1, 1, 1, 1}) == LengthAnswer::solvable);
  }
  SECTION("b1 = 1 action and b2 b3 b4 in 3 actions leave 8 of 36: three times 4 labels cannot make it") {
    // The rest b2 b3 b4 b1 b2 b3 b4 from step 5 with b1 = 1: 2 (x2 + x3 + x4)
    // = 31 - 1, and the gap: x2 + x3 + x4 = 3.
    CHECK(solve_lengths({equation({{0, 2}, {1, 2}, {2, 2}}, 30), equation({{0, 1}, {1, 1}, {2, 1}}, 3)}, {1, 1, 1}) ==
          LengthAnswer::unsolvable);
  }
  SECTION("the gcd of the coefficients must divide the total") {
    CHECK(solve_lengths({equation({{0, 3}, {1, 6}}, 10)}, {1, 1}) == LengthAnswer::unsolvable);
    CHECK(solve_lengths({equation({{0, 3}, {1, 6}}, 12)}, {1, 1}) == LengthAnswer::solvable);
  }
  SECTION("lower bounds count: a label already 3 long cannot share 3 actions with another") {
    CHECK(solve_lengths({equation({{0, 1}, {1, 1}}, 3)}, {3, 1}) == LengthAnswer::unsolvable);
    CHECK(solve_lengths({equation({{0, 1}, {1, 1}}, 4)}, {3, 1}) == LengthAnswer::solvable);
  }
  SECTION("tied equations: x + y = 5 and 2x + y = 7 have x = 2, y = 3; 2x + y = 11 would need y < 1") {
    CHECK(solve_lengths({equation({{0, 1}, {1, 1}}, 5), equation({{0, 2}, {1, 1}}, 7)}, {1, 1}) ==
          LengthAnswer::solvable);
    CHECK(solve_lengths({equation({{0, 1}, {1, 1}}, 5), equation({{0, 2}, {1, 1}}, 11)}, {1, 1}) ==
          LengthAnswer::unsolvable);
  }
  SECTION("an equation without unknowns holds only if its total is 0") {
    CHECK(solve_lengths({equation({}, 0)}, {}) == LengthAnswer::solvable);
    CHECK(solve_lengths({equation({}, 2)}, {}) == LengthAnswer::unsolvable);
  }
  SECTION("out of budget it says undecided, never unsolvable") {
    // Solvable only at x0 = 7 (21 + 2 + 2 = 25), after trying 0..6 first.
    const std::vector<Equation> system = {equation({{0, 3}, {1, 2}, {2, 2}}, 25), equation({{1, 1}, {2, 1}}, 2)};
    CHECK(solve_lengths(system, {1, 1, 1}) == LengthAnswer::solvable);
    CHECK(solve_lengths(system, {1, 1, 1}, 2) == LengthAnswer::undecided);
  }
}

TEST_CASE("Exact cover's solver agrees with brute force on random small systems") {
  Rng rng = make_rng(16, 0);
  int solvable = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const std::size_t unknowns = 1 + uniform_index(rng, 4);
    const std::size_t count = 1 + uniform_index(rng, 3);
    std::vector<std::int64_t> at_least(unknowns);
    for (std::int64_t& bound : at_least) bound = 1 + static_cast<std::int64_t>(uniform_index(rng, 3));
    std::vector<Equation> system;
    for (std::size_t e = 0; e < count; ++e) {
      Equation eq;
      for (std::uint32_t u = 0; u < unknowns; ++u) {
        if (uniform_index(rng, 3) != 0) eq.terms.emplace_back(u, 1 + static_cast<std::int64_t>(uniform_index(rng, 3)));
      }
      eq.total = static_cast<std::int64_t>(uniform_index(rng, 30));
      system.push_back(eq);
    }
    // Every total is below 30 and every coefficient at least 1, so no
    // solution has a value above 30.
    const bool expected = brute_force(system, at_least, 30);
    const LengthAnswer answer = solve_lengths(system, at_least, 1000000);
    INFO("trial " << trial);
    REQUIRE(answer != LengthAnswer::undecided);
    CHECK((answer == LengthAnswer::solvable) == expected);
    solvable += expected ? 1 : 0;
  }
  // Both answers occur often enough for the comparison to mean something.
  CHECK(solvable > 300);
  CHECK(solvable < 2700);
}

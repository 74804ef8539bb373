// Private to PLOTS-Sketch (src/core/agents/): whether one length per
// unassigned label can make a hypothesis's alignment cover the whole
// demonstration. Every instance of a label is the same action sequence (the
// model behind M), so its instances all have the same length; stretches of
// sketch elements that must exactly cover known plan ranges (a hypothesis's
// gaps, the rest of the sketch after its anchor up to the horizon) are then
// linear equations in those lengths. The alignment fitter builds the system
// (AlignmentFitter::covers_exactly); this file only solves it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace plots::detail {

enum class LengthAnswer { solvable, unsolvable, undecided };

// Equations sum over unknowns u of coefficient(u) * x_u = total, in
// positive integers x_u >= their lower bound. Built term by term and
// solved in place; clear() keeps the storage, so a system rebuilt at every
// step allocates nothing once it has grown to its largest size.
class LengthSystem {
 public:
  void clear();
  // A new unknown x_u >= at_least (at least 1); returns u.
  std::uint32_t add_unknown(std::int64_t at_least);
  // Starts an equation; the terms added next belong to it.
  void add_equation(std::int64_t total);
  // coefficient > 0; an unknown appears at most once per equation.
  void add_term(std::uint32_t unknown, std::int64_t coefficient);

  // Whether positive integers satisfy every equation. The search fixes one
  // unknown after another (those in most equations first), taking a value
  // an equation forces when it is the last unknown left there and pruning
  // on signs and on the gcd of each equation's open coefficients; after
  // `node_budget` values tried it gives up with `undecided`, which callers
  // take as solvable, so a hard system only costs the pruning it could have
  // done. With a budget of 0 only the signs and gcds of the whole system
  // are checked.
  LengthAnswer solve(std::size_t node_budget = 4096);

 private:
  struct Term {
    std::uint32_t equation;
    std::int64_t coefficient;
    std::uint32_t index;  // its place among its equation's terms, in search order
  };
  bool search(std::size_t place);

  // The system as built.
  std::vector<std::int64_t> at_least_;                            // by unknown
  std::vector<std::int64_t> total_;                               // by equation
  std::vector<std::uint32_t> first_term_;                         // by equation, into terms_ (one past: size)
  std::vector<std::pair<std::uint32_t, std::int64_t>> terms_;     // (unknown, coefficient)
  // The search's state.
  std::vector<std::int64_t> rest_;          // by equation: what its open terms must still sum to
  std::vector<std::uint32_t> order_;        // unknowns in search order
  std::vector<std::uint32_t> place_of_;     // by unknown: its place in order_
  std::vector<std::uint32_t> uses_;         // by unknown: equations it appears in
  std::vector<std::int64_t> largest_;       // by unknown: its largest coefficient
  std::vector<std::pair<std::uint32_t, std::int64_t>> sorted_;  // by equation, its (place, coefficient) in place order
  std::vector<std::int64_t> open_gcd_;      // parallel to sorted_ plus one per equation: gcd of the terms from here on
  std::vector<std::uint32_t> last_place_;   // by equation: the place of its last unknown
  std::vector<std::uint32_t> first_of_place_;  // by place, into by_place_ (one past: size)
  std::vector<Term> by_place_;              // every term, grouped by its unknown's place
  std::vector<std::uint32_t> next_slot_;    // by place: where its next term goes while grouping
  std::size_t budget_ = 0;
  std::size_t nodes_ = 0;
  bool out_of_budget_ = false;
};

}  // namespace plots::detail

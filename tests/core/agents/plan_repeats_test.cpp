// PlanRepeatIndex against brute force: every query, after every push and pop
// of random plans over small alphabets (where repeats are frequent and long,
// and hash-bucket sharing is exercised), must give exactly what a direct
// scan of the plan gives.
#include <catch2/catch.hpp>

#include <algorithm>
#include <vector>

#include "plots/internal/plan_repeats.h"
#include "plots/rng.h"

using namespace plots;

namespace {

constexpr std::size_t npos = PlanRepeatIndex::npos;

bool same_direct(const std::vector<Action>& p, std::size_t x, std::size_t y, std::size_t length) {
  return std::equal(p.begin() + static_cast<std::ptrdiff_t>(x), p.begin() + static_cast<std::ptrdiff_t>(x + length),
                    p.begin() + static_cast<std::ptrdiff_t>(y));
}

std::size_t suffix_match_direct(const std::vector<Action>& p, std::size_t x) {
  const std::size_t n = p.size();
  std::size_t length = 0;
  while (length < x && p[x - 1 - length] == p[n - 1 - length]) ++length;
  return length;
}

// Checks every query of `index` against the plan `p` it should hold.
void check_queries(const PlanRepeatIndex& index, const std::vector<Action>& p, Rng& rng) {
  const std::size_t n = p.size();
  REQUIRE(index.plan() == p);
  for (std::size_t x = 0; x <= n; ++x) REQUIRE(index.suffix_match(x) == suffix_match_direct(p, x));
  for (int trial = 0; trial < 20 && n > 0; ++trial) {
    const std::size_t length = 1 + uniform_index(rng, n);
    const std::size_t x = uniform_index(rng, n - length + 1);
    const std::size_t y = uniform_index(rng, n - length + 1);
    REQUIRE(index.same(x, y, length) == same_direct(p, x, y, length));
  }
  if (n == 0) return;
  for (int trial = 0; trial < 20; ++trial) {
    const std::size_t length = 1 + uniform_index(rng, std::min<std::size_t>(n, 9));
    const std::size_t from = uniform_index(rng, n + 1);
    const std::size_t to = from + uniform_index(rng, n + 1 - from);
    std::size_t expected = npos;
    for (std::size_t x = std::max(from, length); x < to; ++x) {
      if (suffix_match_direct(p, x) >= length) {
        expected = x;
        break;
      }
    }
    REQUIRE(index.next_suffix_occurrence(length, from, to) == expected);

    std::size_t longest = 0;
    for (std::size_t x = from; x < to; ++x) longest = std::max(longest, suffix_match_direct(p, x));
    REQUIRE(index.longest_suffix_ending_in(from, to) == longest);

    const std::size_t start = uniform_index(rng, n);
    const std::size_t min_length = 1 + uniform_index(rng, 6);
    const std::size_t max_length = min_length + uniform_index(rng, n);
    expected = npos;
    for (std::size_t l = min_length; l <= max_length && start + l < n; ++l) {
      if (same_direct(p, start, n - l, l)) {
        expected = l;
        break;
      }
    }
    REQUIRE(index.next_suffix_starting_at(start, min_length, max_length) == expected);

    const std::size_t span = 1 + uniform_index(rng, std::min<std::size_t>(n, 7));
    const std::size_t span_start = uniform_index(rng, n - span + 1);
    const std::size_t search_from = uniform_index(rng, n + 1);
    expected = npos;
    for (std::size_t z = search_from; z + span <= n; ++z) {
      if (same_direct(p, span_start, z, span)) {
        expected = z;
        break;
      }
    }
    REQUIRE(index.next_occurrence(span_start, span, search_from) == expected);
    // Bounded: the same answer if it lies before the bound, npos otherwise.
    const std::size_t search_to = uniform_index(rng, n + 2);
    REQUIRE(index.next_occurrence(span_start, span, search_from, search_to) ==
            (expected != npos && expected < search_to ? expected : npos));

    // Every end of an arbitrary short sequence is in its list, and every
    // entry that holds it is one.
    const std::size_t gram = 1 + uniform_index(rng, std::min(n, PlanRepeatIndex::kGramLength));
    std::vector<Action> sequence(gram);
    for (Action& action : sequence) action = static_cast<Action>(uniform_index(rng, 3));
    if (uniform_unit(rng) < 0.5) {
      const std::size_t at = uniform_index(rng, n - gram + 1);
      std::copy(p.begin() + static_cast<std::ptrdiff_t>(at), p.begin() + static_cast<std::ptrdiff_t>(at + gram),
                sequence.begin());
    }
    std::vector<std::uint32_t> ends_direct;
    for (std::size_t end = gram; end <= n; ++end) {
      if (std::equal(sequence.begin(), sequence.end(), p.begin() + static_cast<std::ptrdiff_t>(end - gram))) {
        ends_direct.push_back(static_cast<std::uint32_t>(end));
      }
    }
    const std::vector<std::uint32_t>* ends = index.ends_of_sequence(sequence.data(), gram);
    std::vector<std::uint32_t> ends_found;
    for (std::uint32_t end : ends == nullptr ? std::vector<std::uint32_t>{} : *ends) {
      if (std::equal(sequence.begin(), sequence.end(), p.begin() + static_cast<std::ptrdiff_t>(end - gram))) {
        ends_found.push_back(end);
      }
    }
    REQUIRE(ends_found == ends_direct);
  }
  std::size_t nonoverlapping = 0;
  for (std::size_t x = 1; x < n; ++x) nonoverlapping = std::max(nonoverlapping, std::min(suffix_match_direct(p, x), n - x));
  REQUIRE(index.longest_nonoverlapping_repeat() == nonoverlapping);
}

}  // namespace

TEST_CASE("PlanRepeatIndex answers every query as a direct scan does, through pushes and pops") {
  for (int actions : {2, 3, 5}) {
    Rng rng = make_rng(static_cast<std::uint64_t>(actions), 0x7265);
    PlanRepeatIndex index;
    std::vector<Action> plan;
    // A periodic stretch makes long repeats (above kGramLength), random
    // actions short ones; pops come in runs, like backtracks.
    const std::vector<Action> period = {0, 1, 1, 0, static_cast<Action>(actions - 1), 1};
    for (int op = 0; op < 600; ++op) {
      const bool pop = !plan.empty() && (plan.size() >= 150 || uniform_unit(rng) < 0.25);
      if (pop) {
        const std::size_t run = 1 + uniform_index(rng, std::min<std::size_t>(plan.size(), 4));
        for (std::size_t k = 0; k < run; ++k) {
          plan.pop_back();
          index.pop();
        }
      } else {
        const Action action = uniform_unit(rng) < 0.6 ? period[plan.size() % period.size()]
                                                      : static_cast<Action>(uniform_index(rng, static_cast<std::size_t>(actions)));
        plan.push_back(action);
        index.push(action);
      }
      // Queries are skipped on some steps so that the index also has to
      // catch up over several pushes at once.
      if (op % 3 != 1) check_queries(index, plan, rng);
    }
  }
}

TEST_CASE("PlanRepeatIndex answers as a direct scan does on a periodic plan, where agreements run long") {
  // suffix_match counts short agreements directly and looks long ones up;
  // a plan of period 6 with one break makes agreements of every length up
  // to the plan's.
  Rng rng = make_rng(6, 0x7065);
  PlanRepeatIndex index;
  std::vector<Action> plan;
  const std::vector<Action> period = {0, 1, 1, 0, 2, 1};
  for (std::size_t i = 0; i < 220; ++i) {
    const Action action = i == 40 ? 2 : period[i % period.size()];
    plan.push_back(action);
    index.push(action);
    if (i % 7 == 0 || i > 200) check_queries(index, plan, rng);
  }
}

TEST_CASE("RepeatedSuffixes answers as a direct scan does, through pushes and pops") {
  // The same kind of plans as above, including long periodic stretches
  // (long suffix-link chains, clones) and runs of pops that undo clones.
  for (int actions : {1, 2, 3, 5}) {
    INFO("actions " << actions);
    Rng rng = make_rng(static_cast<std::uint64_t>(actions), 0x7375);
    RepeatedSuffixes suffixes;
    std::vector<Action> plan;
    const std::vector<Action> period = {0, 1, 1, 0, static_cast<Action>(actions - 1), 1};
    for (int op = 0; op < 1500; ++op) {
      const bool pop = !plan.empty() && (plan.size() >= 200 || uniform_unit(rng) < 0.3);
      if (pop) {
        const std::size_t run = 1 + uniform_index(rng, std::min<std::size_t>(plan.size(), 6));
        for (std::size_t k = 0; k < run; ++k) {
          plan.pop_back();
          suffixes.pop();
        }
      } else {
        Action action = uniform_unit(rng) < 0.6 ? period[plan.size() % period.size()]
                                                : static_cast<Action>(uniform_index(rng, static_cast<std::size_t>(actions)));
        action = std::min(action, static_cast<Action>(actions - 1));
        plan.push_back(action);
        suffixes.push(action);
      }
      const std::size_t n = plan.size();
      REQUIRE(suffixes.size() == n);
      std::size_t repeated = 0;
      std::size_t nonoverlapping = 0;
      for (std::size_t x = 1; x < n; ++x) {
        repeated = std::max(repeated, suffix_match_direct(plan, x));
        nonoverlapping = std::max(nonoverlapping, std::min(suffix_match_direct(plan, x), n - x));
      }
      REQUIRE(suffixes.longest_repeated_suffix() == repeated);
      REQUIRE(suffixes.longest_nonoverlapping_repeat() == nonoverlapping);
    }
    suffixes.clear();
    REQUIRE(suffixes.size() == 0);
    REQUIRE(suffixes.longest_repeated_suffix() == 0);
  }
}

TEST_CASE("PlanRepeatIndex for comparisons only compares as the full index does") {
  Rng rng = make_rng(3, 0x636f);
  PlanRepeatIndex full;
  PlanRepeatIndex comparisons(PlanRepeatIndex::Lookups::comparisons_only);
  std::vector<Action> plan;
  for (int op = 0; op < 800; ++op) {
    if (!plan.empty() && uniform_unit(rng) < 0.3) {
      plan.pop_back();
      full.pop();
      comparisons.pop();
    } else {
      const auto action = static_cast<Action>(uniform_index(rng, 3));
      plan.push_back(action);
      full.push(action);
      comparisons.push(action);
    }
    REQUIRE(comparisons.plan() == plan);
    const std::size_t n = plan.size();
    for (int trial = 0; trial < 10 && n > 0; ++trial) {
      const std::size_t length = 1 + uniform_index(rng, n);
      const std::size_t x = uniform_index(rng, n - length + 1);
      const std::size_t y = uniform_index(rng, n - length + 1);
      REQUIRE(comparisons.same(x, y, length) == same_direct(plan, x, y, length));
    }
  }
}

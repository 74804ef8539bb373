// PLOTS-NoSketch's table of repeated subsequences and BPSOSA's oracle
// suggestions, driven without an environment.
#include <catch2/catch.hpp>

#include <algorithm>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "plots/agents/nosketch.h"
#include "plots/agents/oracle.h"
#include "plots/errors.h"

using namespace plots;

namespace {
constexpr Action e = 0, f = 1, g = 2;
}

TEST_CASE("NoSketch counts the repeats that end at the plan's end, without overlaps") {
  RepeatedSubsequences table;
  for (Action a : {e, f, e, f, e}) table.extend(a);
  // (e f e f e): e occurs 3 times; e f, f e and f twice each. f e f and
  // longer ones only overlap themselves.
  const std::vector<RepeatedSubsequences::Subtask> subtasks = table.subtasks();
  REQUIRE(subtasks.size() == 4);
  CHECK(subtasks[0].actions == std::vector<Action>{e});
  CHECK(subtasks[0].repeats == 3);
  // Same count: the longer first, then the one found earlier.
  CHECK(subtasks[1].actions == std::vector<Action>{e, f});
  CHECK(subtasks[1].found_at == 4);
  CHECK(subtasks[2].actions == std::vector<Action>{f, e});
  CHECK(subtasks[2].found_at == 5);
  CHECK(subtasks[3].actions == std::vector<Action>{f});
  for (std::size_t k = 1; k < 4; ++k) CHECK(subtasks[k].repeats == 2);
  // The plan ends with e: only e f is aligned inside (after its e); single
  // actions and f e are not.
  CHECK_FALSE(subtasks[0].prediction.has_value());
  CHECK(subtasks[1].prediction == f);
  CHECK_FALSE(subtasks[2].prediction.has_value());
  CHECK(table.suggest({}) == f);
  CHECK_FALSE(table.suggest({false, true, false}).has_value());
}

TEST_CASE("NoSketch consults subtasks by repeat count") {
  RepeatedSubsequences table;
  // e g appears 3 times, e f twice: after a final e, g is tried before f.
  for (Action a : {e, g, e, f, e, g, e, f, e, g, e}) table.extend(a);
  CHECK(table.suggest({}) == g);
  CHECK(table.suggest({false, false, true}) == f);
}

TEST_CASE("NoSketch backtracking restores the counts of the shorter plan") {
  RepeatedSubsequences table;
  for (Action a : {e, f, e, f}) table.extend(a);
  const auto before = table.subtasks();
  table.extend(e);
  table.extend(f);
  table.backtrack();
  table.backtrack();
  const auto after = table.subtasks();
  REQUIRE(after.size() == before.size());
  for (std::size_t k = 0; k < after.size(); ++k) {
    CHECK(after[k].actions == before[k].actions);
    CHECK(after[k].repeats == before[k].repeats);
    CHECK(after[k].prediction == before[k].prediction);
  }
  CHECK_THROWS_AS([] {
    RepeatedSubsequences empty;
    empty.backtrack();
  }(), Error);
}

namespace {

// The table's definition, computed directly: after every extension, each
// suffix of the plan that also occurs earlier without overlapping it gains
// a repeat (or is entered with 2); a backtrack undoes the last extension.
// Kept in the consultation order: more repeats, longer, entered earlier.
struct ReferenceTable {
  struct Row {
    std::vector<Action> actions;
    std::size_t repeats;
    std::size_t found_at;
  };
  std::vector<Action> plan;
  std::vector<Row> rows;  // in the order entered
  std::vector<std::vector<Row>> before;  // rows before each extension

  void extend(Action action) {
    before.push_back(rows);
    plan.push_back(action);
    const std::size_t n = plan.size();
    for (std::size_t length = 1; 2 * length <= n; ++length) {
      bool earlier = false;
      for (std::size_t end = length; end + length <= n && !earlier; ++end) {
        earlier = std::equal(plan.begin() + static_cast<std::ptrdiff_t>(end - length),
                             plan.begin() + static_cast<std::ptrdiff_t>(end),
                             plan.end() - static_cast<std::ptrdiff_t>(length));
      }
      if (!earlier) continue;
      const std::vector<Action> suffix(plan.end() - static_cast<std::ptrdiff_t>(length), plan.end());
      auto row = std::find_if(rows.begin(), rows.end(), [&](const Row& r) { return r.actions == suffix; });
      if (row == rows.end()) {
        rows.push_back(Row{suffix, 2, n});
      } else {
        ++row->repeats;
      }
    }
  }
  void backtrack() {
    plan.pop_back();
    rows = before.back();
    before.pop_back();
  }
  std::vector<Row> ordered() const {
    std::vector<Row> result = rows;
    std::stable_sort(result.begin(), result.end(), [](const Row& x, const Row& y) {
      if (x.repeats != y.repeats) return x.repeats > y.repeats;
      return x.actions.size() > y.actions.size();
    });
    return result;
  }
};

}  // namespace

TEST_CASE("NoSketch's table matches its definition over random extensions and backtracks") {
  // Actions appear in growing numbers (the table widens its links as a
  // larger action shows up), and the plan alternates between repetitive
  // stretches, which make long repeats, and random ones.
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 random(seed);
    RepeatedSubsequences table;
    ReferenceTable reference;
    for (int move = 0; move < 300; ++move) {
      const int largest = 1 + move / 40;
      if (!reference.plan.empty() && random() % 4 == 0) {
        table.backtrack();
        reference.backtrack();
      } else {
        const bool repetitive = (move / 25) % 2 == 0 && reference.plan.size() >= 3;
        const Action action = repetitive ? reference.plan[reference.plan.size() - 3]
                                         : static_cast<Action>(random() % static_cast<std::uint64_t>(largest + 1));
        table.extend(action);
        reference.extend(action);
      }
      const std::vector<RepeatedSubsequences::Subtask> subtasks = table.subtasks();
      const std::vector<ReferenceTable::Row> expected = reference.ordered();
      REQUIRE(subtasks.size() == expected.size());
      for (std::size_t k = 0; k < expected.size(); ++k) {
        INFO("seed " << seed << ", move " << move << ", subtask " << k);
        REQUIRE(subtasks[k].actions == expected[k].actions);
        REQUIRE(subtasks[k].repeats == expected[k].repeats);
        REQUIRE(subtasks[k].found_at == expected[k].found_at);
      }
    }
  }
}

TEST_CASE("NoSketch's suggestions follow its consultation order over long runs") {
  // Long enough for the table to keep only the top of its order sorted
  // (the rest by count, sorted when a suggestion reads that far), with
  // suggestions that stop early and others that read to the end.
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    std::mt19937_64 random(seed);
    RepeatedSubsequences table;
    for (int move = 0; move < 2500; ++move) {
      if (!table.plan().empty() && random() % 5 == 0) {
        table.backtrack();
      } else {
        const std::vector<Action>& plan = table.plan();
        const bool repetitive = (move / 200) % 2 == 0 && plan.size() >= 7;
        table.extend(repetitive ? plan[plan.size() - 7] : static_cast<Action>(random() % 4));
      }
      const std::vector<RepeatedSubsequences::Subtask> subtasks = table.subtasks();
      // Most suggestions need a prediction or two; in alternate stretches
      // every 16th reads all of them.
      const bool read_all = (move / 600) % 2 == 1 && move % 16 == 0;
      const std::size_t failures = read_all ? 4 : random() % 2;
      std::vector<bool> failed(4, false);
      for (std::size_t tried = 0; tried <= failures; ++tried) {
        std::optional<Action> expected;
        for (const RepeatedSubsequences::Subtask& subtask : subtasks) {
          if (subtask.prediction && !failed[static_cast<std::size_t>(*subtask.prediction)]) {
            expected = subtask.prediction;
            break;
          }
        }
        INFO("seed " << seed << ", move " << move << ", try " << tried);
        REQUIRE(table.suggest(failed) == expected);
        if (!expected) break;
        failed[static_cast<std::size_t>(*expected)] = true;
      }
    }
  }
}

namespace {
Task oracle_task() {
  Task task;
  task.num_actions = 3;
  task.horizon = 7;
  task.structure.sketch = std::vector<std::string>{"A", "B", "A", "A"};
  task.structure.alignment = std::vector<std::size_t>{0, 2, 3, 5};
  task.demo_source = "demos/oracle.json";
  return task;
}
}  // namespace

TEST_CASE("The oracle repeats the first instance of a label at the same offset") {
  OracleAlignment oracle;
  oracle.start(oracle_task());
  Rng rng = make_rng(1, kAgentStream);
  // A = [0, 2), B = [2, 3), A = [3, 5), A = [5, 7).
  CHECK_FALSE(oracle.suggest({}, {}, rng).has_value());            // first A: nothing learned yet
  CHECK(oracle.suggest({g, f, e}, {}, rng) == g);  // the second A starts like the first
  CHECK(oracle.suggest({g, f, e, g}, {}, rng) == f);
  CHECK_FALSE(oracle.suggest({g, f}, {}, rng).has_value());        // B's first instance
  // If the first instance's action already failed, an earlier instance
  // that differs (possible only with a wrong alignment) is tried next.
  CHECK(oracle.suggest({g, f, e, e, f}, {false, false, true}, rng) == e);
  CHECK_FALSE(oracle.suggest({g, f, e, g, f}, {false, false, true}, rng).has_value());
}

TEST_CASE("The oracle refuses a demo without an alignment, naming it") {
  Task task = oracle_task();
  task.structure.alignment.reset();
  OracleAlignment oracle;
  try {
    oracle.start(task);
    FAIL("start() accepted a task without an alignment");
  } catch (const InputError& error) {
    CHECK(std::string(error.what()).find("demos/oracle.json") != std::string::npos);
    CHECK(std::string(error.what()).find("alignment") != std::string::npos);
  }
  task.structure.sketch.reset();
  CHECK_THROWS_AS(oracle.start(task), InputError);
}

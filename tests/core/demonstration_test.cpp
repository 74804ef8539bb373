// The demonstration loader refuses bad input with a message naming the file,
// the field and the position, and round-trips what it writes.
#include <catch2/catch.hpp>

#include <fstream>

#include "plots/domains/synthetic_chain.h"
#include "support/test_support.h"

using namespace plots;

namespace {

// The InputError message for `json`, or "" if it was accepted.
std::string rejection(const std::string& json) {
  try {
    parse_demonstration(json, "demo.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const char* const kGood = R"({"environment": "chain", "sketch": ["b1", "b2"], "alignment": [0, 2],
                              "observations": [[0], [1], [2], [3]]})";

}  // namespace

TEST_CASE("A well-formed demonstration parses, initial observation included") {
  const Demonstration demo = parse_demonstration(kGood, "demo.json");
  CHECK(demo.environment == "chain");
  CHECK(demo.observations.size() == 4);
  CHECK(demo.horizon() == 3);
  CHECK(*demo.sketch() == std::vector<std::string>{"b1", "b2"});
  CHECK(*demo.alignment() == std::vector<std::size_t>{0, 2});
}

TEST_CASE("Bad demonstrations are refused with file, field and position") {
  using Catch::Contains;
  CHECK_THAT(rejection("{\"environment\": \"chain\", \"observations\": [[0], [1]"), Contains("demo.json") && Contains("malformed JSON"));
  CHECK_THAT(rejection("[1, 2]"), Contains("must be an object"));
  CHECK_THAT(rejection(R"({"environment": "chain", "observations": [[0], [1e999]]})"),
             Contains("demo.json: field 'observations[1][0]' at byte") && Contains("beyond the range of a double"));
  CHECK_THAT(rejection(R"({"observations": [[0], [1]]})"), Contains("'environment' is missing"));
  CHECK_THAT(rejection(R"({"environment": 3, "observations": [[0], [1]]})"), Contains("'environment' must be a string, found integer"));
  CHECK_THAT(rejection(R"({"environment": "chain"})"), Contains("'observations' is missing"));
  CHECK_THAT(rejection(R"({"environment": "chain", "observations": []})"), Contains("'observations' is empty"));
  CHECK_THAT(rejection(R"({"environment": "chain", "observations": [[0]]})"), Contains("only the initial observation"));
  CHECK_THAT(rejection(R"({"environment": "chain", "observations": [[0], 1]})"), Contains("'observations[1]' must be an array"));
  CHECK_THAT(rejection(R"({"environment": "chain", "observations": [[0], [1, 2]]})"), Contains("'observations[1]' has 2 values"));
  CHECK_THAT(rejection(R"({"environment": "chain", "observations": [[0], [1.5]]})"), Contains("'observations[1][0]' must be an integer, found number"));
  CHECK_THAT(rejection(R"({"environment": "chain", "observations": [[0], [1]], "sketch": "b1"})"), Contains("'sketch' must be an array"));
  CHECK_THAT(rejection(R"({"environment": "chain", "observations": [[0], [1]], "sketch": ["b1", "b2"]})"),
             Contains("'sketch' has 2 elements but the procedure has only 1 actions"));
  CHECK_THAT(rejection(R"({"environment": "chain", "observations": [[0], [1], [2]], "alignment": [0]})"),
             Contains("'alignment' is given without a sketch"));
  CHECK_THAT(rejection(R"({"environment": "chain", "observations": [[0], [1], [2], [3]], "sketch": ["a", "b", "c"], "alignment": [0, 2, 2]})"),
             Contains("'alignment[2]'") && Contains("strictly increasing"));
  CHECK_THAT(rejection(R"({"environment": "chain", "observations": [[0], [1], [2]], "sketch": ["a", "b"], "alignment": [0, 2]})"),
             Contains("'alignment[1]' is 2, out of range"));
  CHECK_THAT(rejection(R"({"environment": "chain", "observations": [[0], [1], [2]], "sketch": ["a", "b"], "alignment": [1, 2]})"),
             Contains("'alignment[0]'") && Contains("start at action 0"));
  CHECK_THAT(rejection(R"({"environment": "chain", "observations": [[0], [1], [2]], "sketch": ["a", "b"], "alignment": [0]})"),
             Contains("'alignment' has 1 entries but the sketch has 2"));
  CHECK_THAT(rejection(R"({"environment": "chain", "observations": [[0], [1], [2]], "sketch": ["a", "b"], "alignment": [0, -1]})"),
             Contains("'alignment[1]' is -1, outside the range"));
}

TEST_CASE("Demonstrations follow the one rule for every file: no unknown or repeated field, no wrapped integer") {
  using Catch::Contains;
  CHECK_THAT(rejection(R"({"environment": "chain", "observations": [[0], [1]], "skecth": ["a"]})"),
             Contains("demo.json: field 'skecth' is not a known field here"));
  CHECK_THAT(rejection(R"({"environment": "chain", "environment": "cpr", "observations": [[0], [1]]})"),
             Contains("demo.json: field 'environment' is given twice"));
  // 2^64 - 1 once wrapped to -1 and "learned"; 2^31 does not fit 32 bits.
  CHECK_THAT(rejection(R"({"environment": "chain", "observations": [[0], [18446744073709551615]]})"),
             Contains("field 'observations[1][0]' is 18446744073709551615, outside the range -2147483648 .. 2147483647"));
  CHECK_THAT(rejection(R"({"environment": "chain", "observations": [[0], [2147483648]]})"),
             Contains("'observations[1][0]' is 2147483648, outside the range"));
  CHECK_THAT(rejection(R"({"environment": "chain", "observations": [[0], [99999999999999999999]]})"),
             Contains("'observations[1][0]' is 1e+20, outside the range"));
  CHECK(rejection(R"({"environment": "chain", "observations": [[-2147483648], [2147483647]]})").empty());
  CHECK_THAT(rejection(R"({"environment": "chain", "observations": [[0], [1], [2]], "sketch": ["a", "b"], "alignment": [0, 18446744073709551615]})"),
             Contains("'alignment[1]' is 18446744073709551615"));
  // Strings from the file reach the message escaped.
  SyntheticChain chain(ChainSpec{});
  Demonstration demo = parse_demonstration("{\"environment\": \"ch\\u001b[2Jain\", \"observations\": [[0, 0], [1, 0]]}", "demo.json");
  CHECK_THROWS_WITH(check_fits(demo, chain), Contains("environment 'ch\\u001b[2Jain' observes 1"));
}

TEST_CASE("A demonstration of the wrong shape for its environment is refused") {
  SyntheticChain chain(ChainSpec{});
  Demonstration demo = parse_demonstration(R"({"environment": "chain", "observations": [[0, 0], [1, 0]]})", "wide.json");
  CHECK_THROWS_WITH(check_fits(demo, chain), Catch::Contains("wide.json") && Catch::Contains("observations[0]") &&
                                                  Catch::Contains("has 2 values but environment 'chain' observes 1"));
}

TEST_CASE("A missing file is named in the error") {
  CHECK_THROWS_WITH(load_demonstration("/nonexistent/demo.json"), Catch::Contains("/nonexistent/demo.json"));
}

TEST_CASE("Saved demonstrations load back identically") {
  ChainSpec spec;
  spec.sketch = {"b1", "b2", "b1"};
  const Demonstration demo = SyntheticChain(spec).record("chain-sketch");
  const std::string path = plots::testing::scratch_path("roundtrip.json");
  save_demonstration(demo, path);
  const Demonstration loaded = load_demonstration(path);
  CHECK(loaded.observations == demo.observations);
  CHECK(loaded.sketch() == demo.sketch());
  CHECK(loaded.alignment() == demo.alignment());
  CHECK(demonstration_to_json(loaded) == demonstration_to_json(demo));
}

TEST_CASE("Recording from labelled blocks gives the sketch and the alignment with the observations") {
  ChainSpec spec;
  spec.horizon = 7;
  SyntheticChain chain(spec);
  const std::vector<Action>& expert = chain.expert_plan();
  const std::vector<ExpertBlock> blocks = {{"first", {expert[0], expert[1]}},
                                           {"second", {expert[2]}},
                                           {"first", {expert[3], expert[4], expert[5], expert[6]}}};
  const Demonstration demo = record_demonstration("chain", chain, blocks);
  CHECK(demo.observations == rollout(chain, expert));
  REQUIRE(demo.sketch());
  CHECK(*demo.sketch() == std::vector<std::string>{"first", "second", "first"});
  CHECK(*demo.alignment() == std::vector<std::size_t>{0, 2, 3});

  CHECK_THROWS_WITH(record_demonstration("chain", chain, {{"first", {expert[0]}}, {"", {expert[1]}}}),
                    Catch::Contains("recording 'chain': expert block 1 has an empty label"));
  CHECK_THROWS_WITH(record_demonstration("chain", chain, {{"first", {}}}),
                    Catch::Contains("expert block 0 ('first') has no actions"));
}

TEST_CASE("Steps that leave the observation unchanged are found, and the content hash is the file's") {
  Demonstration demo = parse_demonstration(
      R"({"environment": "chain", "observations": [[0], [1], [1], [2], [2], [2]]})", "flat.json");
  CHECK(unchanged_observation_steps(demo) == std::vector<std::size_t>{1, 3, 4});
  // The hash is of the bytes read, so two spellings of one demo differ.
  const Demonstration spaced = parse_demonstration(
      R"({"environment": "chain",  "observations": [[0], [1], [1], [2], [2], [2]]})", "spaced.json");
  CHECK(spaced.observations == demo.observations);
  CHECK(demonstration_sha256(spaced) != demonstration_sha256(demo));
  CHECK(demonstration_sha256(demo).size() == 64);
  // Made in memory, it is the hash of the file saving it would write.
  Demonstration in_memory = demo;
  in_memory.content_sha256.clear();
  const std::string path = plots::testing::scratch_path("flat.json");
  save_demonstration(in_memory, path);
  CHECK(demonstration_sha256(in_memory) == demonstration_sha256(load_demonstration(path)));
}

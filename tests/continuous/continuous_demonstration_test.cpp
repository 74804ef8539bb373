// The continuous demonstration format: exact round trips, and clear refusals
// (file, field, position) of every malformed input the issue names.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <limits>

#include "plots/continuous/continuous.h"
#include "support/test_support.h"

using namespace plots;
using Catch::Contains;

namespace {

const char* kSource = "test.json";

ContinuousDemonstration parse(const std::string& text) { return parse_continuous_demonstration(text, kSource); }

// A small valid document; tests break one thing at a time.
std::string document(const std::string& tolerance = "0.1",
                     const std::string& observations = "[[0, 0], [0.5, 0.25], [1, 0.5]]",
                     const std::string& extra = "") {
  return "{\"environment\": \"line\", \"tolerance\": " + tolerance + ", " + extra + "\"observations\": " + observations + "}";
}

void check_refused(const std::string& text, const std::string& expected) {
  try {
    parse(text);
    FAIL("accepted: " << text);
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Contains(kSource) && Contains(expected));
  }
}

}  // namespace

TEST_CASE("A continuous demonstration parses with its tolerance and structure") {
  const auto demo = parse(document("0.1", "[[0, 0], [0.5, 0.25], [1, 0.5]]",
                                   "\"sketch\": [\"a\", \"b\"], \"alignment\": [0, 1], "));
  CHECK(demo.environment == "line");
  CHECK(demo.tolerance == 0.1);
  CHECK(demo.horizon() == 2);
  REQUIRE(demo.observations.size() == 3);
  CHECK(demo.observations[1][0] == 0.5);
  CHECK(demo.observations[2][1] == 0.5);
  REQUIRE(demo.structure.sketch);
  CHECK(*demo.structure.sketch == std::vector<std::string>{"a", "b"});
  CHECK(*demo.structure.alignment == std::vector<std::size_t>{0, 1});
}

TEST_CASE("Saving and loading a continuous demonstration is bit-exact") {
  ContinuousDemonstration demo = record_arm_demonstration();
  // Values that need all 17 significant digits, and awkward magnitudes.
  demo.observations[1][0] = 0.1 + 0.2;
  demo.observations[2][1] = std::nextafter(1.0, 2.0);
  demo.observations[3][0] = -1.2345678901234567e-300;
  demo.tolerance = 1.0 / 3.0;
  const std::string text = continuous_demonstration_to_json(demo);
  const ContinuousDemonstration again = parse_continuous_demonstration(text, "round-trip");
  REQUIRE(again.observations.size() == demo.observations.size());
  for (std::size_t t = 0; t < demo.observations.size(); ++t) CHECK(again.observations[t] == demo.observations[t]);
  CHECK(again.tolerance == demo.tolerance);
  CHECK(again.structure.sketch == demo.structure.sketch);
  CHECK(again.structure.alignment == demo.structure.alignment);
  CHECK(continuous_demonstration_to_json(again) == text);

  const std::string path = testing::scratch_path("continuous_round_trip.json");
  save_continuous_demonstration(demo, path);
  const ContinuousDemonstration loaded = load_continuous_demonstration(path);
  for (std::size_t t = 0; t < demo.observations.size(); ++t) CHECK(loaded.observations[t] == demo.observations[t]);
  CHECK(loaded.source == path);
}

TEST_CASE("A non-positive, missing or mistyped tolerance is refused") {
  check_refused(document("0"), "field 'tolerance' is 0");
  check_refused(document("-0.5"), "field 'tolerance' is -0.5");
  check_refused(document("\"small\""), "field 'tolerance' must be a number, found string");
  check_refused("{\"environment\": \"line\", \"observations\": [[0], [1]]}", "field 'tolerance' is missing");
}

TEST_CASE("Wrong dimensions are refused, naming the observation") {
  check_refused(document("0.1", "[[0, 0], [0.5, 0.25, 9], [1, 0.5]]"),
                "field 'observations[1]' has 3 values but observations[0] has 2");
  check_refused(document("0.1", "[[0, 0], [], [1, 0.5]]"), "field 'observations[1]' is an empty observation");
  check_refused(document("0.1", "[[0, 0]]"), "holds only the initial observation");
  check_refused(document("0.1", "[]"), "field 'observations' is empty");
  check_refused(document("0.1", "[[0, 0], [0.5, \"x\"]]"), "field 'observations[1][1]' must be a number, found string");
  check_refused(document("0.1", "[[0, 0], 7]"), "field 'observations[1]' must be an array");
}

TEST_CASE("NaN and infinite values are refused") {
  // JSON has no NaN or infinity literals: the parser refuses them as
  // malformed, and a literal beyond double's range naming its field.
  check_refused(document("0.1", "[[0, 0], [NaN, 0]]"), "malformed JSON");
  check_refused(document("0.1", "[[0, 0], [1e999, 0]]"), "field 'observations[1][0]' at byte");
  check_refused(document("1e999"), "field 'tolerance' at byte");
  check_refused(document("-1e400"), "'-1e400' is beyond the range of a double");

  // In memory they can exist; validate() names the cell.
  ContinuousDemonstration demo = parse(document());
  demo.observations[2][1] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(demo.validate(), Contains("field 'observations[2][1]' is nan"));
  demo.observations[2][1] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(demo.validate(), Contains("field 'observations[2][1]' is inf"));
  demo = parse(document());
  demo.tolerance = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(demo.validate(), Contains("field 'tolerance' is inf"));
}

TEST_CASE("Sketch and alignment are validated exactly as in discrete demos") {
  check_refused(document("0.1", "[[0, 0], [0.5, 0.25], [1, 0.5]]", "\"sketch\": [\"a\", \"b\"], \"alignment\": [1, 2], "),
                "field 'alignment[0]' is 1; the first sketch element must start at action 0");
  check_refused(document("0.1", "[[0, 0], [0.5, 0.25], [1, 0.5]]", "\"alignment\": [0], "),
                "field 'alignment' is given without a sketch");
  check_refused(document("0.1", "[[0, 0], [0.5, 0.25], [1, 0.5]]", "\"sketch\": [\"a\", \"b\", \"c\"], "),
                "field 'sketch' has 3 elements but the procedure has only 2 actions");
  check_refused(document("0.1", "[[0, 0], [0.5, 0.25], [1, 0.5]]", "\"sketch\": [\"a\", 3], "),
                "field 'sketch[1]' must be a string");
}

TEST_CASE("A demonstration that does not fit the environment is refused") {
  ArmEnvironment arm;
  ContinuousDemonstration demo = record_arm_demonstration();
  demo.source = "arm-3d.json";
  for (auto& observation : demo.observations) observation.conservativeResize(3);
  for (auto& observation : demo.observations) observation[2] = 0.0;
  CHECK_THROWS_WITH(check_fits(demo, arm), Contains("arm-3d.json: field 'observations[0]' has 3 values but environment 'arm' observes 2"));

  demo = record_arm_demonstration();
  demo.source = "elsewhere.json";
  demo.observations[0][0] += 1.0;
  CHECK_THROWS_WITH(check_fits(demo, arm), Contains("elsewhere.json: field 'observations[0]'") &&
                                               Contains("must start where reset() starts"));
}

TEST_CASE("The runner refuses a tolerance set by hand to zero") {
  ContinuousDemonstration demo = record_arm_demonstration();
  demo.tolerance = 0.0;
  CHECK_THROWS_AS(ContinuousEpisodeRunner([] { return std::make_unique<ArmEnvironment>(); }, demo), InputError);
  CHECK_THROWS_WITH(check_tolerance(0.0, "--tolerance"), Contains("--tolerance is 0"));
}

TEST_CASE("A missing demo file is named") {
  CHECK_THROWS_WITH(load_continuous_demonstration("/nonexistent/arm.json"), Contains("/nonexistent/arm.json"));
}

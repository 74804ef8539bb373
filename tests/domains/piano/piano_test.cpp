// The Piano domain: the music the expert plan plays, the hand geometry, the
// aliasing that makes the domain partially observable, and BPS backtracking
// out of it.
#include <catch2/catch.hpp>

#include <set>
#include <sstream>

#include "plots/domains/piano.h"
#include "support/test_support.h"

using namespace plots;

namespace {

std::string heard(const std::vector<Observation>& observations) {
  std::string text;
  for (std::size_t t = 1; t < observations.size(); ++t) text += (t > 1 ? " " : "") + piano_note_name(observations[t][0]);
  return text;
}

std::string repeated(const std::string& figure, int times) {
  std::string text;
  for (int i = 0; i < times; ++i) text += (i ? " " : "") + figure;
  return text;
}

std::vector<Action> concatenated(std::initializer_list<std::vector<Action>> parts) {
  std::vector<Action> plan;
  for (const auto& part : parts) plan.insert(plan.end(), part.begin(), part.end());
  return plan;
}

const std::vector<Action> kFigure135 = {kPianoPressThumb, kPianoPressMiddle, kPianoPressLittle};

std::vector<Action> first_bar() {
  std::vector<Action> plan;
  for (int i = 0; i < 4; ++i) plan.insert(plan.end(), kFigure135.begin(), kFigure135.end());
  return plan;
}

// Actions that, from the state `prefix` leads to, produce `wanted`.
std::vector<Action> actions_producing(const std::vector<Action>& prefix, std::int32_t wanted) {
  std::vector<Action> found;
  for (Action a = 0; a < kPianoNumActions; ++a) {
    PianoEnvironment environment;
    rollout(environment, prefix);
    if (environment.step(a)[0] == wanted) found.push_back(a);
  }
  return found;
}

}  // namespace

TEST_CASE("Piano: the expert plan plays mm. 1-4 of the Prelude in C and m. 1 again, as committed") {
  const Demonstration demo = Registry::builtin().default_demo("piano");
  PianoEnvironment environment;
  const std::vector<Action> plan = piano_expert_plan();
  REQUIRE(plan.size() == 64);
  const std::vector<Observation> observations = rollout(environment, plan);
  CHECK(observations == demo.observations);
  CHECK(observations.front() == Observation{kPianoSilence});

  const std::string expected = repeated("G4 C5 E5", 4) + " - " + repeated("A4 D5 F5", 4) + " - " +
                               repeated("G4 D5 F5", 4) + " - - " + repeated("G4 C5 E5", 8);
  CHECK(heard(observations) == expected);
}

TEST_CASE("Piano: the sketch has L = 24 over 5 subtasks, and every figure is the same three presses") {
  const Demonstration demo = Registry::builtin().default_demo("piano");
  REQUIRE(demo.sketch());
  REQUIRE(demo.alignment());
  const SketchAnnotation structure = piano_structure();
  CHECK(*demo.sketch() == *structure.sketch);
  CHECK(*demo.alignment() == *structure.alignment);
  const auto& sketch = *demo.sketch();
  const auto& alignment = *demo.alignment();
  CHECK(sketch.size() == 24);
  CHECK(std::set<std::string>(sketch.begin(), sketch.end()) ==
        std::set<std::string>{"figure", "wrist_up", "wrist_down", "thumb_down", "thumb_up"});

  // Subtasks are action sequences, not notes: one press figure plays three
  // different chords once the hand has moved.
  const std::vector<Action> plan = piano_expert_plan();
  int figures = 0;
  for (std::size_t j = 0; j < sketch.size(); ++j) {
    const std::size_t end = j + 1 < sketch.size() ? alignment[j + 1] : plan.size();
    const std::vector<Action> actions(plan.begin() + static_cast<std::ptrdiff_t>(alignment[j]),
                                      plan.begin() + static_cast<std::ptrdiff_t>(end));
    if (sketch[j] == "figure") {
      ++figures;
      CHECK(actions == kFigure135);
    } else {
      REQUIRE(actions.size() == 1);
      CHECK(PianoEnvironment().action_name(actions[0]) == sketch[j]);
    }
  }
  CHECK(figures == 20);
}

TEST_CASE("Piano: the hand geometry") {
  CHECK(white_key_midi(0) == 21);   // A0
  CHECK(white_key_midi(23) == 60);  // C4
  CHECK(white_key_midi(51) == 108); // C8
  CHECK(piano_note_name(60) == "C4");
  CHECK(piano_note_name(kPianoSilence) == "-");

  PianoEnvironment environment;
  environment.reset();
  // Thumb on G4, fingers 2-5 over B4 C5 D5 E5.
  std::string chord;
  for (Action press = kPianoPressThumb; press <= kPianoPressLittle; ++press) {
    PianoEnvironment copy = environment;
    chord += piano_note_name(copy.step(press)[0]) + " ";
  }
  CHECK(chord == "G4 B4 C5 D5 E5 ");

  // The thumb reaches at most two keys below its rest and never above it;
  // an impossible move changes nothing and, like every move, is silent.
  CHECK(rollout(environment, {kPianoThumbDown, kPianoThumbDown, kPianoPressThumb}).back()[0] == white_key_midi(26));
  CHECK(environment.hand().thumb_offset == PianoHand::kMinThumbOffset);
  CHECK(rollout(environment, {kPianoThumbUp, kPianoThumbUp, kPianoPressThumb}).back()[0] == white_key_midi(28));
  CHECK(environment.hand().thumb_offset == 0);
  for (Action move = kPianoWristUp; move <= kPianoThumbUp; ++move) {
    CHECK(rollout(environment, {move}).back() == Observation{kPianoSilence});
  }
  // At the top of the keyboard the wrist goes no further.
  std::vector<Action> climb(60, kPianoWristUp);
  climb.push_back(kPianoPressLittle);
  CHECK(rollout(environment, climb).back()[0] == 108);
}

TEST_CASE("Piano: two hand states sound the same, then one of them cannot play the next note") {
  // After m. 1 the demonstrator moves the wrist up (silence) and plays
  // A4 D5 F5 with fingers 1-3-5. Moving the thumb up instead is just as
  // silent and leaves the thumb on A4, where fingers 1-4 play A4 D5 too; the
  // hands differ, but nothing the learner hears tells them apart until F5,
  // which no finger of the second hand can reach.
  const std::vector<Action> demonstrated = concatenated({first_bar(), {kPianoWristUp, kPianoPressThumb, kPianoPressMiddle}});
  const std::vector<Action> aliased = concatenated({first_bar(), {kPianoThumbUp, kPianoPressThumb, kPianoPressRing}});
  PianoEnvironment demonstrator;
  PianoEnvironment learner;
  const std::vector<Observation> heard_demonstrated = rollout(demonstrator, demonstrated);
  const std::vector<Observation> heard_aliased = rollout(learner, aliased);
  CHECK(heard_aliased == heard_demonstrated);
  CHECK(heard(heard_aliased) == repeated("G4 C5 E5", 4) + " - A4 D5");
  CHECK(demonstrator.hand() != learner.hand());

  const std::int32_t f5 = Registry::builtin().default_demo("piano").observations[demonstrated.size() + 1][0];
  REQUIRE(piano_note_name(f5) == "F5");
  CHECK(actions_producing(demonstrated, f5) == std::vector<Action>{kPianoPressLittle});
  CHECK(actions_producing(aliased, f5).empty());

  // Every wrong silent move before m. 2 and before m. 3 is such a dead end,
  // found at most two notes later.
  const Demonstration demo = Registry::builtin().default_demo("piano");
  const std::vector<Action> expert = piano_expert_plan();
  for (std::size_t move_step : {std::size_t{12}, std::size_t{25}}) {
    REQUIRE(demo.observations[move_step + 1] == Observation{kPianoSilence});
    for (Action wrong = kPianoWristUp; wrong <= kPianoThumbUp; ++wrong) {
      if (wrong == expert[move_step]) continue;
      INFO("wrong move " << PianoEnvironment().action_name(wrong) << " at step " << move_step);
      std::vector<Action> prefix(expert.begin(), expert.begin() + static_cast<std::ptrdiff_t>(move_step));
      prefix.push_back(wrong);
      bool dead_end = false;
      // Follow the matching press while there is one.
      while (!dead_end && prefix.size() < demo.horizon()) {
        const std::vector<Action> next = actions_producing(prefix, demo.observations[prefix.size() + 1][0]);
        REQUIRE(next.size() <= 1);  // one finger per key: presses never alias each other
        if (next.empty()) dead_end = true; else prefix.push_back(next[0]);
      }
      CHECK(dead_end);
      CHECK(prefix.size() <= move_step + 1 + 2);
    }
  }
}

TEST_CASE("Piano: BPS learns the demo and backtracks out of aliased hand states") {
  // A wrong silent move at m. 1 -> m. 2 or m. 2 -> m. 3 is always a dead end
  // (above), and BPS picks the first silent move uniformly among four, so a
  // run without backtracking must guess both of those right (1/16) and the
  // two moves before m. 4 well: we measured 4 such runs in 100 seeds. Eight
  // of these ten fixed seeds backtracking is then a weak claim.
  const Demonstration demo = Registry::builtin().default_demo("piano");
  int backtracking_runs = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const LearnResult result = testing::learn_registered("piano", "bps", seed);
    REQUIRE(result.learned());
    PianoEnvironment environment;
    CHECK(rollout(environment, result.plan) == demo.observations);
    if (result.backtracks > 0) ++backtracking_runs;
  }
  CHECK(backtracking_runs >= 8);
}

TEST_CASE("Piano: the rendering shows the notes heard and the hand on the keyboard") {
  PianoEnvironment environment;
  rollout(environment, {kPianoPressThumb, kPianoPressMiddle, kPianoPressLittle, kPianoWristUp, kPianoPressThumb});
  const std::string picture = environment.render();
  CHECK(picture.find("G4 C5 E5 -\n  A4") != std::string::npos);
  CHECK(picture.find("keys: F4   G4   A4   B4   C5   D5   E5   F5   G5   A5") != std::string::npos);
  CHECK(picture.find("hand:  .    .    1    .    2    3    4    5    .    .") != std::string::npos);
}

#include "plots/domains/piano.h"

#include <algorithm>
#include <array>
#include <sstream>

#include "plots/registry.h"

namespace plots {

namespace {

constexpr std::array<const char*, kPianoNumActions> kActionNames = {
    "press_thumb", "press_index", "press_middle", "press_ring", "press_little",
    "wrist_up",    "wrist_down",  "thumb_down",   "thumb_up"};

// White-key index of a note name's letter and octave (A0 = 0).
constexpr int white_key(char letter, int octave) {
  // Count white keys from C0; A0 is the fifth, so subtract 5.
  const int letter_index = letter == 'C' ? 0 : letter == 'D' ? 1 : letter == 'E' ? 2 : letter == 'F' ? 3
                         : letter == 'G' ? 4 : letter == 'A' ? 5 : 6;
  return octave * 7 + letter_index - 5;
}

// The right-hand figure is pressed thumb, middle, little (1-3-5, the usual
// fingering of a broken triad). With fingers over consecutive white keys the
// same three presses play all four measures once the hand is moved:
//   m. 1  G4 C5 E5   thumb rest A4, thumb stretched 1 down to G4 (start)
//   m. 2  A4 D5 F5   wrist up
//   m. 3  G4 D5 F5   thumb down (stretched 2 down, the limit)
//   m. 4  G4 C5 E5   wrist down, thumb up: back to the start position
const std::vector<Action> kFigure = {kPianoPressThumb, kPianoPressMiddle, kPianoPressLittle};

// Bar by bar: how the hand moves before the bar, then the figure count. The
// score has the figure four times a bar (twice in each half). mm. 1-4 give
// 16 figures and 4 moves; the demonstration then plays m. 1 again, the phrase
// coming back to its start, so that H = 20 * 3 + 4 = 64 and L = 20 + 4 = 24
// as in the paper (docs/piano.md). m. 4 and m. 1 sound alike, so no move
// comes between them.
struct Bar {
  std::vector<Action> moves_before;
  int figures;
};
const std::vector<Bar> kBars = {
    {{}, 4},                               // m. 1
    {{kPianoWristUp}, 4},                  // m. 2
    {{kPianoThumbDown}, 4},                // m. 3
    {{kPianoWristDown, kPianoThumbUp}, 4}, // m. 4
    {{}, 4},                               // m. 1 again
};

std::string move_label(Action move) {
  return kActionNames[static_cast<std::size_t>(move)];
}

}  // namespace

std::int32_t white_key_midi(int key) {
  static constexpr std::array<int, 7> kSemitoneFromC = {0, 2, 4, 5, 7, 9, 11};
  const int from_c0 = key + 5;
  return static_cast<std::int32_t>(12 * (from_c0 / 7 + 1) + kSemitoneFromC[static_cast<std::size_t>(from_c0 % 7)]);
}

std::string piano_note_name(std::int32_t midi) {
  if (midi == kPianoSilence) return "-";
  static constexpr std::array<const char*, 12> kNames = {"C", "C#", "D", "D#", "E", "F",
                                                          "F#", "G", "G#", "A", "A#", "B"};
  return std::string(kNames[static_cast<std::size_t>(midi % 12)]) + std::to_string(midi / 12 - 1);
}

PianoHand PianoEnvironment::initial_hand() {
  PianoHand hand;
  hand.thumb_rest = white_key('A', 4);
  hand.thumb_offset = -1;
  return hand;
}

PianoEnvironment::PianoEnvironment() : hand_(initial_hand()) {}

std::string PianoEnvironment::action_name(Action action) const {
  if (action < 0 || action >= kPianoNumActions) throw ActionOutOfRange("piano: no action " + std::to_string(action));
  return kActionNames[static_cast<std::size_t>(action)];
}

Observation PianoEnvironment::reset() {
  hand_ = initial_hand();
  heard_.assign(1, kPianoSilence);
  return {kPianoSilence};
}

Observation PianoEnvironment::apply(Action action) {
  // Moving sounds nothing, whether or not the move is possible: a move the
  // hand cannot make (off the keyboard, thumb past its reach) leaves it where
  // it is, and the microphone cannot tell the difference.
  std::int32_t sound = kPianoSilence;
  const int lowest = hand_.key_of(0);
  const int highest = hand_.key_of(4);
  switch (static_cast<PianoAction>(action)) {
    case kPianoPressThumb:
    case kPianoPressIndex:
    case kPianoPressMiddle:
    case kPianoPressRing:
    case kPianoPressLittle:
      sound = white_key_midi(hand_.key_of(action - kPianoPressThumb));
      break;
    case kPianoWristUp:
      if (highest + 1 < PianoHand::kWhiteKeys) ++hand_.thumb_rest;
      break;
    case kPianoWristDown:
      if (lowest - 1 >= 0) --hand_.thumb_rest;
      break;
    case kPianoThumbDown:
      if (hand_.thumb_offset > PianoHand::kMinThumbOffset && lowest - 1 >= 0) --hand_.thumb_offset;
      break;
    case kPianoThumbUp:
      if (hand_.thumb_offset < 0) ++hand_.thumb_offset;
      break;
    case kPianoNumActions:
      break;
  }
  heard_.push_back(sound);
  return {sound};
}

std::string PianoEnvironment::render() const {
  std::ostringstream text;
  const std::size_t played = heard_.size() - 1;
  // One line per hand position: a note after a silence (a move) starts a new line.
  text << "heard after " << played << " actions:" << (played == 0 ? " nothing yet" : "") << "\n";
  for (std::size_t t = 1; t < heard_.size(); ++t) {
    if (t > 1 && heard_[t] != kPianoSilence && heard_[t - 1] == kPianoSilence) text << "\n";
    text << (t == 1 || (heard_[t] != kPianoSilence && heard_[t - 1] == kPianoSilence) ? "  " : " ")
         << piano_note_name(heard_[t]);
  }
  if (played > 0) text << "\n";

  // A window of white keys around the hand, the fingers numbered 1..5 under
  // their keys as pianists number them.
  const int first = std::max(0, hand_.key_of(0) - 2);
  const int last = std::min(PianoHand::kWhiteKeys - 1, hand_.key_of(4) + 2);
  std::string keys_line = "  keys:";
  std::string hand_line = "  hand:";
  for (int key = first; key <= last; ++key) {
    std::string name = piano_note_name(white_key_midi(key));
    name.resize(4, ' ');
    keys_line += " " + name;
    std::string finger = " .  ";
    for (int f = 0; f < 5; ++f) {
      if (hand_.key_of(f) == key) finger = " " + std::to_string(f + 1) + "  ";
    }
    hand_line += " " + finger;
  }
  text << keys_line << "\n" << hand_line << "\n";
  text << "  thumb " << (hand_.thumb_offset == 0 ? "at rest" : "stretched " + std::to_string(-hand_.thumb_offset) + " down")
       << ", last sound " << piano_note_name(heard_.back()) << "\n";
  return text.str();
}

std::vector<Action> piano_expert_plan() {
  std::vector<Action> plan;
  for (const Bar& bar : kBars) {
    plan.insert(plan.end(), bar.moves_before.begin(), bar.moves_before.end());
    for (int i = 0; i < bar.figures; ++i) plan.insert(plan.end(), kFigure.begin(), kFigure.end());
  }
  return plan;
}

SketchAnnotation piano_structure() {
  std::vector<std::string> sketch;
  std::vector<std::size_t> alignment;
  std::size_t start = 0;
  for (const Bar& bar : kBars) {
    for (Action move : bar.moves_before) {
      sketch.push_back(move_label(move));
      alignment.push_back(start);
      start += 1;
    }
    for (int i = 0; i < bar.figures; ++i) {
      sketch.push_back("figure");
      alignment.push_back(start);
      start += kFigure.size();
    }
  }
  SketchAnnotation structure;
  structure.sketch = sketch;
  structure.alignment = alignment;
  return structure;
}

Demonstration record_piano_demonstration() {
  PianoEnvironment environment;
  return record_demonstration("piano", environment, piano_expert_plan(), piano_structure());
}

namespace registrars {

void register_piano(Registry& registry) {
  EnvironmentEntry entry;
  entry.name = "piano";
  entry.description =
      "Piano, Bach Prelude in C mm. 1-4: five-fingered hand, 9 actions, hears only the note (aliased), H = 64, L = 24";
  entry.make = [] { return std::make_unique<PianoEnvironment>(); };
  entry.demo_file = "piano.json";
  entry.record_demo = [] { return record_piano_demonstration(); };
  // RMax+ and UCB+ did not learn Piano within the paper's 30,000 episodes.
  entry.table1 = PaperTableRow{3, {{"sketch", {405}}, {"nosketch", {392}}, {"bps", {539}}, {"oracle", {206}},
                                   {"rmax", {30000, true}}, {"ucb", {30000, true}}}};
  registry.add(std::move(entry));
}

}  // namespace registrars
}  // namespace plots

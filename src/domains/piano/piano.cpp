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

// A subtask of the demonstration: a sketch label and the actions it stands
// for, the same every time the label recurs.
struct Subtask {
  const char* label;
  std::vector<Action> actions;
};

// The wrist stays with the fingers over C5 D5 E5 F5 throughout; only the
// thumb moves, between G4 (stretched two keys down, its limit) and A4 (one
// key down). In the two sixteenths when the left hand plays, the right hand
// must act silently: it puts the thumb where the coming figure needs it with
// a gesture that works from either place. At full stretch thumb_down does
// nothing, so "down, down" ends on G4 and "down, up" ends on A4 whether the
// thumb was on G4 or on A4.
const Subtask kRestThumbToG4 = {"rest_thumb_to_g4", {kPianoThumbDown, kPianoThumbDown}};
const Subtask kRestThumbToA4 = {"rest_thumb_to_a4", {kPianoThumbDown, kPianoThumbUp}};
// The figures, named after their bar's harmony. Dm7 and G7 are pressed
// alike (1-3-5) but sound different because the thumb has moved.
const Subtask kFigureC = {"figure_c", {kPianoPressThumb, kPianoPressIndex, kPianoPressRing}};       // G4 C5 E5
const Subtask kFigureDm7 = {"figure_dm7", {kPianoPressThumb, kPianoPressMiddle, kPianoPressLittle}};  // A4 D5 F5
const Subtask kFigureG7 = {"figure_g7", {kPianoPressThumb, kPianoPressMiddle, kPianoPressLittle}};    // G4 D5 F5

// mm. 1-4 (C, Dm7/C, G7/B, C). A bar is two half bars of eight sixteenths:
// two for the left hand (the right hand's rest), then the figure twice.
struct Bar {
  const Subtask* rest;
  const Subtask* figure;
};
const std::array<Bar, 4> kBars = {{
    {&kRestThumbToG4, &kFigureC},    // m. 1
    {&kRestThumbToA4, &kFigureDm7},  // m. 2
    {&kRestThumbToG4, &kFigureG7},   // m. 3
    {&kRestThumbToG4, &kFigureC},    // m. 4
}};
constexpr int kHalfBarsPerBar = 2;
constexpr int kFiguresPerHalfBar = 2;

// Calls visit(subtask) for every sketch element, in order.
template <typename Visit>
void for_each_element(Visit visit) {
  for (const Bar& bar : kBars) {
    for (int half = 0; half < kHalfBarsPerBar; ++half) {
      visit(*bar.rest);
      for (int i = 0; i < kFiguresPerHalfBar; ++i) visit(*bar.figure);
    }
  }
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
  hand.thumb_rest = white_key('B', 4);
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

// A snapshot: the hand, then every note heard since reset (render() shows them).
void PianoEnvironment::save_state(std::vector<std::int64_t>& words) const {
  append_state_words(hand_, words);
  words.insert(words.end(), heard_.begin(), heard_.end());
}

void PianoEnvironment::restore_state(const std::int64_t* words, std::size_t count) {
  if (count < state_word_count<PianoHand>()) throw Error("piano: a snapshot too short to hold the hand");
  const std::int64_t* notes = read_state_words(hand_, words);
  heard_.assign(notes, words + count);
}

void PianoEnvironment::apply_into(Action action, Observation& next) {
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
  next.assign(1, sound);
}

std::string PianoEnvironment::render() const {
  std::ostringstream text;
  const std::size_t played = heard_.size() - 1;
  // One line per half bar: a silence (a rest) after a note starts a new line.
  text << "heard after " << played << " actions:" << (played == 0 ? " nothing yet" : "") << "\n";
  for (std::size_t t = 1; t < heard_.size(); ++t) {
    const bool new_line = t > 1 && heard_[t] == kPianoSilence && heard_[t - 1] != kPianoSilence;
    if (new_line) text << "\n";
    text << (t == 1 || new_line ? "  " : " ") << piano_note_name(heard_[t]);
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
  for_each_element(
      [&](const Subtask& subtask) { plan.insert(plan.end(), subtask.actions.begin(), subtask.actions.end()); });
  return plan;
}

SketchAnnotation piano_structure() {
  std::vector<std::string> sketch;
  std::vector<std::size_t> alignment;
  std::size_t start = 0;
  for_each_element([&](const Subtask& subtask) {
    sketch.push_back(subtask.label);
    alignment.push_back(start);
    start += subtask.actions.size();
  });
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
      "Piano, Bach Prelude in C mm. 1-4 in sixteenths: five-fingered hand, 9 actions, hears only the note "
      "(aliased), H = 64, L = 24";
  entry.make = [] { return std::make_unique<PianoEnvironment>(); };
  entry.demo_file = "piano.json";
  entry.record_demo = [] { return record_piano_demonstration(); };
  // RMax+ and UCB+ did not learn Piano within the paper's 30,000 episodes.
  entry.table1 = PaperTableRow{3, {{"sketch", {405}}, {"nosketch", {392}}, {"bps", {539}}, {"oracle", {206}},
                                   {"rmax", {30000, true}}, {"ucb", {30000, true}},
                                   {"gail", {18526}}}};
  registry.add(std::move(entry));
}

}  // namespace registrars
}  // namespace plots

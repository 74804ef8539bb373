// The Piano domain (paper, section "Piano Domain" and Figure 1): a
// five-fingered hand plays the right hand of mm. 1-4 of Bach's Prelude in C
// major (BWV 846) on the white keys of an 88-key piano, one action per
// sixteenth note: H = 64. In each half bar the right hand rests for two
// sixteenths while the left hand plays, then plays its three-note figure
// twice; the sketch is (rest, figure, figure) per half bar, L = 24 over 5
// subtasks. The agent presses fingers and moves the wrist or the thumb; it
// hears only the note played (or silence), never sees the hand. Several hand
// positions, thumb offsets included, sound the same note, so a learner can
// rest into a wrong position, play on from it for two figures and only then
// find no finger for the next note: the partially observable domain, where
// plan search must backtrack. docs/piano.md describes the hand geometry, the
// music, the sketch and the arithmetic behind the learning figures.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "plots/demonstration.h"
#include "plots/environment.h"
#include "plots/export.h"

namespace plots {

enum PianoAction : Action {
  kPianoPressThumb = 0,
  kPianoPressIndex,
  kPianoPressMiddle,
  kPianoPressRing,
  kPianoPressLittle,
  kPianoWristUp,     // the whole hand one white key up
  kPianoWristDown,   // the whole hand one white key down
  kPianoThumbDown,   // the thumb alone stretches one white key further down
  kPianoThumbUp,     // the thumb comes back one white key towards the hand
  kPianoNumActions
};

// The one observation value that is not a note: nothing sounded. Notes are
// MIDI numbers, 21 (A0) .. 108 (C8), so 0 never names a key.
inline constexpr std::int32_t kPianoSilence = 0;

// Where the hand is. Keys are white-key indices, 0 = A0 .. 51 = C8. The
// index, middle, ring and little fingers rest over the four white keys
// above `thumb_rest` (thumb_rest + 1 .. thumb_rest + 4); the thumb is at
// thumb_rest + thumb_offset, with thumb_offset in [kMinThumbOffset, 0]: it can
// reach down, never up under the index finger.
struct PLOTS_API PianoHand {
  static constexpr int kMinThumbOffset = -2;  // three thumb positions: the paper's "range of 3"
  static constexpr int kWhiteKeys = 52;

  int thumb_rest = 0;
  int thumb_offset = 0;

  // The white key under finger 0 (thumb) .. 4 (little).
  int key_of(int finger) const { return finger == 0 ? thumb_rest + thumb_offset : thumb_rest + finger; }
  bool operator==(const PianoHand& other) const {
    return thumb_rest == other.thumb_rest && thumb_offset == other.thumb_offset;
  }
  bool operator!=(const PianoHand& other) const { return !(*this == other); }
};

// MIDI number of a white-key index (0 -> 21 = A0, 23 -> 60 = C4).
PLOTS_API std::int32_t white_key_midi(int white_key);
// "C4", "G#5"... for a MIDI number; "-" for kPianoSilence.
PLOTS_API std::string piano_note_name(std::int32_t midi);

class PLOTS_API PianoEnvironment final : public Environment {
 public:
  PianoEnvironment();

  int num_actions() const override { return kPianoNumActions; }
  std::string action_name(Action action) const override;
  std::size_t observation_size() const override { return 1; }
  Observation reset() override;
  // The notes played since reset and the keyboard with the hand on it.
  std::string render() const override;
  // A snapshot holds the hand and every note heard (render() shows them), so
  // it grows with the piece: O(H^2) words for the runner's snapshots along a
  // piece of H notes, which pieces of a few hundred notes can afford.
  bool supports_snapshots() const override { return true; }
  void save_state(std::vector<std::int64_t>& words) const override;
  void restore_state(const std::int64_t* words, std::size_t count) override;

  // The hand (hidden from agents, who only hear; tests use it to show
  // aliasing).
  const PianoHand& hand() const { return hand_; }
  // The start position: fingers over C5 D5 E5 F5, the thumb in the middle of
  // its range, on A4.
  static PianoHand initial_hand();

 protected:
  void apply_into(Action action, Observation& next) override;

 private:
  PianoHand hand_;
  std::vector<std::int32_t> heard_;  // every observation since reset, for render()
};

// The demonstrator's actions: only the demo recorder and the tests that
// check it use them; agents never see them.
PLOTS_API std::vector<Action> piano_expert_plan();

// The sketch (per half bar: the rest and the figure twice, L = 24) and its
// oracle alignment.
PLOTS_API SketchAnnotation piano_structure();

// The demonstration of the expert plan, as committed in data/demos/piano.json.
PLOTS_API Demonstration record_piano_demonstration();

}  // namespace plots

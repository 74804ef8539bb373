// Internal (docs/developer-guide.md, "Public and internal"): machinery of the
// library, not exported and not a stable API. plots/internal/ is installed
// because public classes hold some of it as members.
// How the neural learners see an observation. Observations in plots are
// vectors of integer codes (a craft cell's kind, a CPR feature's state, a
// MIDI note, a chain position) compared by exact equality, so their values
// are categories, not magnitudes: "kind 7" is not seven times "kind 1". The
// learners therefore feed their networks a one-hot code per feature, the
// encoding Stable-Baselines3 gives a MultiDiscrete observation: every input
// is 0 or 1 whatever the domain, with no scale to normalise.
//
// Centred on the first input. A one-hot code still needs centring: most of
// a Craft observation (118 features) is the map, the same in every state, and
// if each of those features fed its own always-on input, every gradient step
// would move what all states share a hundred times faster than what tells
// them apart, and the policy would collapse onto one action for every state.
// So a feature whose value equals its value in the first input the encoder
// saw (the reset observation) feeds nothing; only the features that differ
// from it switch an input on. The code stays one-to-one (an input is known
// from the features that differ and their values), and it is cheap: a Craft
// state switches on a handful of inputs, not 118.
//
// Nobody tells an agent the range of each feature, so the encoder learns the
// vocabulary as it goes: the first time feature f shows a value v other than
// its reference, the pair (f, v) gets the next free input slot. Slots are
// numbered in order of first appearance, which depends only on the inputs
// seen, so runs stay reproducible.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace plots::neural {

using Slot = std::int32_t;

// The slot of a feature at its reference value: no input.
inline constexpr Slot kNoSlot = -1;

class OneHotEncoder {
 public:
  // An encoder for inputs of `features` categorical features.
  explicit OneHotEncoder(std::size_t features);

  std::size_t features() const { return vocabulary_.size(); }

  // Slots handed out so far: the width a network's input layer must have.
  std::size_t slots() const { return static_cast<std::size_t>(next_slot_); }

  // Writes the slot of each of the `features()` values to slots[0..features):
  // kNoSlot where the value is the feature's reference (its value in the
  // first input encoded), else the slot of (feature, value), handed out now
  // if the pair is new. Allocates only when a feature shows a new value.
  void encode(const std::int32_t* values, Slot* slots);

 private:
  std::vector<std::int32_t> reference_;
  // Per feature, its (value, slot) pairs sorted by value: most features take
  // a handful of values, so a binary search over a small vector is the
  // cheapest lookup.
  std::vector<std::vector<std::pair<std::int32_t, Slot>>> vocabulary_;
  Slot next_slot_ = 0;
};

}  // namespace plots::neural

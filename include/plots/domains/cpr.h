// The CPR domain (paper, section "CPR Domain"): a rescuer kneels beside an
// unresponsive adult (a CPR training manikin) and follows the Red Cross
// steps: tap the shoulders and shout, call 911, then cycles of 30 chest
// compressions and 2 rescue breaths. The 23 actions are things a first-aider
// would recognise, right and wrong (compress, lean on the chest, tilt the
// head, pinch the nose, roll the patient onto the side, ...). The
// observation is what a camera on rescuer and manikin sees, the manikin's
// feedback display included (the compressions and the breaths it has
// counted), and it is the whole state, so the domain is Markov: once an
// action reproduces a demonstrated step it never has to be revised. The
// demonstrated procedure has H = 197 actions: the check (2 actions) and five
// identical cycles of 39, the sketch (check, cycle x 5) with L = 6 over 2
// subtasks. docs/cpr.md describes the state, the actions and the arithmetic
// that ties them to the paper's Table 1.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "plots/demonstration.h"
#include "plots/environment.h"
#include "plots/export.h"

namespace plots {

// The actions, in their numbering. Names (CprEnvironment::action_name) are
// the enumerator names in snake_case without the k, e.g. "place_hands_on_chest".
enum CprAction : Action {
  kCprKneel = 0,
  kCprStandUp,
  kCprTapShoulders,
  kCprCall911,
  kCprCheckPulse,
  kCprCheckBreathing,
  kCprPlaceHandsOnChest,
  kCprPlaceHandsOnAbdomen,
  kCprCompress,      // push hard and fast, let the chest recoil: one compression
  kCprLeanOnChest,   // push and stay leaning: the chest cannot recoil, nothing is counted
  kCprRemoveHands,
  kCprTiltHead,
  kCprLiftChin,
  kCprLowerHead,
  kCprPinchNose,
  kCprReleaseNose,
  kCprSealMouth,
  kCprGiveBreath,
  kCprLiftMouth,
  kCprSweepMouth,
  kCprRollOntoSide,
  kCprRollOntoBack,
  kCprRaiseLegs,
  kCprNumActions
};

// Positions in the observation vector. Most hold one of the value enums
// below, so observation[kCprHands] == CprHands::on_chest means the rescuer's
// hands are on the centre of the chest; the last two are counts.
enum CprFeature : std::size_t {
  kCprPosture = 0,   // CprPosture
  kCprHands,         // CprHands
  kCprChest,         // CprChest
  kCprHead,          // CprHead
  kCprChin,          // CprChin
  kCprNose,          // CprNose
  kCprFace,          // CprFace: where the rescuer's face is
  kCprPatient,       // CprPatient: how the patient lies
  kCprLegs,          // CprLegs
  kCprCompressions,  // compressions the manikin has counted since the start
  kCprBreaths,       // breaths that went in since the start
  kCprNumFeatures
};

enum class CprPosture : std::int32_t { kneeling = 0, standing = 1 };
enum class CprHands : std::int32_t {
  at_sides = 0,
  on_chest = 1,       // heel of the hand on the centre of the chest, the other on top
  on_abdomen = 2,     // too low: the classic mistake
  on_head = 3,        // one hand on the forehead, two fingers under the chin
  on_neck = 4,        // feeling for the carotid pulse
  on_shoulders = 5,   // tapping to check responsiveness
  holding_phone = 6,
  in_mouth = 7,       // finger sweep of the mouth
};
enum class CprChest : std::int32_t { at_rest = 0, compressed = 1 /* held down: leaned on */, raised = 2 };
enum class CprHead : std::int32_t { neutral = 0, tilted_back = 1 };
enum class CprChin : std::int32_t { down = 0, lifted = 1 };
enum class CprNose : std::int32_t { open = 0, pinched = 1 };
enum class CprFace : std::int32_t { upright = 0, sealed_over_mouth = 1, ear_to_mouth = 2 };
enum class CprPatient : std::int32_t { on_back = 0, on_side = 1 };
enum class CprLegs : std::int32_t { flat = 0, raised = 1 };

class PLOTS_API CprEnvironment final : public Environment {
 public:
  CprEnvironment();

  int num_actions() const override { return kCprNumActions; }
  std::string action_name(Action action) const override;
  std::size_t observation_size() const override { return kCprNumFeatures; }
  Observation reset() override;
  // What the camera sees, in words, and the last action taken.
  std::string render() const override;
  bool supports_snapshots() const override { return true; }
  void save_state(std::vector<std::int64_t>& words) const override;
  void restore_state(const std::int64_t* words, std::size_t count) override;

 protected:
  void apply_into(Action action, Observation& next) override;

 private:
  struct State {
    CprPosture posture = CprPosture::kneeling;
    CprHands hands = CprHands::at_sides;
    CprChest chest = CprChest::at_rest;
    CprHead head = CprHead::neutral;
    CprChin chin = CprChin::down;
    CprNose nose = CprNose::open;
    CprFace face = CprFace::upright;
    CprPatient patient = CprPatient::on_back;
    CprLegs legs = CprLegs::flat;
    std::int32_t compressions = 0;
    std::int32_t breaths = 0;
  };

  Observation observe() const;
  void observe_into(Observation& observation) const;
  // The hands go elsewhere: what they held is let go (a tilted head falls
  // back, a chest leaned on recoils).
  void move_hands(CprHands to);
  // The face goes elsewhere: a sealed mouth is unsealed and the breath in the
  // chest comes out.
  void move_face(CprFace to);

  State state_;
  Action last_action_ = -1;  // for render() only
  std::size_t steps_ = 0;    // for render() only
};

// The demonstrator's actions. Only the demo recorder (and the tests that
// check it) use them; agents never see them.
PLOTS_API std::vector<Action> cpr_expert_plan();

// The sketch (check, cycle, cycle, cycle, cycle, cycle) and the oracle
// alignment of the expert plan.
PLOTS_API SketchAnnotation cpr_structure();

// The demonstration of the expert plan, as committed in data/demos/cpr.json.
PLOTS_API Demonstration record_cpr_demonstration();

}  // namespace plots

#include "plots/domains/cpr.h"

#include <array>
#include <sstream>

#include "plots/registry.h"

namespace plots {

namespace {

constexpr std::array<const char*, kCprNumActions> kActionNames = {
    "kneel",          "stand_up",    "tap_shoulders",        "call_911",
    "check_pulse",    "check_breathing", "place_hands_on_chest", "place_hands_on_abdomen",
    "compress",       "lean_on_chest", "remove_hands",       "tilt_head",
    "lift_chin",      "lower_head",  "pinch_nose",           "release_nose",
    "seal_mouth",     "give_breath", "lift_mouth",           "sweep_mouth",
    "roll_onto_side", "roll_onto_back", "raise_legs"};

// The procedure (docs/cpr.md has the arithmetic). The Red Cross steps: tap
// the shoulders and shout, call 911, then cycles of 30 compressions and 2
// breaths; five cycles (about two minutes) before the rescuer reassesses.
// 2 + 5 * (1 + 30 + 8) = 197 = the paper's H, with its L = 6 and 2 subtasks.
constexpr int kCompressionsPerCycle = 30;
constexpr int kCycles = 5;

std::vector<Action> check_subtask() { return {kCprTapShoulders, kCprCall911}; }

std::vector<Action> cycle_subtask() {
  std::vector<Action> actions{kCprPlaceHandsOnChest};
  actions.insert(actions.end(), kCompressionsPerCycle, kCprCompress);
  // Open the airway and hold it open, then two breaths; between them the
  // rescuer lifts the mouth to let the chest fall. After the second breath
  // the next cycle's place_hands_on_chest lifts the mouth.
  const std::vector<Action> breaths = {kCprTiltHead, kCprLiftChin, kCprPinchNose, kCprSealMouth,
                                       kCprGiveBreath, kCprLiftMouth, kCprSealMouth, kCprGiveBreath};
  actions.insert(actions.end(), breaths.begin(), breaths.end());
  return actions;
}

std::string describe_hands(CprHands hands) {
  switch (hands) {
    case CprHands::at_sides: return "at the sides";
    case CprHands::on_chest: return "on the centre of the chest";
    case CprHands::on_abdomen: return "on the abdomen (too low)";
    case CprHands::on_head: return "on forehead and chin";
    case CprHands::on_neck: return "on the neck (feeling for a pulse)";
    case CprHands::on_shoulders: return "on the shoulders";
    case CprHands::holding_phone: return "holding a phone (calling 911)";
    case CprHands::in_mouth: return "in the patient's mouth (finger sweep)";
  }
  return "?";
}

std::string describe_face(CprFace face) {
  switch (face) {
    case CprFace::upright: return "upright";
    case CprFace::sealed_over_mouth: return "mouth sealed over the patient's mouth";
    case CprFace::ear_to_mouth: return "ear to the patient's mouth, watching the chest";
  }
  return "?";
}

std::string describe_chest(CprChest chest) {
  switch (chest) {
    case CprChest::at_rest: return "at rest";
    case CprChest::compressed: return "held down (leaned on)";
    case CprChest::raised: return "raised (breath in)";
  }
  return "?";
}

}  // namespace

CprEnvironment::CprEnvironment() = default;

std::string CprEnvironment::action_name(Action action) const {
  if (action < 0 || action >= kCprNumActions) throw ActionOutOfRange("cpr: no action " + std::to_string(action));
  return kActionNames[static_cast<std::size_t>(action)];
}

Observation CprEnvironment::reset() {
  // The scene is safe: the rescuer kneels beside the patient, who lies on
  // the back; the rescuer's hands are at the sides and the manikin's display
  // reads zero.
  state_ = State{};
  last_action_ = -1;
  steps_ = 0;
  return observe();
}

Observation CprEnvironment::observe() const {
  Observation observation;
  observe_into(observation);
  return observation;
}

void CprEnvironment::observe_into(Observation& observation) const {
  observation.resize(kCprNumFeatures);
  observation[kCprPosture] = static_cast<std::int32_t>(state_.posture);
  observation[kCprHands] = static_cast<std::int32_t>(state_.hands);
  observation[kCprChest] = static_cast<std::int32_t>(state_.chest);
  observation[kCprHead] = static_cast<std::int32_t>(state_.head);
  observation[kCprChin] = static_cast<std::int32_t>(state_.chin);
  observation[kCprNose] = static_cast<std::int32_t>(state_.nose);
  observation[kCprFace] = static_cast<std::int32_t>(state_.face);
  observation[kCprPatient] = static_cast<std::int32_t>(state_.patient);
  observation[kCprLegs] = static_cast<std::int32_t>(state_.legs);
  observation[kCprCompressions] = state_.compressions;
  observation[kCprBreaths] = state_.breaths;
}

void CprEnvironment::move_hands(CprHands to) {
  if (state_.hands == to) return;
  if (state_.hands == CprHands::on_head) {
    // Head tilt, chin lift and the pinch are held by the hands.
    state_.head = CprHead::neutral;
    state_.chin = CprChin::down;
    state_.nose = CprNose::open;
  }
  if (state_.hands == CprHands::on_chest && state_.chest == CprChest::compressed) state_.chest = CprChest::at_rest;
  state_.hands = to;
}

void CprEnvironment::move_face(CprFace to) {
  if (state_.face == to) return;
  if (state_.face == CprFace::sealed_over_mouth && state_.chest == CprChest::raised) state_.chest = CprChest::at_rest;
  state_.face = to;
}

namespace {

// A snapshot holds the state, then what render() shows besides it.
struct CprSnapshotTail {
  Action last_action;
  std::size_t steps;
};

}  // namespace

void CprEnvironment::save_state(std::vector<std::int64_t>& words) const {
  append_state_words(state_, words);
  append_state_words(CprSnapshotTail{last_action_, steps_}, words);
}

void CprEnvironment::restore_state(const std::int64_t* words, std::size_t count) {
  if (count != state_word_count<State>() + state_word_count<CprSnapshotTail>()) {
    throw Error("cpr: a snapshot of the wrong size (" + std::to_string(count) + " words)");
  }
  CprSnapshotTail tail{};
  read_state_words(tail, read_state_words(state_, words));
  last_action_ = tail.last_action;
  steps_ = tail.steps;
}

void CprEnvironment::apply_into(Action action, Observation& next) {
  // Every rule keeps the state what a camera sees: an action whose
  // precondition fails changes nothing (the rescuer fumbles), so it shows as
  // a repeated observation, never as a hidden change.
  const bool kneeling = state_.posture == CprPosture::kneeling;
  const bool on_back = state_.patient == CprPatient::on_back;
  switch (static_cast<CprAction>(action)) {
    case kCprKneel:
      state_.posture = CprPosture::kneeling;
      break;
    case kCprStandUp:
      move_hands(CprHands::at_sides);
      move_face(CprFace::upright);
      state_.posture = CprPosture::standing;
      break;
    case kCprTapShoulders:
      if (kneeling) move_hands(CprHands::on_shoulders);
      break;
    case kCprCall911:
      move_hands(CprHands::holding_phone);
      break;
    case kCprCheckPulse:
      if (kneeling) move_hands(CprHands::on_neck);
      break;
    case kCprCheckBreathing:
      if (kneeling) move_face(CprFace::ear_to_mouth);
      break;
    case kCprPlaceHandsOnChest:
      // Arms straight over the chest: the face comes up off the patient.
      if (kneeling && on_back && state_.hands != CprHands::on_chest) {
        move_hands(CprHands::on_chest);
        move_face(CprFace::upright);
      }
      break;
    case kCprPlaceHandsOnAbdomen:
      if (kneeling && on_back && state_.hands != CprHands::on_abdomen) {
        move_hands(CprHands::on_abdomen);
        move_face(CprFace::upright);
      }
      break;
    case kCprCompress:
      // Pushing on the abdomen, or on a chest that has not recoiled, is no
      // compression the manikin counts.
      if (kneeling && on_back && state_.hands == CprHands::on_chest && state_.chest == CprChest::at_rest) {
        ++state_.compressions;
      }
      break;
    case kCprLeanOnChest:
      if (kneeling && on_back && state_.hands == CprHands::on_chest && state_.chest == CprChest::at_rest) {
        state_.chest = CprChest::compressed;
      }
      break;
    case kCprRemoveHands:
      move_hands(CprHands::at_sides);
      break;
    case kCprTiltHead:
      if (kneeling && on_back) {
        move_hands(CprHands::on_head);
        state_.head = CprHead::tilted_back;
      }
      break;
    case kCprLiftChin:
      // The chin lift only opens the airway once the head is back.
      if (state_.hands == CprHands::on_head && state_.head == CprHead::tilted_back) state_.chin = CprChin::lifted;
      break;
    case kCprLowerHead:
      if (state_.hands == CprHands::on_head) {
        state_.head = CprHead::neutral;
        state_.chin = CprChin::down;
      }
      break;
    case kCprPinchNose:
      if (state_.hands == CprHands::on_head) state_.nose = CprNose::pinched;
      break;
    case kCprReleaseNose:
      state_.nose = CprNose::open;
      break;
    case kCprSealMouth:
      // Not while leaning over the chest with straight arms.
      if (kneeling && on_back && state_.hands != CprHands::on_chest && state_.hands != CprHands::on_abdomen) {
        move_face(CprFace::sealed_over_mouth);
      }
      break;
    case kCprGiveBreath:
      // Air reaches the lungs only through an open airway with the nose
      // closed; otherwise it escapes and the chest does not rise.
      if (state_.face == CprFace::sealed_over_mouth && state_.chest == CprChest::at_rest &&
          state_.head == CprHead::tilted_back && state_.chin == CprChin::lifted && state_.nose == CprNose::pinched) {
        state_.chest = CprChest::raised;
        ++state_.breaths;
      }
      break;
    case kCprLiftMouth:
      move_face(CprFace::upright);
      break;
    case kCprSweepMouth:
      if (kneeling && on_back) {
        move_face(CprFace::upright);
        move_hands(CprHands::in_mouth);
      }
      break;
    case kCprRollOntoSide:
      if (kneeling && on_back) {
        move_face(CprFace::upright);
        move_hands(CprHands::at_sides);
        state_.patient = CprPatient::on_side;
        state_.legs = CprLegs::flat;
      }
      break;
    case kCprRollOntoBack:
      if (kneeling && !on_back) {
        move_hands(CprHands::at_sides);
        state_.patient = CprPatient::on_back;
      }
      break;
    case kCprRaiseLegs:
      // Both hands lift the legs (the shock position, wrong here).
      if (kneeling && on_back) {
        move_face(CprFace::upright);
        move_hands(CprHands::at_sides);
        state_.legs = CprLegs::raised;
      }
      break;
    case kCprNumActions:
      break;
  }
  last_action_ = action;
  ++steps_;
  observe_into(next);
}

std::string CprEnvironment::render() const {
  std::ostringstream text;
  text << "after " << steps_ << " actions"
       << (last_action_ >= 0 ? " (last: " + action_name(last_action_) + ")" : std::string()) << "\n";
  text << "  rescuer: " << (state_.posture == CprPosture::kneeling ? "kneeling" : "standing") << ", hands "
       << describe_hands(state_.hands) << ", face " << describe_face(state_.face) << "\n";
  text << "  patient: on the " << (state_.patient == CprPatient::on_back ? "back" : "side") << ", chest "
       << describe_chest(state_.chest) << ", head " << (state_.head == CprHead::tilted_back ? "tilted back" : "neutral")
       << ", chin " << (state_.chin == CprChin::lifted ? "lifted" : "down") << ", nose "
       << (state_.nose == CprNose::pinched ? "pinched" : "open") << ", legs "
       << (state_.legs == CprLegs::raised ? "raised" : "flat") << "\n";
  text << "  manikin display: " << state_.compressions << " compressions, " << state_.breaths << " breaths\n";
  return text.str();
}

std::vector<Action> cpr_expert_plan() {
  std::vector<Action> plan = check_subtask();
  const std::vector<Action> cycle = cycle_subtask();
  for (int i = 0; i < kCycles; ++i) plan.insert(plan.end(), cycle.begin(), cycle.end());
  return plan;
}

SketchAnnotation cpr_structure() {
  SketchAnnotation structure;
  std::vector<std::string> sketch{"check"};
  std::vector<std::size_t> alignment{0};
  std::size_t start = check_subtask().size();
  for (int i = 0; i < kCycles; ++i) {
    sketch.push_back("cycle");
    alignment.push_back(start);
    start += cycle_subtask().size();
  }
  structure.sketch = sketch;
  structure.alignment = alignment;
  return structure;
}

Demonstration record_cpr_demonstration() {
  CprEnvironment environment;
  return record_demonstration("cpr", environment, cpr_expert_plan(), cpr_structure());
}

namespace registrars {

void register_cpr(Registry& registry) {
  EnvironmentEntry entry;
  entry.name = "cpr";
  entry.description =
      "CPR (Red Cross steps): 23 actions, Markov camera observations, H = 197, sketch check + cycle x 5 (30 "
      "compressions, 2 breaths)";
  entry.make = [] { return std::make_unique<CprEnvironment>(); };
  entry.demo_file = "cpr.json";
  entry.record_demo = [] { return record_cpr_demonstration(); };
  entry.table1 = PaperTableRow{4, {{"sketch", {319}}, {"nosketch", {286}}, {"bps", {2005}}, {"oracle", {455}},
                                   {"rmax", {4230}}, {"ucb", {4302}}, {"gail", {25653}}}};
  registry.add(std::move(entry));
}

}  // namespace registrars
}  // namespace plots

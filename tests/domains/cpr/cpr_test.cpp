// The CPR domain: the expert plan and its demo, the Markov property that the
// domain is built around, the rules behind the wrong moves, and what the
// construction implies for BPS and the oracle.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <set>

#include "plots/data_files.h"
#include "plots/domains/cpr.h"
#include "support/test_support.h"

using namespace plots;

namespace {

constexpr std::size_t kHorizon = 197;
constexpr int kActions = 23;

Observation step_from(const CprEnvironment& state, Action action) {
  CprEnvironment copy = state;  // the environment is a value: copying it forks the state
  return copy.step(action);
}

// The actions of sketch element j of the expert plan.
std::vector<Action> element_actions(const std::vector<Action>& plan, const SketchAnnotation& structure, std::size_t j) {
  const auto& alignment = *structure.alignment;
  const std::size_t end = j + 1 < alignment.size() ? alignment[j + 1] : plan.size();
  return {plan.begin() + static_cast<std::ptrdiff_t>(alignment[j]), plan.begin() + static_cast<std::ptrdiff_t>(end)};
}

// Mean episodes of `agent` on the committed demo over seeds 1..seeds.
double mean_episodes(const std::string& agent, int seeds) {
  double total = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const LearnResult result = testing::learn_registered("cpr", agent, static_cast<std::uint64_t>(seed));
    REQUIRE(result.learned());
    CHECK(result.backtracks == 0);
    CHECK(result.episodes <= 1 + kHorizon * (kActions - 1));
    total += static_cast<double>(result.episodes);
  }
  return total / seeds;
}

}  // namespace

TEST_CASE("CPR: the expert plan reproduces the committed demo, with the paper's H, L and subtask count") {
  const Demonstration demo = Registry::builtin().default_demo("cpr");
  CprEnvironment environment;
  const std::vector<Action> plan = cpr_expert_plan();
  REQUIRE(plan.size() == kHorizon);
  CHECK(demo.horizon() == kHorizon);
  CHECK(rollout(environment, plan) == demo.observations);

  REQUIRE(demo.sketch());
  REQUIRE(demo.alignment());
  CHECK(*demo.sketch() == *cpr_structure().sketch);
  CHECK(*demo.alignment() == *cpr_structure().alignment);
  CHECK(*demo.sketch() == std::vector<std::string>{"check", "cycle", "cycle", "cycle", "cycle", "cycle"});
  CHECK(*demo.alignment() == std::vector<std::size_t>{0, 2, 41, 80, 119, 158});
}

TEST_CASE("CPR: the committed demo is, byte for byte, what the expert plan records") {
  // What `plots-demos` checks: regenerating data/demos/cpr.json changes nothing.
  CHECK(demonstration_to_json(record_cpr_demonstration()) == read_text_file(data_path("demos/cpr.json")));
}

TEST_CASE("CPR: the check, then five identical cycles of 30 compressions and 2 breaths") {
  const std::vector<Action> plan = cpr_expert_plan();
  const SketchAnnotation structure = cpr_structure();
  CHECK(element_actions(plan, structure, 0) == std::vector<Action>{kCprTapShoulders, kCprCall911});

  const std::vector<Action> cycle = element_actions(plan, structure, 1);
  for (std::size_t j = 2; j < structure.sketch->size(); ++j) CHECK(element_actions(plan, structure, j) == cycle);
  REQUIRE(cycle.size() == 39);
  CHECK(cycle.front() == kCprPlaceHandsOnChest);
  CHECK(std::vector<Action>(cycle.begin() + 1, cycle.begin() + 31) == std::vector<Action>(30, kCprCompress));
  CHECK(std::vector<Action>(cycle.begin() + 31, cycle.end()) ==
        std::vector<Action>{kCprTiltHead, kCprLiftChin, kCprPinchNose, kCprSealMouth, kCprGiveBreath, kCprLiftMouth,
                            kCprSealMouth, kCprGiveBreath});

  // The manikin counted what the Red Cross asks for.
  const Observation end = Registry::builtin().default_demo("cpr").observations.back();
  CHECK(end[kCprCompressions] == 150);
  CHECK(end[kCprBreaths] == 10);
}

TEST_CASE("CPR: each demonstrated step changes what the camera sees, and exactly one action reproduces it") {
  // This is what makes the domain Markov for plan search and what puts BPS at
  // 1 + H(k-1)/2 episodes: no no-op and no second action can stand in for the
  // demonstrator's.
  const Demonstration demo = Registry::builtin().default_demo("cpr");
  const std::vector<Action> plan = cpr_expert_plan();
  CprEnvironment environment;
  environment.reset();
  for (std::size_t t = 0; t < plan.size(); ++t) {
    INFO("step " << t << " (" << environment.action_name(plan[t]) << ")");
    CHECK(demo.observations[t + 1] != demo.observations[t]);
    int matching = 0;
    for (Action a = 0; a < environment.num_actions(); ++a) matching += step_from(environment, a) == demo.observations[t + 1];
    CHECK(matching == 1);
    environment.step(plan[t]);
  }
}

TEST_CASE("CPR: no observation of the demonstration recurs, so an observation-keyed table learns each step anew") {
  // The manikin's counters only grow, and between two counts something else
  // moves. This is why the paper's RMax+ and UCB+, whose tables are keyed by
  // the observation, pay for every step: about 1 + H(k-1) episodes.
  const Demonstration demo = Registry::builtin().default_demo("cpr");
  const std::set<Observation> distinct(demo.observations.begin(), demo.observations.end());
  CHECK(distinct.size() == demo.observations.size());
}

TEST_CASE("CPR: the rules behind the wrong moves") {
  CprEnvironment environment;
  auto after = [&](const std::vector<Action>& actions) { return rollout(environment, actions).back(); };
  auto at = [](const Observation& observation, CprFeature feature) { return observation[feature]; };
  const auto value = [](auto enumerator) { return static_cast<std::int32_t>(enumerator); };

  // Only a compression on the chest with the chest at rest is counted.
  CHECK(at(after({kCprPlaceHandsOnChest, kCprCompress, kCprCompress}), kCprCompressions) == 2);
  CHECK(at(after({kCprPlaceHandsOnAbdomen, kCprCompress}), kCprCompressions) == 0);
  CHECK(at(after({kCprCompress}), kCprCompressions) == 0);
  // Leaning on the chest keeps it down: no recoil, so nothing is counted
  // until the hands come off.
  const Observation leaning = after({kCprPlaceHandsOnChest, kCprLeanOnChest, kCprCompress});
  CHECK(at(leaning, kCprChest) == value(CprChest::compressed));
  CHECK(at(leaning, kCprCompressions) == 0);
  CHECK(at(after({kCprPlaceHandsOnChest, kCprLeanOnChest, kCprRemoveHands}), kCprChest) == value(CprChest::at_rest));

  // A breath only goes in through an open airway with the nose pinched.
  const std::vector<Action> open_airway = {kCprTiltHead, kCprLiftChin, kCprPinchNose, kCprSealMouth, kCprGiveBreath};
  CHECK(at(after(open_airway), kCprChest) == value(CprChest::raised));
  CHECK(at(after(open_airway), kCprBreaths) == 1);
  CHECK(at(after({kCprTiltHead, kCprLiftChin, kCprSealMouth, kCprGiveBreath}), kCprBreaths) == 0);
  CHECK(at(after({kCprTiltHead, kCprPinchNose, kCprSealMouth, kCprGiveBreath}), kCprBreaths) == 0);
  // The chin lifts only with the head tilted back.
  CHECK(at(after({kCprTiltHead, kCprLowerHead, kCprLiftChin}), kCprChin) == value(CprChin::down));

  // The airway is held by the hands: moving them to the chest lets it go,
  // and lifts the face, so the breath comes out (the count stays).
  Observation back_to_chest = after({kCprTiltHead, kCprLiftChin, kCprPinchNose, kCprSealMouth, kCprGiveBreath,
                                     kCprPlaceHandsOnChest});
  CHECK(back_to_chest[kCprBreaths] == 1);
  back_to_chest[kCprBreaths] = 0;
  CHECK(back_to_chest == after({kCprPlaceHandsOnChest}));

  // The recovery position and the shock position are recognisable, and wrong here.
  const Observation on_side = after({kCprRollOntoSide});
  CHECK(at(on_side, kCprPatient) == value(CprPatient::on_side));
  CHECK(at(after({kCprRollOntoSide, kCprPlaceHandsOnChest, kCprCompress}), kCprCompressions) == 0);
  CHECK(at(after({kCprRaiseLegs}), kCprLegs) == value(CprLegs::raised));
  // Standing up, the rescuer reaches nothing.
  CHECK(after({kCprStandUp, kCprPlaceHandsOnChest}) == after({kCprStandUp}));
  CHECK(after({kCprStandUp, kCprKneel}) == environment.reset());

  // Every action has a distinct snake_case name.
  std::set<std::string> names;
  for (Action a = 0; a < environment.num_actions(); ++a) names.insert(environment.action_name(a));
  CHECK(names.size() == kActions);
  CHECK(environment.num_actions() == kActions);
}

TEST_CASE("CPR: BPS never backtracks and needs about 1 + H(k-1)/2 episodes") {
  // Markov observations and exactly one matching action per step (above):
  // at each step the correct action sits at a uniform position in BPS's
  // random order of untried actions, so the failures there are uniform on
  // {0..k-1}: mean (k-1)/2 = 11, variance (k^2-1)/12 = 44. Over H = 197 steps
  // the episode count is 1 + the failures: mean 2168, sd sqrt(197*44) = 93.1,
  // so the mean of 20 seeds has sd 20.8 and lies within 4 sd (83) of 2168
  // but for a 1-in-15000 chance. No run can exceed 1 + H(k-1) = 4335.
  CHECK(std::abs(mean_episodes("bps", 20) - 2168.0) < 83.0);
}

TEST_CASE("CPR: the oracle pays BPS's rate on the first check and the first cycle only") {
  // With the true alignment the oracle's suggestion inside a repeated
  // element is the action that element's first instance took, which is
  // right (every cycle is the same and the domain is Markov). It searches
  // like BPS only in the U = 2 + 39 = 41 steps of first instances: mean
  // 1 + 41 * 11 = 452 episodes, sd sqrt(41*44) = 42.5, so the mean of 20
  // seeds (sd 9.5) lies within 4 sd (38) of 452. The paper's BPSOSA: 455.
  CHECK(std::abs(mean_episodes("oracle", 20) - 452.0) < 38.0);
}

TEST_CASE("CPR: the rendering names what the camera sees") {
  CprEnvironment environment;
  rollout(environment, {kCprPlaceHandsOnChest, kCprCompress, kCprLeanOnChest});
  const std::string picture = environment.render();
  CHECK(picture.find("after 3 actions (last: lean_on_chest)") != std::string::npos);
  CHECK(picture.find("hands on the centre of the chest") != std::string::npos);
  CHECK(picture.find("chest held down (leaned on)") != std::string::npos);
  CHECK(picture.find("manikin display: 1 compressions, 0 breaths") != std::string::npos);
}

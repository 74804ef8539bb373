// The CPR domain: the expert plan and its demo, the Markov property that the
// domain is built around, the rules behind the wrong moves, and learning.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <set>

#include "plots/domains/cpr.h"
#include "support/test_support.h"

using namespace plots;

namespace {

constexpr std::size_t kHorizon = 197;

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
  CHECK(demo.sketch()->size() == 6);
  CHECK(std::set<std::string>(demo.sketch()->begin(), demo.sketch()->end()) ==
        std::set<std::string>{"compressions", "breaths"});
}

TEST_CASE("CPR: recurring labels name the same actions; compressions hide a repeated push-release pair") {
  const std::vector<Action> plan = cpr_expert_plan();
  const SketchAnnotation structure = cpr_structure();
  const auto& sketch = *structure.sketch;
  std::map<std::string, std::vector<Action>> first_instance;
  for (std::size_t j = 0; j < sketch.size(); ++j) {
    std::vector<Action> actions = element_actions(plan, structure, j);
    if (j + 1 == sketch.size()) {
      // The closing reassessment: 3 does not divide 197, so two actions end
      // the last element beyond the repeated breaths (docs/cpr.md).
      REQUIRE(actions.size() >= 2);
      CHECK(std::vector<Action>(actions.end() - 2, actions.end()) ==
            std::vector<Action>{kCprLiftMouth, kCprCheckBreathing});
      actions.resize(actions.size() - 2);
    }
    auto [it, fresh] = first_instance.try_emplace(sketch[j], actions);
    if (!fresh) CHECK(actions == it->second);
  }
  const std::vector<Action>& compressions = first_instance.at("compressions");
  REQUIRE(compressions.size() == 57);
  CHECK(compressions.front() == kCprPlaceHandsOnChest);
  for (std::size_t i = 1; i < compressions.size(); i += 2) {
    CHECK(compressions[i] == kCprPush);
    CHECK(compressions[i + 1] == kCprRelease);
  }
  CHECK(first_instance.at("breaths").size() == 8);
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

TEST_CASE("CPR: the rules behind the wrong moves") {
  CprEnvironment environment;
  auto after = [&](const std::vector<Action>& actions) { return rollout(environment, actions).back(); };
  auto at = [](const Observation& observation, CprFeature feature) { return observation[feature]; };
  const auto value = [](auto enumerator) { return static_cast<std::int32_t>(enumerator); };

  // Pushing on the abdomen, or with the hands off the chest, compresses nothing.
  CHECK(at(after({kCprPlaceHandsOnAbdomen, kCprPush}), kCprChest) == value(CprChest::at_rest));
  CHECK(at(after({kCprPush}), kCprChest) == value(CprChest::at_rest));
  CHECK(at(after({kCprPlaceHandsOnChest, kCprPush}), kCprChest) == value(CprChest::compressed));
  // Taking the hands off a compressed chest lets it recoil.
  CHECK(at(after({kCprPlaceHandsOnChest, kCprPush, kCprRemoveHands}), kCprChest) == value(CprChest::at_rest));

  // A breath only goes in through an open airway with the nose pinched.
  const std::vector<Action> open_airway = {kCprTiltHead, kCprLiftChin, kCprPinchNose, kCprSealMouth, kCprGiveBreath};
  CHECK(at(after(open_airway), kCprChest) == value(CprChest::raised));
  CHECK(at(after({kCprTiltHead, kCprLiftChin, kCprSealMouth, kCprGiveBreath}), kCprChest) == value(CprChest::at_rest));
  CHECK(at(after({kCprTiltHead, kCprPinchNose, kCprSealMouth, kCprGiveBreath}), kCprChest) == value(CprChest::at_rest));
  // The chin lifts only with the head tilted back.
  CHECK(at(after({kCprTiltHead, kCprLowerHead, kCprLiftChin}), kCprChin) == value(CprChin::down));

  // The airway is held by the hands: moving them to the chest lets it go,
  // and lifts the face, so the breath comes out.
  const Observation back_to_chest = after({kCprTiltHead, kCprLiftChin, kCprPinchNose, kCprSealMouth, kCprGiveBreath,
                                           kCprPlaceHandsOnChest});
  CHECK(back_to_chest == after({kCprPlaceHandsOnChest}));

  // The recovery position and the shock position are recognisable, and wrong here.
  const Observation on_side = after({kCprRollOntoSide});
  CHECK(at(on_side, kCprPatient) == value(CprPatient::on_side));
  CHECK(at(after({kCprRollOntoSide, kCprPlaceHandsOnChest, kCprPush}), kCprChest) == value(CprChest::at_rest));
  CHECK(at(after({kCprRaiseLegs}), kCprLegs) == value(CprLegs::raised));
  // Standing up, the rescuer reaches nothing.
  CHECK(after({kCprStandUp, kCprPlaceHandsOnChest}) == after({kCprStandUp}));
  CHECK(after({kCprStandUp, kCprKneel}) == environment.reset());

  // Every action has a distinct snake_case name.
  std::set<std::string> names;
  for (Action a = 0; a < environment.num_actions(); ++a) names.insert(environment.action_name(a));
  CHECK(names.size() == 23);
  CHECK(environment.num_actions() == 23);
}

TEST_CASE("CPR: BPS never backtracks and needs about 1 + H(k-1)/2 episodes") {
  // Markov observations and exactly one matching action per step (above):
  // at each step the correct action sits at a uniform position in BPS's
  // random order of untried actions, so the failures there are uniform on
  // {0..k-1}: mean (k-1)/2 = 11, variance (k^2-1)/12 = 44. Over H = 197 steps
  // the episode count is 1 + the failures: mean 2168, sd sqrt(197*44) = 93.1,
  // so the mean of 20 seeds has sd 20.8 and lies within 4 sd (83) of 2168
  // but for a 1-in-15000 chance. No run can exceed 1 + H(k-1) = 4335.
  const int seeds = 20;
  double total = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const LearnResult result = testing::learn_registered("cpr", "bps", static_cast<std::uint64_t>(seed));
    REQUIRE(result.learned());
    CHECK(result.backtracks == 0);
    CHECK(result.episodes <= 1 + kHorizon * 22);
    total += static_cast<double>(result.episodes);
  }
  CHECK(std::abs(total / seeds - 2168.0) < 83.0);
}

TEST_CASE("CPR: the rendering names what the camera sees") {
  CprEnvironment environment;
  rollout(environment, {kCprPlaceHandsOnChest, kCprPush});
  const std::string picture = environment.render();
  CHECK(picture.find("after 2 actions (last: push)") != std::string::npos);
  CHECK(picture.find("hands on the centre of the chest") != std::string::npos);
  CHECK(picture.find("chest compressed") != std::string::npos);
}

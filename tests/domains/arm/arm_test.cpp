// The Box2D arm: its demo and sketch, bit-identical replays with two and
// three links, its kinematics, and the refusal of bad specs and actions. The
// contract checks every continuous environment gets are in
// tests/conformance.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "plots/continuous/continuous.h"
#include "support/test_support.h"

using namespace plots;
using Catch::Contains;

namespace {

std::vector<ContinuousAction> random_plan(const ActionBounds& bounds, std::size_t length, std::uint64_t seed) {
  Rng rng = make_rng(seed, 0x74657374ull);  // "test"
  std::vector<ContinuousAction> plan;
  for (std::size_t t = 0; t < length; ++t) {
    ContinuousAction action(bounds.lower.size());
    for (Eigen::Index i = 0; i < action.size(); ++i) {
      action[i] = bounds.lower[i] + uniform_unit(rng) * (bounds.upper[i] - bounds.lower[i]);
    }
    plan.push_back(action);
  }
  return plan;
}

bool identical(const std::vector<ContinuousObservation>& a, const std::vector<ContinuousObservation>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t t = 0; t < a.size(); ++t) {
    if (a[t].size() != b[t].size() || a[t] != b[t]) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("The arm demo is the stirring procedure with its sketch") {
  const ContinuousDemonstration demo = continuous_section(builtin_with_continuous()).default_demo("arm");
  CHECK(demo.horizon() == 34);
  CHECK(demo.horizon() >= 20);
  CHECK(demo.tolerance == kArmDemoTolerance);
  REQUIRE(demo.structure.sketch);
  CHECK(*demo.structure.sketch == std::vector<std::string>{"reach", "stir", "stir", "stir", "withdraw"});
  CHECK(*demo.structure.alignment == std::vector<std::size_t>{0, 5, 13, 21, 29});

  // The three strokes are the same actions from nearly the same posture, so
  // they trace nearly the same loop: within the tolerance of each other, but
  // not identical (each stroke starts where the last one's motor transients
  // left the arm). A learner's matched posture is off by up to another
  // tolerance, which is why a replayed stroke often needs polishing.
  const std::size_t first = 5;
  const std::size_t stroke = 8;
  double largest_gap = 0.0;
  for (std::size_t k = 1; k <= stroke; ++k) {
    largest_gap = std::max(largest_gap, (demo.observations[first + stroke + k] - demo.observations[first + k]).norm());
  }
  CHECK(largest_gap > 0.0);
  CHECK(largest_gap < demo.tolerance);

  // The spoon stays in the bowl while stirring.
  ArmEnvironment arm;
  for (std::size_t t = first + 1; t <= first + 3 * stroke; ++t) {
    CHECK((demo.observations[t] - arm.spec().bowl_center).norm() < arm.spec().bowl_radius);
  }
}

TEST_CASE("The same arm plan gives bit-identical observations, also with three links") {
  const auto expert = arm_stirring_expert_plan();
  ArmEnvironment arm;
  const auto once = continuous_rollout(arm, expert);
  const auto twice = continuous_rollout(arm, expert);
  CHECK(identical(once, twice));
  CHECK(identical(once, record_arm_demonstration().observations));

  ArmSpec three;
  three.link_lengths = {0.9, 0.6, 0.4};
  three.initial_angles = {1.0, -0.5, -0.5};
  ArmEnvironment three_links(three);
  CHECK(three_links.action_dimension() == 3);
  const auto plan = random_plan(three_links.action_bounds(), 12, 5);
  CHECK(identical(continuous_rollout(three_links, plan), continuous_rollout(three_links, plan)));
  CHECK(three_links.action_component_name(2) == "wrist_speed");
}

TEST_CASE("The arm moves its end effector by about speed times hold time") {
  // Sanity of the physics: with the shoulder alone turning at w rad/s for
  // 10 steps of 1/60 s, the rigid arm rotates by about w / 6 rad about the
  // origin (the motor needs a step to reach its speed, hence the slack).
  ArmEnvironment arm;
  const ContinuousObservation start = arm.reset();
  const ContinuousObservation end = arm.step((ContinuousAction(2) << 1.2, 0.0).finished());
  const double turned = std::atan2(end[1], end[0]) - std::atan2(start[1], start[0]);
  CHECK(turned == Approx(1.2 / 6.0).epsilon(0.1));
  // The elbow's motor holds it at zero speed, up to the jolt of the
  // shoulder's first physics step (a fraction of a degree), so the spoon's
  // distance from the shoulder barely changes.
  CHECK(end.norm() == Approx(start.norm()).epsilon(0.01));
}

TEST_CASE("Invalid arm specs are refused") {
  ArmSpec one_link;
  one_link.link_lengths = {1.0};
  one_link.initial_angles = {0.0};
  CHECK_THROWS_WITH(ArmEnvironment(one_link), Contains("2 or 3 links"));
  ArmSpec mismatched;
  mismatched.initial_angles = {0.0};
  CHECK_THROWS_WITH(ArmEnvironment(mismatched), Contains("1 initial angles for 2 links"));
  ArmSpec no_speed;
  no_speed.speed_limit = 0.0;
  CHECK_THROWS_AS(ArmEnvironment(no_speed), InputError);
}

TEST_CASE("An out-of-bounds action names the component and its bounds") {
  ArmEnvironment arm;
  arm.reset();
  CHECK_THROWS_WITH(arm.step((ContinuousAction(2) << 0.0, 2.5).finished()),
                    Contains("component 1 = 2.5 is outside its bounds [-2, 2]"));
}

TEST_CASE("arm(...) chooses an arm of those parameters and the expert's demo recorded on it") {
  const ContinuousSection& section = continuous_section(builtin_with_continuous());
  // The defaults: the committed demo, the default arm.
  const ContinuousEnvironmentChoice plain = section.choose_environment("arm");
  CHECK(plain.spec() == "arm");
  CHECK(plain.demo_origin == DemoOrigin::committed);
  const ContinuousDemonstration committed = plain.demo();
  CHECK(committed.source.find("arm.json") != std::string::npos);
  CHECK(plain.parameters.real("speed_limit") == 2.0);

  const ContinuousEnvironmentChoice slower = section.choose_environment("arm(speed_limit=1.5,bowl_radius=0.25)");
  CHECK(slower.spec() == "arm(bowl_radius=0.25,speed_limit=1.5)");
  CHECK(slower.demo_origin == DemoOrigin::recorded);
  auto arm = slower.make();
  CHECK(arm->action_bounds().upper == Eigen::Vector2d(1.5, 1.5));
  const auto& built = dynamic_cast<const ArmEnvironment&>(*arm);
  CHECK(built.spec().bowl_radius == 0.25);
  // The demo is the expert plan's on that arm: its observations are what the
  // plan reaches there, and the speed limit does not change the path (every
  // expert speed is within 1.5 rad/s), so they are the committed demo's.
  const ContinuousDemonstration recorded = slower.demo();
  CHECK(recorded.environment == "arm");
  CHECK(identical(recorded.observations, continuous_rollout(*arm, arm_stirring_expert_plan())));
  CHECK(identical(recorded.observations, committed.observations));
  CHECK(recorded.structure.sketch == committed.structure.sketch);

  // A longer forearm moves the spoon: another demonstration.
  const ContinuousEnvironmentChoice longer = section.choose_environment("arm(forearm_length=0.85)");
  auto longer_arm = longer.make();
  CHECK(dynamic_cast<const ArmEnvironment&>(*longer_arm).spec().link_lengths == std::vector<double>{1.0, 0.85});
  CHECK(longer.demo().observations.back() != committed.observations.back());
}

TEST_CASE("arm(...) refuses values the expert plan cannot demonstrate, naming the parameter") {
  const ContinuousSection& section = continuous_section(builtin_with_continuous());
  CHECK_THROWS_WITH(section.choose_environment("arm(speed_limit=1.2)"),
                    Contains("arm(speed_limit=1.2): speed_limit 1.2 rad/s is below the expert plan's fastest joint "
                             "speed, 1.47 rad/s"));
  CHECK_THROWS_WITH(section.choose_environment("arm(forearm_length=0.6)"),
                    Contains("the expert plan does not reach the bowl") && Contains("with forearm_length=0.6"));
  CHECK_THROWS_WITH(section.choose_environment("arm(bowl_radius=0.2)"),
                    Contains("outside bowl_radius 0.2") && Contains("with bowl_radius=0.2"));
  CHECK_THROWS_WITH(section.choose_environment("arm(bowl_radius=-1)"), Contains("bowl_radius is -1; it must be positive"));
  CHECK_THROWS_WITH(section.choose_environment("arm(upper_arm_length=0)"),
                    Contains("upper_arm_length is 0; it must be positive"));
  CHECK_THROWS_WITH(section.choose_environment("arm(physics_steps_per_action=0)"),
                    Contains("physics_steps_per_action is 0; it must be 1 to 1000"));
  CHECK_THROWS_WITH(section.choose_environment("arm(elbow=2)"),
                    Contains("environment 'arm' has no parameter 'elbow'") && Contains("forearm_length (real, default 0.8)"));
  CHECK_THROWS_WITH(section.choose_environment("arm(speed_limit=fast)"), Contains("speed_limit"));
}

// The `arm` environment: a planar arm of two (or three) links on revolute
// joints, simulated with Box2D, seen from above on a table (gravity off). An
// action is the joints' target speeds in rad/s, bounded, which the joint
// motors hold for a fixed number of physics steps; the observation is the
// end effector's position (x, y) in metres, what a camera tracking the spoon
// records. With two links that position also fixes the arm's posture (the
// elbow cannot flip without straightening the arm), so the observation is a
// faithful summary of the state except for the joints' speeds, which the
// motors override within a physics step or two. Every reset builds a fresh
// Box2D world, so the same plan gives bit-identical observations. The
// demonstrated procedure (record_arm_demonstration) reaches into a bowl,
// stirs it with three identical strokes and withdraws.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plots/continuous/demonstration.h"
#include "plots/continuous/environment.h"
#include "plots/export.h"

namespace plots {

struct PLOTS_API ArmSpec {
  // Link lengths from the shoulder out (m); two or three links. The
  // registered `arm` has two: with three, the spoon's position hides the
  // posture, and a subtask learned in one posture replays badly in another.
  std::vector<double> link_lengths = {1.0, 0.8};
  // Initial joint angles (rad): the first link's angle from the x axis, then
  // each link's angle relative to the previous one. Same length as the links.
  std::vector<double> initial_angles = {2.12, -1.87};
  // Every joint's target speed is bounded to [-speed_limit, speed_limit] rad/s.
  double speed_limit = 2.0;
  // An action is held for this many physics steps of `time_step` seconds.
  int physics_steps_per_action = 10;
  double time_step = 1.0 / 60.0;
  // Motor torque limit (N m); high enough that a joint reaches its target
  // speed within a physics step or two, so an action is close to "turn by
  // speed * hold time".
  double max_motor_torque = 200.0;
  double link_width = 0.08;
  // The bowl the procedure stirs: a landmark for pictures only (the spoon
  // passes over it; it has no physics).
  Eigen::Vector2d bowl_center = Eigen::Vector2d(1.05, 0.45);
  double bowl_radius = 0.3;
};

class PLOTS_API ArmEnvironment final : public ContinuousEnvironment {
 public:
  // Throws InputError for an invalid spec (not 2 or 3 links, non-positive
  // lengths, mismatched angles, non-positive limits or steps).
  explicit ArmEnvironment(ArmSpec spec = {});
  ~ArmEnvironment() override;
  ArmEnvironment(const ArmEnvironment&) = delete;
  ArmEnvironment& operator=(const ArmEnvironment&) = delete;

  ActionBounds action_bounds() const override;
  std::string action_component_name(std::size_t index) const override;
  std::size_t observation_dimension() const override { return 2; }
  ContinuousObservation reset() override;
  std::string render() const override;
  std::vector<SceneShape> scene() const override;

  const ArmSpec& spec() const { return spec_; }

  // The Box2D world and bodies; opaque, so Box2D stays out of the public
  // headers.
  struct World;

  // Positions of the shoulder, every joint and the end effector, in order.
  std::vector<Eigen::Vector2d> joint_positions() const;

 protected:
  ContinuousObservation apply(const ContinuousAction& action) override;

 private:
  ArmSpec spec_;
  std::unique_ptr<World> world_;
};

// The registered name, the committed demo's tolerance (m), and its file
// under data/demos/.
inline constexpr const char* kArmEnvironmentName = "arm";
inline constexpr double kArmDemoTolerance = 0.02;
inline constexpr const char* kArmDemoFile = "arm.json";

// The expert's joint speeds for the default ArmSpec: reach the bowl (5
// actions), three identical stirring strokes (8 actions each), withdraw (5
// actions); H = 34. Used only to record the demonstration.
PLOTS_API std::vector<ContinuousAction> arm_stirring_expert_plan();

// Its sketch ["reach", "stir", "stir", "stir", "withdraw"] and alignment.
PLOTS_API SketchAnnotation arm_stirring_structure();

// The demonstration of the expert plan in a default ArmEnvironment (what
// data/demos/arm.json holds).
PLOTS_API ContinuousDemonstration record_arm_demonstration();

// The same plan's demonstration in an arm built from `spec`: what
// `arm(key=value,...)` learns from. The registered entry refuses a spec for
// which the plan's actions leave the action box or its spoon does not stir
// inside the bowl.
PLOTS_API ContinuousDemonstration record_arm_demonstration(const ArmSpec& spec);

}  // namespace plots

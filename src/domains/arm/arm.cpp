#include "plots/domains/arm.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include <box2d/box2d.h>

#include "plots/continuous/registry.h"

namespace plots {

// A fresh Box2D world per reset: Box2D's results depend on its internal
// state (contact caches, warm-starting impulses, allocation order), so
// rebuilding it is what makes every episode start from bit-identical state.
struct ArmEnvironment::World {
  b2World world{b2Vec2(0.0f, 0.0f)};  // seen from above: no gravity
  std::vector<b2Body*> links;
  std::vector<b2RevoluteJoint*> joints;
};

namespace {

constexpr int kVelocityIterations = 8;
constexpr int kPositionIterations = 3;

void validate(const ArmSpec& spec) {
  const std::size_t links = spec.link_lengths.size();
  if (links != 2 && links != 3) {
    throw InputError("arm: needs 2 or 3 links, got " + std::to_string(links));
  }
  if (spec.initial_angles.size() != links) {
    throw InputError("arm: " + std::to_string(spec.initial_angles.size()) + " initial angles for " +
                     std::to_string(links) + " links");
  }
  for (std::size_t i = 0; i < links; ++i) {
    if (!(spec.link_lengths[i] > 0.0) || !std::isfinite(spec.link_lengths[i])) {
      throw InputError("arm: link " + std::to_string(i) + " must have a positive finite length");
    }
    if (!std::isfinite(spec.initial_angles[i])) throw InputError("arm: initial angle " + std::to_string(i) + " is not finite");
  }
  if (!(spec.speed_limit > 0.0) || !std::isfinite(spec.speed_limit)) throw InputError("arm: speed_limit must be positive");
  if (spec.physics_steps_per_action < 1) throw InputError("arm: physics_steps_per_action must be at least 1");
  if (!(spec.time_step > 0.0) || !std::isfinite(spec.time_step)) throw InputError("arm: time_step must be positive");
  if (!(spec.max_motor_torque > 0.0)) throw InputError("arm: max_motor_torque must be positive");
  if (!(spec.link_width > 0.0)) throw InputError("arm: link_width must be positive");
  if (!(spec.bowl_radius > 0.0) || !std::isfinite(spec.bowl_radius)) throw InputError("arm: bowl_radius must be positive");
}

void build(ArmEnvironment::World& world, const ArmSpec& spec);

}  // namespace

ArmEnvironment::ArmEnvironment(ArmSpec spec) : spec_(std::move(spec)) {
  validate(spec_);
  reset();
}

ArmEnvironment::~ArmEnvironment() = default;

ActionBounds ArmEnvironment::action_bounds() const {
  const Eigen::Index joints = static_cast<Eigen::Index>(spec_.link_lengths.size());
  return ActionBounds{Eigen::VectorXd::Constant(joints, -spec_.speed_limit),
                      Eigen::VectorXd::Constant(joints, spec_.speed_limit)};
}

std::string ArmEnvironment::action_component_name(std::size_t index) const {
  static const char* const kNames[] = {"shoulder_speed", "elbow_speed", "wrist_speed"};
  if (index >= spec_.link_lengths.size()) throw ActionOutOfRange("arm: no action component " + std::to_string(index));
  return kNames[index];
}

namespace {

void build(ArmEnvironment::World& world, const ArmSpec& spec) {
  b2BodyDef base_definition;  // static, at the origin: the shoulder's mount
  b2Body* previous = world.world.CreateBody(&base_definition);
  world.world.SetAllowSleeping(false);

  double angle = 0.0;
  double joint_x = 0.0;
  double joint_y = 0.0;
  for (std::size_t i = 0; i < spec.link_lengths.size(); ++i) {
    const double length = spec.link_lengths[i];
    angle += spec.initial_angles[i];
    const double direction_x = std::cos(angle);
    const double direction_y = std::sin(angle);

    b2BodyDef definition;
    definition.type = b2_dynamicBody;
    definition.position.Set(static_cast<float>(joint_x + 0.5 * length * direction_x),
                            static_cast<float>(joint_y + 0.5 * length * direction_y));
    definition.angle = static_cast<float>(angle);
    b2Body* link = world.world.CreateBody(&definition);

    b2PolygonShape shape;
    shape.SetAsBox(static_cast<float>(0.5 * length), static_cast<float>(0.5 * spec.link_width));
    b2FixtureDef fixture;
    fixture.shape = &shape;
    fixture.density = 1.0f;
    // One negative group: links never collide with each other, so the
    // dynamics stay smooth in the actions (no contacts to switch on and off).
    fixture.filter.groupIndex = -1;
    link->CreateFixture(&fixture);

    b2RevoluteJointDef joint;
    joint.Initialize(previous, link, b2Vec2(static_cast<float>(joint_x), static_cast<float>(joint_y)));
    joint.enableMotor = true;
    joint.motorSpeed = 0.0f;
    joint.maxMotorTorque = static_cast<float>(spec.max_motor_torque);
    world.joints.push_back(static_cast<b2RevoluteJoint*>(world.world.CreateJoint(&joint)));
    world.links.push_back(link);

    joint_x += length * direction_x;
    joint_y += length * direction_y;
    previous = link;
  }
}

ContinuousObservation end_effector(const ArmEnvironment::World& world, const ArmSpec& spec) {
  const b2Vec2 tip = world.links.back()->GetWorldPoint(b2Vec2(static_cast<float>(0.5 * spec.link_lengths.back()), 0.0f));
  ContinuousObservation observation(2);
  observation << static_cast<double>(tip.x), static_cast<double>(tip.y);
  return observation;
}

}  // namespace

ContinuousObservation ArmEnvironment::reset() {
  world_ = std::make_unique<World>();
  build(*world_, spec_);
  return end_effector(*world_, spec_);
}

ContinuousObservation ArmEnvironment::apply(const ContinuousAction& action) {
  for (std::size_t i = 0; i < world_->joints.size(); ++i) {
    world_->joints[i]->SetMotorSpeed(static_cast<float>(action[static_cast<Eigen::Index>(i)]));
  }
  const float time_step = static_cast<float>(spec_.time_step);
  for (int k = 0; k < spec_.physics_steps_per_action; ++k) {
    world_->world.Step(time_step, kVelocityIterations, kPositionIterations);
  }
  return end_effector(*world_, spec_);
}

std::vector<Eigen::Vector2d> ArmEnvironment::joint_positions() const {
  std::vector<Eigen::Vector2d> points;
  points.emplace_back(0.0, 0.0);
  for (std::size_t i = 0; i < world_->links.size(); ++i) {
    const float half = static_cast<float>(0.5 * spec_.link_lengths[i]);
    const b2Vec2 end = world_->links[i]->GetWorldPoint(b2Vec2(half, 0.0f));
    points.emplace_back(static_cast<double>(end.x), static_cast<double>(end.y));
  }
  return points;
}

std::string ArmEnvironment::render() const {
  const std::vector<Eigen::Vector2d> points = joint_positions();
  char text[256];
  std::snprintf(text, sizeof text, "end effector at (%.4f, %.4f) m; joint angles", points.back().x(), points.back().y());
  std::string line = text;
  for (std::size_t i = 0; i < world_->joints.size(); ++i) {
    // Box2D measures a joint's angle from its posture at construction.
    const double angle = spec_.initial_angles[i] + static_cast<double>(world_->joints[i]->GetJointAngle());
    std::snprintf(text, sizeof text, " %.4f", angle);
    line += text;
  }
  return line + " rad\n";
}

std::vector<SceneShape> ArmEnvironment::scene() const {
  SceneShape bowl;
  bowl.kind = SceneShape::Kind::circle;
  bowl.label = "bowl";
  bowl.points = {spec_.bowl_center};
  bowl.radius = spec_.bowl_radius;
  SceneShape arm;
  arm.kind = SceneShape::Kind::polyline;
  arm.label = "arm";
  arm.points = joint_positions();
  return {bowl, arm};
}

std::vector<ContinuousAction> arm_stirring_expert_plan() {
  // Joint speeds (rad/s) for shoulder and elbow, each held 1/6 s. They were
  // designed by inverse kinematics through waypoints — a straight reach from
  // the rest pose to the top of a circle of radius 0.22 m round the bowl's
  // centre, eight points round that circle, a straight withdrawal — and
  // rounded to 0.01 rad/s. A stroke's speeds sum to zero per joint, so each
  // stroke brings the arm back to (nearly: the motors take a moment to reach
  // a new speed) the posture it started in, and the three strokes use the
  // very same actions.
  const std::vector<std::array<double, 2>> reach = {
      {-0.92, -0.19}, {-1.02, 0.06}, {-1.06, 0.30}, {-1.07, 0.54}, {-1.06, 0.76}};
  const std::vector<std::array<double, 2>> stroke = {
      {0.71, -1.46}, {-0.23, -1.12}, {-1.07, -0.02}, {-0.97, 1.09},
      {-0.39, 1.47}, {0.20, 1.03},   {0.74, 0.02},   {1.01, -1.01}};
  const std::vector<std::array<double, 2>> withdraw = {
      {1.29, -0.79}, {1.28, -0.44}, {1.21, -0.08}, {1.06, 0.29}, {0.82, 0.64}};

  std::vector<ContinuousAction> plan;
  auto append = [&plan](const std::vector<std::array<double, 2>>& speeds) {
    for (const auto& s : speeds) plan.push_back((ContinuousAction(2) << s[0], s[1]).finished());
  };
  append(reach);
  for (int i = 0; i < 3; ++i) append(stroke);
  append(withdraw);
  return plan;
}

SketchAnnotation arm_stirring_structure() {
  SketchAnnotation structure;
  structure.sketch = std::vector<std::string>{"reach", "stir", "stir", "stir", "withdraw"};
  structure.alignment = std::vector<std::size_t>{0, 5, 13, 21, 29};
  return structure;
}

ContinuousDemonstration record_arm_demonstration() { return record_arm_demonstration(ArmSpec{}); }

ContinuousDemonstration record_arm_demonstration(const ArmSpec& spec) {
  ArmEnvironment arm(spec);
  return record_continuous_demonstration(kArmEnvironmentName, arm, arm_stirring_expert_plan(), kArmDemoTolerance,
                                         arm_stirring_structure());
}

namespace {

// The parameters of `arm(...)`: what a user may change of an ArmSpec and
// the expert plan still make sense of. The initial posture, the link width
// and the time step stay: the expert plan's speeds were designed for that
// posture, and the others change nothing a user would look for.
ParameterSpecs arm_parameters() {
  const ArmSpec defaults;
  return {
      real_parameter("upper_arm_length", defaults.link_lengths[0], "length of the first link, shoulder to elbow (m)"),
      real_parameter("forearm_length", defaults.link_lengths[1], "length of the second link, elbow to spoon (m)"),
      real_parameter("speed_limit", defaults.speed_limit, "bound on every joint's target speed (rad/s)"),
      unsigned_parameter("physics_steps_per_action", static_cast<std::uint64_t>(defaults.physics_steps_per_action),
                         "Box2D steps of 1/60 s an action is held for"),
      real_parameter("bowl_radius", defaults.bowl_radius, "radius of the bowl the spoon stirs in (m)"),
  };
}

// A physics step costs microseconds; this bound keeps one action below a
// second of simulation and the count inside an int.
constexpr std::uint64_t kMostPhysicsStepsPerAction = 1000;

// "arm(speed_limit=1.5)": how messages name the configuration.
std::string arm_label(const Parameters& parameters) { return parameters.spec(kArmEnvironmentName); }

// Every parameter that moves where the expert plan's spoon goes, as the user
// gave them: "forearm_length=0.5, bowl_radius=0.2", for a message saying
// which values keep the plan from the bowl.
std::string given_geometry(const Parameters& parameters) {
  std::string text;
  for (const char* name : {"upper_arm_length", "forearm_length", "physics_steps_per_action", "bowl_radius"}) {
    if (!parameters.given(name)) continue;
    text += (text.empty() ? "" : ", ") + std::string(name) + "=" + format_value(parameters.values().at(name));
  }
  return text;
}

ArmSpec arm_spec_of(const Parameters& parameters) {
  const std::string label = arm_label(parameters);
  ArmSpec spec;
  for (const char* name : {"upper_arm_length", "forearm_length", "speed_limit", "bowl_radius"}) {
    const double value = parameters.real(name);
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw InputError(label + ": " + name + " is " + format_value(value) + "; it must be positive and finite");
    }
  }
  spec.link_lengths = {parameters.real("upper_arm_length"), parameters.real("forearm_length")};
  spec.speed_limit = parameters.real("speed_limit");
  spec.bowl_radius = parameters.real("bowl_radius");
  const std::uint64_t steps = parameters.unsigned_integer("physics_steps_per_action");
  if (steps < 1 || steps > kMostPhysicsStepsPerAction) {
    throw InputError(label + ": physics_steps_per_action is " + std::to_string(steps) + "; it must be 1 to " +
                     std::to_string(kMostPhysicsStepsPerAction));
  }
  spec.physics_steps_per_action = static_cast<int>(steps);
  return spec;
}

// Refuses a configuration in which the expert cannot show the procedure: a
// speed limit below the plan's fastest joint speed (its actions would leave
// the action box), or a geometry in which its reach ends outside the bowl
// (the plan's speeds were designed for the default arm; on a changed one
// they draw another path, which must still start its stirring in the bowl).
void check_expert_plan_fits(const ArmSpec& spec, const Parameters& parameters) {
  const std::string label = arm_label(parameters);
  const std::vector<ContinuousAction> plan = arm_stirring_expert_plan();
  double fastest = 0.0;
  for (const ContinuousAction& action : plan) fastest = std::max(fastest, action.cwiseAbs().maxCoeff());
  if (spec.speed_limit < fastest) {
    throw InputError(label + ": speed_limit " + format_value(spec.speed_limit) +
                     " rad/s is below the expert plan's fastest joint speed, " + format_value(fastest) +
                     " rad/s, so the expert cannot demonstrate the procedure; use speed_limit >= " +
                     format_value(fastest));
  }
  ArmEnvironment arm(spec);
  const std::vector<ContinuousObservation> path = continuous_rollout(arm, plan);
  const std::size_t reach_end = (*arm_stirring_structure().alignment)[1];  // where the first stroke starts
  const double distance = (path[reach_end] - spec.bowl_center).norm();
  if (distance <= spec.bowl_radius) return;
  char where[200];
  std::snprintf(where, sizeof where, "(%.3f, %.3f) m, %.3f m from the bowl's centre (%.2f, %.2f)", path[reach_end].x(),
                path[reach_end].y(), distance, spec.bowl_center.x(), spec.bowl_center.y());
  const std::string given = given_geometry(parameters);
  throw InputError(label + ": the expert plan does not reach the bowl: its reach ends at " + where +
                   ", outside bowl_radius " + format_value(spec.bowl_radius) +
                   (given.empty() ? "" : "; with " + given + " the expert cannot demonstrate the procedure"));
}

ContinuousConfiguredEnvironment configure_arm(const Parameters& parameters) {
  const ArmSpec spec = arm_spec_of(parameters);
  check_expert_plan_fits(spec, parameters);
  ContinuousConfiguredEnvironment configured;
  configured.make = [spec] { return std::make_unique<ArmEnvironment>(spec); };
  configured.record_demo = [spec] { return record_arm_demonstration(spec); };
  return configured;
}

}  // namespace

namespace registrars {

void register_arm_environment(Registry& registry) {
  ContinuousEnvironmentEntry entry;
  entry.name = kArmEnvironmentName;
  entry.description =
      "Box2D planar arm, 2 links, joint speeds in [-2, 2] rad/s; reach a bowl, stir 3 times, withdraw (H = 34)";
  entry.demo_file = kArmDemoFile;
  entry.parameters = arm_parameters();
  entry.configure = configure_arm;
  // The defaults' factory and recorder are the ones of ArmSpec{} (the
  // committed demo was recorded by record_arm_demonstration()).
  entry.make = [] { return std::make_unique<ArmEnvironment>(); };
  entry.record_demo = [] { return record_arm_demonstration(); };
  continuous_section(registry).add(std::move(entry));
}

}  // namespace registrars
}  // namespace plots

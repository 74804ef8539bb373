// The continuous simulator interface: the counterpart of plots::Environment
// for procedures whose actions are bounded real vectors (joint speeds, forces)
// and whose observations are real vectors (positions a camera tracks). It is
// deterministic and resettable exactly like the discrete one, but since two
// real observations are never expected to be equal, a demonstration step
// counts as reproduced when the l2 distance is within a tolerance (see
// continuous/demonstration.h). Only the ContinuousEpisodeRunner resets or
// steps an environment; agents never hold one.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plots/errors.h"
#include "plots/export.h"

namespace plots {

// One action: a point of the environment's action box.
using ContinuousAction = Eigen::VectorXd;

// What a camera records at one moment; its length is fixed per environment.
using ContinuousObservation = Eigen::VectorXd;

// The box every action must lie in, component by component:
// lower[i] <= action[i] <= upper[i]. Both vectors have the action dimension.
struct PLOTS_API ActionBounds {
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
};

// A shape for pictures of the scene (plots-run --plot): a circle (one point,
// the centre, and a radius) or a polyline (its points, radius unused), in
// observation coordinates.
struct PLOTS_API SceneShape {
  enum class Kind { circle, polyline };
  Kind kind = Kind::polyline;
  std::string label;
  std::vector<Eigen::Vector2d> points;
  double radius = 0.0;
};

class PLOTS_API ContinuousEnvironment {
 public:
  virtual ~ContinuousEnvironment() = default;

  // The action box. Constant over the environment's life; lower and upper
  // have the same positive length, are finite and lower <= upper (step()
  // refuses to run an environment whose bounds break this).
  virtual ActionBounds action_bounds() const = 0;

  // A short human name for action component `index`, e.g. "shoulder_speed".
  // The default is "u<index>".
  virtual std::string action_component_name(std::size_t index) const { return "u" + std::to_string(index); }

  // Length of every observation this environment returns.
  virtual std::size_t observation_dimension() const = 0;

  // Puts the simulator in its initial state and returns the initial
  // observation. Callable any number of times; the result is bit-identical
  // every time.
  virtual ContinuousObservation reset() = 0;

  // Applies one action and returns the next observation. Refuses, before the
  // state is touched, an action of the wrong length, with a non-finite
  // component, or outside the bounds (ActionOutOfRange naming the component,
  // its value and its bounds); and refuses to return an observation of the
  // wrong length or with a non-finite value (EnvironmentContractError), so an
  // environment implementer cannot forget either check.
  ContinuousObservation step(const ContinuousAction& action);

  // Number of action components (the length of the bounds).
  std::size_t action_dimension() const { return static_cast<std::size_t>(action_bounds().lower.size()); }

  // A one-line text description of the current state for people. The
  // default says that the environment has none.
  static constexpr const char* kNoRendering = "(this environment has no rendering)\n";
  virtual std::string render() const { return kNoRendering; }

  // Shapes of the current state for figures: landmarks (a bowl) and the
  // body (an arm's links). The default has none.
  virtual std::vector<SceneShape> scene() const { return {}; }

 protected:
  // The transition, called by step() with a valid action. Must be
  // deterministic: its result depends only on the actions since reset(), bit
  // for bit.
  virtual ContinuousObservation apply(const ContinuousAction& action) = 0;
};

using ContinuousEnvironmentFactory = std::function<std::unique_ptr<ContinuousEnvironment>()>;

// Throws EnvironmentContractError unless `bounds` is a valid action box;
// `environment` names it in the message, e.g. "environment 'arm'".
PLOTS_API void check_action_bounds(const ActionBounds& bounds, const std::string& environment);

// Throws ActionOutOfRange unless `action` has the bounds' length, is finite
// and lies in the box. `who` starts the message, e.g. "agent 'cobyla',
// action 3".
PLOTS_API void check_action(const ContinuousAction& action, const ActionBounds& bounds, const std::string& who);

// Runs `plan` from reset() and returns every observation, the initial one
// included. For tests, demo recording and replay checks.
PLOTS_API std::vector<ContinuousObservation> continuous_rollout(ContinuousEnvironment& environment,
                                                      const std::vector<ContinuousAction>& plan);

}  // namespace plots

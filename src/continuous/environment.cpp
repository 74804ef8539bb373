#include "plots/continuous/environment.h"

#include <cmath>

#include "detail/message_number.h"

namespace plots {

void check_action_bounds(const ActionBounds& bounds, const std::string& environment) {
  const std::string who = environment + ": action bounds ";
  if (bounds.lower.size() == 0) throw EnvironmentContractError(who + "are empty; an action needs at least one component");
  if (bounds.lower.size() != bounds.upper.size()) {
    throw EnvironmentContractError(who + "have " + std::to_string(bounds.lower.size()) + " lower but " +
                                   std::to_string(bounds.upper.size()) + " upper values");
  }
  for (Eigen::Index i = 0; i < bounds.lower.size(); ++i) {
    const double lower = bounds.lower[i];
    const double upper = bounds.upper[i];
    if (!std::isfinite(lower) || !std::isfinite(upper) || lower > upper) {
      throw EnvironmentContractError(who + "for component " + std::to_string(i) + " are [" + detail::message_number(lower) + ", " +
                                     detail::message_number(upper) + "]; they must be finite with lower <= upper");
    }
  }
}

void check_action(const ContinuousAction& action, const ActionBounds& bounds, const std::string& who) {
  if (action.size() != bounds.lower.size()) {
    throw ActionOutOfRange(who + " has " + std::to_string(action.size()) + " components but the action space has " +
                           std::to_string(bounds.lower.size()));
  }
  for (Eigen::Index i = 0; i < action.size(); ++i) {
    const double value = action[i];
    if (!std::isfinite(value)) {
      throw ActionOutOfRange(who + ": component " + std::to_string(i) + " is " + detail::message_number(value) + ", not a finite number");
    }
    if (value < bounds.lower[i] || value > bounds.upper[i]) {
      throw ActionOutOfRange(who + ": component " + std::to_string(i) + " = " + detail::message_number(value) + " is outside its bounds [" +
                             detail::message_number(bounds.lower[i]) + ", " + detail::message_number(bounds.upper[i]) + "]");
    }
  }
}

ContinuousObservation ContinuousEnvironment::step(const ContinuousAction& action) {
  const ActionBounds bounds = action_bounds();
  check_action_bounds(bounds, "the environment being stepped");
  check_action(action, bounds, "action");
  ContinuousObservation next = apply(action);
  if (static_cast<std::size_t>(next.size()) != observation_dimension()) {
    throw EnvironmentContractError("environment step returned an observation of " + std::to_string(next.size()) +
                                   " values but observation_dimension() is " + std::to_string(observation_dimension()));
  }
  for (Eigen::Index i = 0; i < next.size(); ++i) {
    if (!std::isfinite(next[i])) {
      throw EnvironmentContractError("environment step returned a non-finite observation value " + detail::message_number(next[i]) +
                                     " at index " + std::to_string(i));
    }
  }
  return next;
}

std::vector<ContinuousObservation> continuous_rollout(ContinuousEnvironment& environment,
                                                      const std::vector<ContinuousAction>& plan) {
  std::vector<ContinuousObservation> observations;
  observations.reserve(plan.size() + 1);
  observations.push_back(environment.reset());
  for (const ContinuousAction& action : plan) observations.push_back(environment.step(action));
  return observations;
}

}  // namespace plots

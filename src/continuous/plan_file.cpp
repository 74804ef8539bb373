#include "plots/continuous/plan_file.h"

#include <cstdio>

#include <nlohmann/json.hpp>

#include "detail/json_fields.h"

namespace plots {

PlanFile plan_file_of(const ContinuousLearnResult& result, DemoOrigin origin) {
  PlanFile plan = plan_file_fields(result, origin);
  plan.kind = kContinuousPlan;
  plan.action_names = result.action_names;
  for (const ContinuousAction& action : result.plan) plan.continuous_plan.emplace_back(action.data(), action.data() + action.size());
  plan.tolerance = result.tolerance;
  return plan;
}

std::vector<ContinuousAction> continuous_actions(const PlanFile& plan) {
  std::vector<ContinuousAction> actions;
  for (const std::vector<double>& values : plan.continuous_plan) {
    actions.push_back(Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size())));
  }
  return actions;
}

namespace {

// As the plan file and the JSON report print them: read back exactly.
std::string values(const Eigen::VectorXd& vector) {
  return nlohmann::json(std::vector<double>(vector.data(), vector.data() + vector.size())).dump();
}

}  // namespace

std::string ContinuousReplayReport::text() const {
  if (reproduced) {
    return replay_text(*this, "", "", "") + " within tolerance " + nlohmann::json(tolerance).dump();
  }
  char distance_text[96];
  std::snprintf(distance_text, sizeof distance_text, ", %.6g apart (tolerance %.6g)", distance, tolerance);
  const std::string divergent_action = action.size() == 0 ? "" : "action " + values(action);
  return replay_text(*this, values(expected), values(reached), divergent_action, distance_text);
}

ContinuousReplayReport replay_continuous_plan(const PlanFile& plan, ContinuousEnvironment& environment,
                                              const ContinuousDemonstration& demo, const std::string& source) {
  if (!plan.continuous()) {
    throw InputError(source + " holds a discrete plan; environment '" + plan.environment_spec +
                     "' is replayed by replay_plan");
  }
  check_tolerance(plan.tolerance, detail::at(source, "tolerance"));
  const std::size_t components = environment.action_dimension();
  if (components != plan.action_names.size()) {
    throw InputError(source + " lists " + std::to_string(plan.action_names.size()) +
                     " action components but environment '" + plan.environment_spec + "' has " +
                     std::to_string(components) + "; it was saved for another version of the environment");
  }
  for (std::size_t i = 0; i < components; ++i) {
    const std::string name = environment.action_component_name(i);
    if (name != plan.action_names[i]) {
      throw InputError(source + ": action component " + std::to_string(i) + " is '" + plan.action_names[i] +
                       "' in the plan file but '" + name + "' in environment '" + plan.environment_spec +
                       "'; it was saved for another version of the environment");
    }
  }
  // An action the environment would refuse is the file's error, found before
  // anything is replayed.
  const std::vector<ContinuousAction> actions = continuous_actions(plan);
  const ActionBounds bounds = environment.action_bounds();
  for (std::size_t t = 0; t < actions.size(); ++t) {
    try {
      check_action(actions[t], bounds, detail::at(source, detail::indexed("plan", t)));
    } catch (const ActionOutOfRange& error) {
      throw InputError(error.what());
    }
  }

  ContinuousReplayReport report;
  report.tolerance = plan.tolerance;
  report.horizon = demo.horizon();
  report.plan_length = actions.size();
  const ContinuousObservation initial = environment.reset();
  if (initial.size() != demo.observations[0].size() || (initial - demo.observations[0]).norm() > plan.tolerance) {
    report.reset_matches = false;
    report.expected = demo.observations[0];
    report.reached = initial;
    report.distance = initial.size() == demo.observations[0].size() ? (initial - demo.observations[0]).norm() : 0.0;
    return report;
  }
  for (std::size_t t = 0; t < actions.size() && t < demo.horizon(); ++t) {
    const ContinuousObservation next = environment.step(actions[t]);
    const double distance = (next - demo.observations[t + 1]).norm();
    if (!(distance <= plan.tolerance)) {
      report.expected = demo.observations[t + 1];
      report.reached = next;
      report.distance = distance;
      report.action = actions[t];
      return report;
    }
    ++report.matched;
  }
  report.reproduced = report.matched == demo.horizon() && actions.size() == demo.horizon();
  return report;
}

}  // namespace plots

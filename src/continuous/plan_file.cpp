#include "plots/continuous/plan_file.h"

#include <cstdio>
#include <optional>

#include <nlohmann/json.hpp>

#include "detail/json_fields.h"

namespace plots {

PlanFile plan_file_of(const ContinuousLearnResult& result, DemoOrigin origin) {
  PlanFile plan = plan_file_fields(result, origin);
  plan.kind = kContinuousPlan;
  plan.action_names = result.action_names;
  for (const ContinuousAction& action : result.plan) {
    plan.continuous_plan.emplace_back(action.data(), action.data() + action.size());
  }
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
  std::vector<std::string> names;
  for (std::size_t i = 0; i < environment.action_dimension(); ++i) names.push_back(environment.action_component_name(i));
  check_plan_action_names(plan, names, source);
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

ContinuousPlanReplay replay_continuous_plan_file(const PlanFile& plan, const Registry& registry,
                                                 const std::string& demo_file, const std::string& source) {
  const ContinuousSection& section = continuous_section(registry);
  ContinuousPlanReplay replay;
  replay.environment = section.choose_environment(plan.environment_spec);
  auto fresh = replay.environment.make();
  // The checks of a discrete replay, in the same order: the environment's
  // parameters and action components, the agent's parameters (when the
  // agent is registered), then the demonstration.
  std::vector<std::string> component_names;
  for (std::size_t i = 0; i < fresh->action_dimension(); ++i) component_names.push_back(fresh->action_component_name(i));
  check_plan_environment(plan, replay.environment.parameters, component_names, source);
  const std::string agent_name = parse_spec(plan.agent_spec, detail::at(source, "agent")).name;
  if (registry.agent_kind(agent_name) == std::optional<std::string>(ContinuousSection::kKind)) {
    check_plan_agent(plan, section.choose_agent(plan.agent_spec).parameters, source);
  }
  const std::string file = !demo_file.empty() ? demo_file : plan.demo_origin == DemoOrigin::file ? plan.demo_source : "";
  DemoOrigin origin = replay.environment.demo_origin;
  if (file.empty()) {
    replay.demo = replay.environment.demo();
  } else {
    replay.demo = load_continuous_demonstration(file);
    origin = DemoOrigin::file;
  }
  if (replay.demo.environment != replay.environment.name) {
    throw InputError(replay.demo.source + ": field 'environment' is " + detail::quoted(replay.demo.environment) +
                     " but " + source + " is a plan for " + detail::quoted(replay.environment.name));
  }
  // The run learned on the demo with the tolerance the file records (the
  // demo's own, or --tolerance's); a demo made in memory is hashed with it.
  replay.demo.tolerance = plan.tolerance;
  check_plan_demo(plan, origin, replay.demo.source, replay.demo.horizon(), continuous_demonstration_sha256(replay.demo),
                  replay.environment.spec(), source);
  replay.report = replay_continuous_plan(plan, *fresh, replay.demo, source);
  return replay;
}

}  // namespace plots

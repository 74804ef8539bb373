#include "plots/continuous/conformance.h"

#include <limits>

#include "detail/conformance_checks.h"

namespace plots {

namespace {

// The continuous kind for the shared checks.
struct ContinuousKind {
  using EnvironmentPtr = std::unique_ptr<ContinuousEnvironment>;
  using Observation = ContinuousObservation;
  using Action = ContinuousAction;

  const ContinuousEnvironmentFactory& factory;
  const ContinuousDemonstration* demo;

  EnvironmentPtr make() const { return factory(); }
  std::size_t default_plan_length() const { return demo ? demo->horizon() : 50; }
  std::vector<Action> random_plan(ContinuousEnvironment& environment, Rng& rng, std::size_t length) const {
    const ActionBounds bounds = environment.action_bounds();
    std::vector<Action> plan;
    for (std::size_t t = 0; t < length; ++t) {
      Action action(bounds.lower.size());
      for (Eigen::Index i = 0; i < action.size(); ++i) {
        action[i] = bounds.lower[i] + uniform_unit(rng) * (bounds.upper[i] - bounds.lower[i]);
      }
      plan.push_back(action);
    }
    return plan;
  }
  Observation reset(ContinuousEnvironment& environment) const { return environment.reset(); }
  Observation step(ContinuousEnvironment& environment, const Action& action) const { return environment.step(action); }
  // Bit for bit: a deterministic simulator repeats itself exactly.
  bool same(const Observation& a, const Observation& b) const { return a.size() == b.size() && a == b; }
  std::size_t declared_size(ContinuousEnvironment& environment) const { return environment.observation_dimension(); }
  std::size_t size(const Observation& observation) const { return static_cast<std::size_t>(observation.size()); }
  std::vector<std::pair<std::string, Action>> out_of_range(ContinuousEnvironment& environment) const {
    const ActionBounds bounds = environment.action_bounds();
    Action above = bounds.upper;
    above[0] += 1.0;
    Action below = bounds.lower;
    below[0] -= 1.0;
    Action not_finite = bounds.lower;
    not_finite[0] = std::numeric_limits<double>::quiet_NaN();
    return {{"an action above the bounds", above},
            {"an action below the bounds", below},
            {"an action with a NaN component", not_finite},
            {"an action of the wrong length", Action::Zero(bounds.lower.size() + 1)}};
  }
  std::string action_problem(ContinuousEnvironment& environment) const {
    check_action_bounds(environment.action_bounds(), "action_bounds()");
    for (std::size_t i = 0; i < environment.action_dimension(); ++i) {
      if (environment.action_component_name(i).empty()) return "action component " + std::to_string(i) + " has an empty name";
    }
    return "";
  }
  std::string render(ContinuousEnvironment& environment) const { return environment.render(); }
  const char* no_rendering() const { return ContinuousEnvironment::kNoRendering; }
  std::string demo_problem(ContinuousEnvironment& environment) const { return detail::demo_fit_problem(demo, environment); }
};

}  // namespace

ConformanceReport check_continuous_environment(const ContinuousEnvironmentFactory& make,
                                               const ContinuousDemonstration* demo, const ConformanceOptions& options) {
  return detail::run_conformance_checks(ContinuousKind{make, demo}, options);
}

}  // namespace plots

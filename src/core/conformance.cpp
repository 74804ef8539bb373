#include "plots/conformance.h"

#include "detail/conformance_checks.h"

namespace plots {

bool ConformanceReport::passed() const { return first_failure() == nullptr; }

const ConformanceCheck* ConformanceReport::first_failure() const {
  for (const ConformanceCheck& check : checks) {
    if (!check.passed) return &check;
  }
  return nullptr;
}

std::string ConformanceReport::text() const {
  std::string text;
  for (const ConformanceCheck& check : checks) {
    text += (check.passed ? "ok    " : "FAIL  ") + check.name + (check.passed ? "" : ": " + check.problem) + "\n";
  }
  return text;
}

namespace {

// The discrete kind for the shared checks.
struct DiscreteKind {
  using EnvironmentPtr = std::unique_ptr<Environment>;
  using Observation = plots::Observation;
  using Action = plots::Action;

  const EnvironmentFactory& factory;
  const Demonstration* demo;

  EnvironmentPtr make() const { return factory(); }
  std::size_t default_plan_length() const { return demo ? demo->horizon() : 50; }
  std::vector<Action> random_plan(Environment& environment, Rng& rng, std::size_t length) const {
    std::vector<Action> plan;
    const auto actions = static_cast<std::size_t>(std::max(1, environment.num_actions()));
    for (std::size_t t = 0; t < length; ++t) plan.push_back(static_cast<Action>(uniform_index(rng, actions)));
    return plan;
  }
  Observation reset(Environment& environment) const { return environment.reset(); }
  Observation step(Environment& environment, const Action& action) const { return environment.step(action); }
  bool same(const Observation& a, const Observation& b) const { return a == b; }
  std::size_t declared_size(Environment& environment) const { return environment.observation_size(); }
  std::size_t size(const Observation& observation) const { return observation.size(); }
  std::vector<std::pair<std::string, Action>> out_of_range(Environment& environment) const {
    return {{"-1", -1}, {std::to_string(environment.num_actions()), environment.num_actions()}};
  }
  std::string action_problem(Environment& environment) const {
    if (environment.num_actions() <= 0) return "num_actions() is " + std::to_string(environment.num_actions());
    for (Action a = 0; a < environment.num_actions(); ++a) {
      if (environment.action_name(a).empty()) return "action " + std::to_string(a) + " has an empty name";
    }
    auto other = make();
    for (Action a = 0; a < environment.num_actions(); ++a) {
      if (other->action_name(a) != environment.action_name(a)) {
        return "action " + std::to_string(a) + " is named differently by two instances";
      }
    }
    return "";
  }
  std::string render(Environment& environment) const { return environment.render(); }
  const char* no_rendering() const { return Environment::kNoRendering; }
  std::string demo_problem(Environment& environment) const { return detail::demo_fit_problem(demo, environment); }
};

}  // namespace

ConformanceReport check_environment(const EnvironmentFactory& make, const Demonstration* demo,
                                    const ConformanceOptions& options) {
  return detail::run_conformance_checks(DiscreteKind{make, demo}, options);
}

}  // namespace plots

#include "plots/conformance.h"

#include <cstdint>
#include <string>
#include <vector>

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

// Why restoring snapshots does not continue exactly as the environment did
// after saving them, or "". For each plan, the state after its first half
// is saved, the plan goes on, and the snapshot is restored on the same
// instance and on a fresh one moved elsewhere first: the second half must
// give the same observations and the same picture every time.
std::string snapshot_problem(const EnvironmentFactory& make, const std::vector<std::vector<Action>>& plans) {
  auto environment = make();
  auto fresh = make();
  for (const std::vector<Action>& plan : plans) {
    const std::size_t cut = plan.size() / 2;
    environment->reset();
    for (std::size_t t = 0; t < cut; ++t) environment->step(plan[t]);
    std::vector<std::int64_t> words;
    environment->save_state(words);
    std::vector<Observation> after;
    for (std::size_t t = cut; t < plan.size(); ++t) after.push_back(environment->step(plan[t]));
    const std::string picture = environment->render();

    for (Environment* target : {environment.get(), fresh.get()}) {
      const std::string where = target == fresh.get() ? "on a fresh instance" : "on the same instance";
      target->reset();
      if (!plan.empty()) target->step(plan.back());  // stand somewhere else first
      target->restore_state(words.data(), words.size());
      for (std::size_t t = cut; t < plan.size(); ++t) {
        if (target->step(plan[t]) != after[t - cut]) {
          return "after restoring the snapshot taken after step " + std::to_string(cut) + " " + where +
                 ", step " + std::to_string(t) + " gives another observation than it did after the save";
        }
      }
      if (target->render() != picture) {
        return "after restoring a snapshot " + where + ", render() draws another picture than after the save";
      }
    }
  }
  return "";
}

}  // namespace

ConformanceReport check_environment(const EnvironmentFactory& make, const Demonstration* demo,
                                    const ConformanceOptions& options) {
  const DiscreteKind kind{make, demo};
  ConformanceReport report = detail::run_conformance_checks(kind, options);
  const bool built = !report.checks.empty() && report.checks.front().passed;
  // Snapshots are optional: only an environment that offers them is held to them.
  bool offers_snapshots = false;
  if (built) {
    try {
      offers_snapshots = make()->supports_snapshots();
    } catch (...) {
      // it built once; a factory that then throws failed the checks above
    }
  }
  if (offers_snapshots) {
    detail::run_check(report, "snapshots restore", [&] {
      const std::size_t length = options.plan_length > 0 ? options.plan_length : kind.default_plan_length();
      Rng rng = make_rng(options.seed, 0x736e6170ull);  // "snap"
      auto probe = make();
      std::vector<std::vector<Action>> plans;
      for (std::size_t p = 0; p < options.random_plans; ++p) plans.push_back(kind.random_plan(*probe, rng, length));
      return snapshot_problem(make, plans);
    });
  }
  return report;
}

}  // namespace plots

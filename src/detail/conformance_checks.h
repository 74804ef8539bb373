// Internal: the environment contract checks, written once for both kinds of
// environment. A Kind adapter says how to build an environment, draw a
// random plan, step and compare observations and what an out-of-range
// action is; run_conformance_checks runs the same checks in the same order
// on either.
//
// Kind provides:
//   using EnvironmentPtr, Observation, Action;
//   EnvironmentPtr make() const;
//   std::vector<Action> random_plan(Environment&, Rng&, std::size_t length) const;
//   Observation reset(Environment&) const;  Observation step(Environment&, const Action&) const;
//   bool same(const Observation&, const Observation&) const;
//   std::size_t declared_size(Environment&) const;  std::size_t size(const Observation&) const;
//   std::vector<std::pair<std::string, Action>> out_of_range(Environment&) const;
//   std::string action_problem(Environment&) const;  // "" when every action has a name
//   std::string render(Environment&) const;  const char* no_rendering() const;
//   std::string demo_problem(Environment&) const;  // "" without a demo or when it fits
//   a `factory` member that converts to bool (false: none given)
//   std::size_t default_plan_length() const;
#pragma once

#include <exception>
#include <functional>
#include <string>
#include <vector>

#include "plots/conformance.h"
#include "plots/errors.h"
#include "plots/rng.h"

namespace plots::detail {

// Runs `check`, recording it as `name`: it passes unless it returns a
// problem or throws.
inline void run_check(ConformanceReport& report, const std::string& name, const std::function<std::string()>& check) {
  ConformanceCheck result;
  result.name = name;
  try {
    result.problem = check();
  } catch (const std::exception& e) {
    result.problem = std::string("threw: ") + e.what();
  } catch (...) {
    result.problem = "threw an exception that is not a std::exception";
  }
  result.passed = result.problem.empty();
  report.checks.push_back(std::move(result));
}

// Why `demo` (if any) does not fit `environment`, or "" when it does.
template <class Demo, class Environment>
std::string demo_fit_problem(const Demo* demo, Environment& environment) {
  if (!demo) return "";
  try {
    check_fits(*demo, environment);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

template <class Kind>
ConformanceReport run_conformance_checks(const Kind& kind, const ConformanceOptions& options) {
  ConformanceReport report;
  if (!kind.factory) {
    report.checks.push_back({"builds", false, "no environment factory given"});
    return report;
  }
  typename Kind::EnvironmentPtr environment;
  run_check(report, "builds", [&] {
    environment = kind.make();
    return environment ? std::string() : std::string("the factory returned no environment");
  });
  if (!environment) return report;
  auto& env = *environment;

  run_check(report, "actions have names", [&] { return kind.action_problem(env); });

  const std::size_t length = options.plan_length > 0 ? options.plan_length : kind.default_plan_length();
  Rng rng = make_rng(options.seed, 0x636f6e66ull);  // "conf"
  std::vector<std::vector<typename Kind::Action>> plans;
  for (std::size_t p = 0; p < options.random_plans; ++p) plans.push_back(kind.random_plan(env, rng, length));

  // Observations of every plan on the first instance, from reset.
  auto rollout = [&](auto& on, const std::vector<typename Kind::Action>& plan) {
    std::vector<typename Kind::Observation> seen;
    seen.push_back(kind.reset(on));
    for (const auto& action : plan) seen.push_back(kind.step(on, action));
    return seen;
  };
  auto first_difference = [&](const auto& a, const auto& b) -> std::string {
    for (std::size_t t = 0; t < a.size() && t < b.size(); ++t) {
      if (!kind.same(a[t], b[t])) return t == 0 ? "the reset observation" : "the observation after step " + std::to_string(t - 1);
    }
    return a.size() == b.size() ? "" : "the number of observations";
  };

  run_check(report, "observation length", [&] {
    const std::size_t declared = kind.declared_size(env);
    for (const auto& plan : plans) {
      const auto seen = rollout(env, plan);
      for (std::size_t t = 0; t < seen.size(); ++t) {
        if (kind.size(seen[t]) != declared) {
          return std::string(t == 0 ? "reset()" : "step " + std::to_string(t - 1)) + " returned " +
                 std::to_string(kind.size(seen[t])) + " values but observation_size() is " + std::to_string(declared);
        }
      }
    }
    return std::string();
  });

  run_check(report, "reset is repeatable", [&] {
    const auto initial = kind.reset(env);
    return kind.same(kind.reset(env), initial) ? std::string() : std::string("two reset() calls in a row differ");
  });

  run_check(report, "reset restores the initial state", [&] {
    auto fresh = kind.make();
    const auto initial = kind.reset(*fresh);
    for (const auto& plan : plans) {
      rollout(env, plan);  // leave the first instance wherever the plan takes it
      if (!kind.same(kind.reset(env), initial)) {
        return std::string("after a random plan, reset() returns another observation than a fresh instance's reset()");
      }
      // What happens next must not depend on the state reset() replaced.
      const std::string difference = first_difference(rollout(env, plan), rollout(*fresh, plan));
      if (!difference.empty()) {
        return "replaying a plan after reset() differs from a fresh instance at " + difference +
               ": reset() leaves state behind";
      }
    }
    return std::string();
  });

  run_check(report, "deterministic", [&] {
    for (const auto& plan : plans) {
      const auto once = rollout(env, plan);
      std::string difference = first_difference(rollout(env, plan), once);
      if (!difference.empty()) return "the same plan twice on one instance differs at " + difference;
      auto other = kind.make();
      difference = first_difference(rollout(*other, plan), once);
      if (!difference.empty()) return "the same plan on a second instance differs at " + difference;
    }
    return std::string();
  });

  run_check(report, "out-of-range actions refused", [&] {
    for (const auto& [what, action] : kind.out_of_range(env)) {
      kind.reset(env);
      try {
        kind.step(env, action);
      } catch (const ActionOutOfRange&) {
        continue;
      }
      return "step(" + what + ") was not refused with ActionOutOfRange";
    }
    return std::string();
  });

  run_check(report, "renders", [&] {
    kind.reset(env);
    const std::string picture = kind.render(env);
    if (picture.empty()) return std::string("render() returned nothing");
    if (options.require_rendering && picture == kind.no_rendering()) {
      return std::string("render() is the base class's placeholder; override it to draw the state");
    }
    return std::string();
  });

  run_check(report, "demonstration fits", [&] { return kind.demo_problem(env); });
  return report;
}

}  // namespace plots::detail

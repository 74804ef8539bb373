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

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <type_traits>
#include <string>
#include <vector>

#include "plots/conformance.h"
#include "plots/errors.h"
#include "plots/rng.h"

namespace plots::detail {

// Runs `check`, recording it as `name`: it passes unless it returns a
// problem or throws. Tells options.watch and options.on_check.
inline void run_check(ConformanceReport& report, const ConformanceOptions& options, const std::string& name,
                      const std::function<std::string()>& check) {
  if (options.watch) options.watch->stage(name);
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
  if (options.on_check) options.on_check(report);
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

// Whether a Kind can follow its demonstration (the discrete kind): it then
// provides std::string follow_demo(const ConformanceOptions&,
// DemoPath<Action>&) const, returning a problem or "".
template <class Kind, class = void>
struct has_follow_demo : std::false_type {};
template <class Kind>
struct has_follow_demo<Kind, std::void_t<decltype(&Kind::follow_demo)>> : std::true_type {};

// The demonstration's path as far as it was followed, and how far that was.
template <class Action>
struct DemoPath {
  std::vector<Action> actions;
  std::string note;
};

// What the trials can see, for the report: with n tries of a step that
// fails at rate p, one is seen with probability 1 - (1 - p)^n.
inline std::string trials_statement(const ConformanceOptions& options, bool along_demo) {
  const auto caught = [](std::size_t n) {
    // The smallest rate seen with probability 95%: 1 - (1 - p)^n >= 0.95.
    const double p = 1.0 - std::pow(0.05, 1.0 / static_cast<double>(std::max<std::size_t>(1, n)));
    char text[64];
    std::snprintf(text, sizeof text, "%.1f%%", 100.0 * p);
    return std::string(text);
  };
  const std::size_t n = along_demo ? options.demo_trials : options.random_trials;
  return std::string(along_demo ? "each step of the demonstration's path" : "each step of the random plans") +
         " taken " + std::to_string(n) + " times on one instance and " + std::to_string(n) +
         " on fresh ones: a step giving another observation at rate p is seen with probability 1-(1-p)^" +
         std::to_string(n) + ", 95% for p >= " + caught(n);
}

template <class Kind>
ConformanceReport run_conformance_checks(const Kind& kind, const ConformanceOptions& options) {
  ConformanceReport report;
  if (!kind.factory) {
    report.checks.push_back({"builds", false, "no environment factory given"});
    return report;
  }
  typename Kind::EnvironmentPtr environment;
  run_check(report, options, "builds", [&] {
    environment = kind.make();
    return environment ? std::string() : std::string("the factory returned no environment");
  });
  if (!environment) return report;
  auto& env = *environment;

  run_check(report, options, "actions have names", [&] { return kind.action_problem(env); });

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

  run_check(report, options, "observation length", [&] {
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

  run_check(report, options, "reset is repeatable", [&] {
    const auto initial = kind.reset(env);
    return kind.same(kind.reset(env), initial) ? std::string() : std::string("two reset() calls in a row differ");
  });

  // The plans the trials replay: the random ones, and (a discrete
  // environment with a demo) the demonstration's own path, found by
  // following it, which is where learning goes.
  struct TrialPlan {
    std::vector<typename Kind::Action> actions;
    std::string what;    // "a random plan", "the demonstration's path"
    std::size_t trials;  // rollouts on one instance, and as many fresh instances
  };
  std::vector<TrialPlan> trial_plans;
  for (const auto& plan : plans) trial_plans.push_back({plan, "a random plan", options.random_trials});
  bool along_demo = false;
  if constexpr (has_follow_demo<Kind>::value) {
    if (kind.demo) {
      std::string note;
      run_check(report, options, "steps along the demonstration", [&] {
        DemoPath<typename Kind::Action> path;
        const std::string problem = kind.follow_demo(options, path);
        note = path.note;
        if (!path.actions.empty()) {
          along_demo = true;
          trial_plans.push_back(
              {path.actions, "the demonstration's path (" + std::to_string(path.actions.size()) + " steps)",
               options.demo_trials});
        }
        return problem;
      });
      report.checks.back().note = note;
    }
  }

  // Each plan's trials: rollouts on one instance that starts fresh (does a
  // rollout depend on the episodes before it? a reset leak), the first
  // rollouts of as many fresh instances (does it depend on the instance?),
  // and the first instance's, after everything it did in the checks above.
  // Nondeterminism shows both ways; a leak only on one instance; an
  // instance dependence only across instances, each agreeing with itself.
  enum class Verdict { sound, nondeterministic, reset_leak, instance_dependent };
  struct Finding {
    Verdict verdict = Verdict::sound;
    std::string problem;
  };
  auto self_difference = [&](auto& on, const std::vector<typename Kind::Action>& plan,
                             const std::vector<typename Kind::Observation>& first, std::size_t rollouts) {
    for (std::size_t r = 1; r < rollouts; ++r) {
      const std::string difference = first_difference(rollout(on, plan), first);
      if (!difference.empty()) return "rollout " + std::to_string(r + 1) + " differs from the first at " + difference;
    }
    return std::string();
  };
  auto fresh_difference = [&](const std::vector<typename Kind::Action>& plan,
                              const std::vector<typename Kind::Observation>& first, std::size_t instances,
                              typename Kind::EnvironmentPtr& differing) {
    for (std::size_t i = 1; i < instances; ++i) {
      auto fresh = kind.make();
      const std::string difference = first_difference(rollout(*fresh, plan), first);
      if (!difference.empty()) {
        differing = std::move(fresh);
        return "fresh instance " + std::to_string(i + 1) + " differs from the first at " + difference;
      }
    }
    return std::string();
  };
  auto judge = [&](const TrialPlan& plan) -> Finding {
    const std::size_t n = std::max<std::size_t>(2, plan.trials);
    auto one = kind.make();
    const auto first = rollout(*one, plan.actions);
    const std::string on_one = self_difference(*one, plan.actions, first, n);
    typename Kind::EnvironmentPtr differing;
    std::string across = fresh_difference(plan.actions, first, n, differing);
    const std::string where = plan.what + ", replayed from reset " + std::to_string(n) +
                              " times on one instance and once on each of " + std::to_string(n) +
                              " fresh instances: ";
    if (!on_one.empty() && across.empty()) {
      // A leak, unless more fresh instances show that the step itself is random.
      across = fresh_difference(plan.actions, first, n, differing);
      if (across.empty()) {
        return {Verdict::reset_leak, where + "on one instance " + on_one +
                                         ", while fresh instances all agree: reset() leaves state behind"};
      }
    }
    if (!on_one.empty()) return {Verdict::nondeterministic, where + "on one instance " + on_one + "; " + across};
    if (!across.empty()) {
      // Does every instance agree with itself? Then it depends on the instance.
      const auto again = rollout(*differing, plan.actions);
      const std::string itself = self_difference(*differing, plan.actions, again, n);
      if (!itself.empty()) return {Verdict::nondeterministic, where + across + ", and that instance's " + itself};
      return {Verdict::instance_dependent,
              where + across +
                  ", though each agrees with itself: the environment depends on the instance (a counter, a clock, a"
                  " seed or an address the instances share)"};
    }
    const std::string used = first_difference(rollout(env, plan.actions), first);
    if (!used.empty()) {
      const auto again = rollout(env, plan.actions);
      if (!self_difference(env, plan.actions, again, n).empty()) {
        return {Verdict::reset_leak, where + "the first instance, after the checks before, differs at " + used +
                                         " and from itself: reset() leaves state behind"};
      }
      return {Verdict::instance_dependent, where + "the first instance built differs from every later one at " +
                                               used + ", though it agrees with itself: the environment depends on"
                                                      " the instance"};
    }
    return {};
  };
  std::vector<Finding> findings;
  bool judged = false;
  auto finding_of = [&](Verdict verdict) -> std::string {
    if (!judged) {
      judged = true;
      for (const TrialPlan& plan : trial_plans) findings.push_back(judge(plan));
    }
    for (const Finding& finding : findings) {
      if (finding.verdict == verdict) return finding.problem;
    }
    return std::string();
  };
  const std::string trials_note = trials_statement(options, along_demo);

  run_check(report, options, "reset restores the initial state", [&] {
    auto fresh = kind.make();
    const auto initial = kind.reset(*fresh);
    for (const auto& plan : plans) {
      rollout(env, plan);  // leave the first instance wherever the plan takes it
      if (!kind.same(kind.reset(env), initial)) {
        return std::string("after a random plan, reset() returns another observation than a fresh instance's reset()");
      }
    }
    return finding_of(Verdict::reset_leak);
  });
  run_check(report, options, "deterministic", [&] { return finding_of(Verdict::nondeterministic); });
  report.checks.back().note = trials_note;
  run_check(report, options, "instances agree", [&] { return finding_of(Verdict::instance_dependent); });

  run_check(report, options, "out-of-range actions refused", [&] {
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

  run_check(report, options, "renders", [&] {
    kind.reset(env);
    const std::string picture = kind.render(env);
    if (picture.empty()) return std::string("render() returned nothing");
    if (options.require_rendering && picture == kind.no_rendering()) {
      return std::string("render() is the base class's placeholder; override it to draw the state");
    }
    return std::string();
  });

  run_check(report, options, "demonstration fits", [&] { return kind.demo_problem(env); });
  return report;
}

}  // namespace plots::detail

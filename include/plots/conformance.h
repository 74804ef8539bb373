// The environment contract as checks a user can run on their own simulator
// (and that tests/conformance runs on every registered one): the factory
// builds, every action has a name, observations have the declared length,
// reset() gives the same observation every time, out-of-range actions are
// refused with ActionOutOfRange, the environment draws itself, a discrete
// environment that offers snapshots restores them exactly (on itself and on
// a fresh instance), and a demonstration, if given, fits it.
//
// The checks look where learning goes. With a demonstration (discrete), the
// demonstration's path is followed step by step, every one-action
// neighbour of each step tried ("steps along the demonstration": an
// exception or a wrong observation length on a state only the demo reaches
// is caught here). That path and random plans are then replayed many times
// (ConformanceOptions::demo_trials, random_trials), on one instance and on
// fresh ones, and a difference is named by what it is: a step that is not
// deterministic (it differs both ways), a reset() that leaves state behind
// (only on one instance, after earlier episodes, also when the leaked state
// shows only steps later), or an environment that depends on the instance
// (instances differ, each agreeing with itself). `plots-run --check --env
// NAME` runs them on a registered environment. The continuous counterpart
// is in plots/continuous/conformance.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "plots/demonstration.h"
#include "plots/environment.h"
#include "plots/export.h"
#include "plots/isolation.h"

namespace plots {

struct PLOTS_API ConformanceOptions {
  // Random action sequences replayed for the determinism and reset checks.
  std::size_t random_plans = 5;
  // Each random plan is replayed from reset this many times on one instance
  // and once on as many fresh instances.
  std::size_t random_trials = 4;
  // The same for the demonstration's path: each of its steps is taken
  // demo_trials times on one instance and demo_trials times on fresh ones,
  // so a step that gives another observation at rate p goes unseen by
  // each with probability (1-p)^demo_trials: with 60, a rate of 4.9% is
  // seen with probability 95%, one of 10% with 99.8%.
  std::size_t demo_trials = 60;
  // At most this many simulator steps for following the demonstration (a
  // step and its one-action neighbours each; without snapshots each try
  // replays the prefix): the path is followed as far as they go.
  std::uint64_t demo_search_steps = 20'000'000;
  // Their length; 0 means the demo's horizon, or 50 without a demo.
  std::size_t plan_length = 0;
  std::uint64_t seed = 1;
  // Fail an environment that has no rendering (the base class's default).
  bool require_rendering = true;
  // When set, told the name of each check as it starts (EnvironmentWatch::
  // stage) and, through the environments the checks build, every call into
  // them: what check_environment_isolated reads to say where a check died.
  EnvironmentWatch* watch = nullptr;
  // When set, called with the report so far after each check.
  std::function<void(const struct ConformanceReport&)> on_check;
};

struct PLOTS_API ConformanceCheck {
  std::string name;      // e.g. "deterministic"
  bool passed = true;
  std::string problem;   // what went wrong, when it failed
  std::string note;      // what it covered, when that needs saying (how far it followed the demonstration)
};

struct PLOTS_API ConformanceReport {
  std::vector<ConformanceCheck> checks;

  bool passed() const;
  // The first failed check, or null.
  const ConformanceCheck* first_failure() const;
  // One line per check: "ok    deterministic" or "FAIL  deterministic: ...".
  std::string text() const;
};

// The names of the checks check_environment runs, in order: with a demo,
// "steps along the demonstration" too; for an environment that offers
// snapshots, "snapshots restore" too.
PLOTS_API std::vector<std::string> conformance_check_names(bool with_demo, bool offers_snapshots);

// Runs every check on environments from `make`; with `demo`, also that it
// fits. Never throws for a misbehaving environment: an exception from it is
// a failed check naming the exception.
PLOTS_API ConformanceReport check_environment(const EnvironmentFactory& make, const Demonstration* demo = nullptr,
                                    const ConformanceOptions& options = {});

// check_environment in a child process (plots/isolation.h), for a user's
// environment (a plugin's, a Python one): a crash, abort, non-standard
// throw or hang (a call longer than isolation.step_timeout_seconds) is the
// failure of the check that was running, saying what happened and where
// ("killed by SIGSEGV in step() of episode 4, step 2, after the actions
// [1 1] (taking action 0), while deterministic"), after the checks that
// finished before it; the checks after it are not run. Where fork is not
// available it is check_environment.
PLOTS_API ConformanceReport check_environment_isolated(const EnvironmentFactory& make, const Demonstration* demo = nullptr,
                                             const ConformanceOptions& options = {},
                                             const IsolationOptions& isolation = {});

}  // namespace plots

// The environment contract as checks a user can run on their own simulator
// (and that tests/conformance runs on every registered one): the factory
// builds, every action has a name, observations have the declared length,
// reset() gives the same observation every time and really restores the
// initial state, the same actions give the same observations (on one
// instance and on a fresh one), out-of-range actions are refused with
// ActionOutOfRange, the environment draws itself, and a demonstration, if
// given, fits it. `plots-run --check --env NAME` runs them on a registered
// environment. The continuous counterpart is in plots/continuous/conformance.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "plots/demonstration.h"
#include "plots/environment.h"

namespace plots {

struct ConformanceOptions {
  // Random action sequences replayed for the determinism and reset checks.
  std::size_t random_plans = 5;
  // Their length; 0 means the demo's horizon, or 50 without a demo.
  std::size_t plan_length = 0;
  std::uint64_t seed = 1;
  // Fail an environment that has no rendering (the base class's default).
  bool require_rendering = true;
};

struct ConformanceCheck {
  std::string name;      // e.g. "deterministic"
  bool passed = true;
  std::string problem;   // what went wrong, when it failed
};

struct ConformanceReport {
  std::vector<ConformanceCheck> checks;

  bool passed() const;
  // The first failed check, or null.
  const ConformanceCheck* first_failure() const;
  // One line per check: "ok    deterministic" or "FAIL  deterministic: ...".
  std::string text() const;
};

// Runs every check on environments from `make`; with `demo`, also that it
// fits. Never throws for a misbehaving environment: an exception from it is
// a failed check naming the exception.
ConformanceReport check_environment(const EnvironmentFactory& make, const Demonstration* demo = nullptr,
                                    const ConformanceOptions& options = {});

}  // namespace plots

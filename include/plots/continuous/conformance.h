// The environment contract checks of plots/conformance.h for continuous
// environments: the same checks, in the same order, with observations
// compared bit for bit and out-of-range meaning an action of the wrong
// length, with a non-finite component, or outside the bounds.
#pragma once

#include "plots/conformance.h"
#include "plots/continuous/demonstration.h"
#include "plots/continuous/environment.h"
#include "plots/export.h"

namespace plots {

// Runs every check on environments from `make`; with `demo`, also that it
// fits. Never throws for a misbehaving environment.
PLOTS_API ConformanceReport check_continuous_environment(const ContinuousEnvironmentFactory& make,
                                               const ContinuousDemonstration* demo = nullptr,
                                               const ConformanceOptions& options = {});

}  // namespace plots

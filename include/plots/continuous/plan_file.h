// Plan files of continuous plans: the plan file format of plots/plan_file.h
// (one codec for both kinds) with kind "continuous", the actions as real
// vectors and the tolerance the plan was learned with; and the replay of
// such a plan on a fresh continuous environment, which compares every
// observation with the demonstration's within that tolerance and says where
// it diverges.
#pragma once

#include <string>
#include <vector>

#include "plots/continuous/demonstration.h"
#include "plots/continuous/environment.h"
#include "plots/continuous/registry.h"
#include "plots/continuous/runner.h"
#include "plots/export.h"
#include "plots/plan_file.h"

namespace plots {

// The plan file of a learned continuous result (its environment and agent
// parameters set by whoever chose them by spec); `origin` says where its
// demo came from. The tolerance is the result's (the demo's, or the one
// --tolerance set).
PLOTS_API PlanFile plan_file_of(const ContinuousLearnResult& result, DemoOrigin origin);

// The plan's actions as ContinuousActions; empty for a discrete plan.
PLOTS_API std::vector<ContinuousAction> continuous_actions(const PlanFile& plan);

// What replaying a continuous plan showed.
struct PLOTS_API ContinuousReplayReport : ReplayCounts {
  double tolerance = 0.0;         // the plan file's
  ContinuousObservation expected;  // at the first divergence: the demo's observation ...
  ContinuousObservation reached;   // ... the environment's ...
  double distance = 0.0;           // ... and the l2 distance between them, above the tolerance
  ContinuousAction action;         // the action that diverged (empty at reset)

  // "reproduces the demonstration within tolerance 0.02: 34 of 34 steps",
  // or where it diverges, with the distance.
  std::string text() const;
};

// Replays `plan` (a continuous plan) on `environment` (freshly built)
// against `demo`, step by step, within the plan's tolerance. Throws
// InputError for a discrete plan, a tolerance below kSmallestTolerance, an
// environment whose action components are not the plan file's (it was saved
// for another version of the environment), or an action outside the
// environment's bounds (naming the plan file's field and `source`).
PLOTS_API ContinuousReplayReport replay_continuous_plan(const PlanFile& plan, ContinuousEnvironment& environment,
                                                        const ContinuousDemonstration& demo,
                                                        const std::string& source = "the plan file");

// What `plots-run --replay` does with a continuous plan file, as a library
// call: chooses the environment by the file's spec in `registry`'s
// continuous section; checks the file's environment parameters and action
// components against it, and its agent parameters when that agent is
// registered (check_plan_environment, check_plan_agent); takes the demo
// (`demo_file` when given, else the file's own when it was learned on a
// file, else the one the environment's spec chooses), with the plan's
// tolerance, and checks its SHA-256 (check_plan_demo); then replays the plan
// on a fresh environment. Throws InputError naming `source` and the field
// for what does not match.
struct PLOTS_API ContinuousPlanReplay {
  ContinuousEnvironmentChoice environment;
  ContinuousDemonstration demo;
  ContinuousReplayReport report;
};

PLOTS_API ContinuousPlanReplay replay_continuous_plan_file(const PlanFile& plan, const Registry& registry,
                                                           const std::string& demo_file, const std::string& source);

}  // namespace plots

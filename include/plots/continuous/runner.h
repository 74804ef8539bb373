// The one owner of a continuous environment, with the conventions of
// plots::EpisodeRunner: it resets and steps the environment (through the
// EpisodeOracle it hands the agent), judges every observation against the
// demonstration within the tolerance, counts episodes (resets) and
// environment steps, and before it reports success replays the plan on a
// fresh environment instance and checks that it reproduces the same
// observations bit for bit and so matches within tolerance at every step.
// Options, outcome and the common report are the discrete runner's
// (plots/run_report.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "plots/continuous/agent.h"
#include "plots/continuous/demonstration.h"
#include "plots/continuous/environment.h"
#include "plots/export.h"
#include "plots/run_report.h"

namespace plots {

struct PLOTS_API ContinuousLearnResult : RunReport {
  double tolerance = 0.0;
  std::vector<std::string> action_names;  // one per action component
  // The verified plan when learned; otherwise the longest prefix any episode
  // matched.
  std::vector<ContinuousAction> plan;
  // What the plan reaches: observations[0] is the reset observation and
  // observations[t + 1] follows plan[t].
  std::vector<ContinuousObservation> observations;
  // distances[t] = ||observations[t + 1] - demonstrated observation t + 1||_2.
  std::vector<double> distances;
  // episodes_per_step[t] = episodes whose action sequence ended at step t
  // (held t + 1 actions): for a step-by-step agent, what the search for
  // step t cost, back-ups included.
  std::vector<std::uint64_t> episodes_per_step;
};

// The result as a JSON document (numbers print so that they read back
// exactly), with the plots version and commit.
PLOTS_API std::string to_json(const ContinuousLearnResult& result, JsonOptions options = {});

class PLOTS_API ContinuousEpisodeRunner {
 public:
  // Validates the demonstration (so a tolerance set by hand is checked too)
  // and throws InputError if it does not fit the environment.
  ContinuousEpisodeRunner(ContinuousEnvironmentFactory make_environment, ContinuousDemonstration demo,
                          RunnerOptions options = {});

  // Runs `agent` until an episode reproduces the demonstration, the budget
  // is spent, the agent gives up, or the stop token is set. `agent_name`
  // labels the result.
  ContinuousLearnResult learn(ContinuousAgent& agent, const std::string& agent_name = "");

  const ContinuousDemonstration& demonstration() const { return demo_; }

 private:
  ContinuousEnvironmentFactory make_environment_;
  ContinuousDemonstration demo_;
  RunnerOptions options_;
  ContinuousObservation initial_observation_;  // what reset() returns
  std::string demo_sha256_;
};

}  // namespace plots

// The one owner of a continuous environment, with the conventions of
// plots::EpisodeRunner: it resets and steps the environment (through the
// EpisodeOracle it hands the learner), judges every observation against the
// demonstration within the tolerance, counts episodes (resets) and
// environment steps, and before it reports success replays the plan on a
// fresh environment instance and checks that it reproduces the same
// observations bit for bit and so matches within tolerance at every step.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "plots/agent.h"
#include "plots/episode_runner.h"
#include "plots/continuous/demonstration.h"
#include "plots/continuous/environment.h"
#include "plots/continuous/learner.h"

namespace plots {

enum class ContinuousOutcome {
  learned,            // a plan reproducing the whole demonstration within tolerance was found and verified
  budget_exhausted,   // not learned within the episode budget
  gave_up,            // the learner stopped (its back-up limit was reached) without reproducing the demo
};

// "learned", "not learned within budget", "not learned: the learner gave up".
std::string describe(ContinuousOutcome outcome);

// The same budget, seed and curve options as the discrete runner.
using ContinuousRunnerOptions = RunnerOptions;

struct ContinuousLearnResult {
  ContinuousOutcome outcome = ContinuousOutcome::budget_exhausted;
  std::string environment;
  std::string agent;
  std::uint64_t seed = 0;
  std::size_t horizon = 0;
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
  std::uint64_t episodes = 0;   // resets
  std::uint64_t steps = 0;      // environment steps, replays included
  long long backtracks = 0;     // back-ups, as reported by the learner ("backtracks")
  AgentStats agent_stats;
  double wall_seconds = 0.0;
  // episodes_per_step[t] = episodes whose action sequence ended at step t
  // (held t + 1 actions): for a step-by-step learner, what the search for
  // step t cost, back-ups included.
  std::vector<std::uint64_t> episodes_per_step;
  // matched_per_episode[e] = matched steps of episode e.
  std::vector<std::uint32_t> matched_per_episode;

  bool learned() const { return outcome == ContinuousOutcome::learned; }
};

// The result as a JSON document (the curve only when `with_curve`); numbers
// are printed so that they read back exactly.
std::string to_json(const ContinuousLearnResult& result, bool with_curve = false);

class ContinuousEpisodeRunner {
 public:
  // Validates the demonstration (so a tolerance set by hand is checked too)
  // and throws InputError if it does not fit the environment.
  ContinuousEpisodeRunner(ContinuousEnvironmentFactory make_environment, ContinuousDemonstration demo,
                          ContinuousRunnerOptions options = {});

  // Runs `learner` until an episode reproduces the demonstration, the budget
  // is spent, or the learner gives up. `learner_name` labels the result.
  ContinuousLearnResult learn(ContinuousLearner& learner, const std::string& learner_name = "");

  const ContinuousDemonstration& demonstration() const { return demo_; }

 private:
  ContinuousEnvironmentFactory make_environment_;
  ContinuousDemonstration demo_;
  ContinuousRunnerOptions options_;
  ContinuousObservation initial_observation_;  // what reset() returns
};

}  // namespace plots

// The one owner of the environment. The EpisodeRunner resets and steps it,
// compares each observation with the demonstration, and counts episodes
// (resets) and environment steps; agents only propose actions. Before it
// reports success it replays the plan on two fresh environment instances
// and checks it step by step, so a reported plan is always a real one;
// before it reports that no plan exists it replays every episode that
// verdict rests on, on two fresh instances, so a nondeterministic
// environment cannot pass for a proof. A step that matched the
// demonstration in an earlier episode and fails after the same actions
// from reset is reported as nondeterminism at once.
//
// The runner holds environments to their contract as it goes: every reset
// must give the demonstration's first observation, every observation must
// have observation_size() values, and an exception from the environment
// comes back as an EnvironmentFailure naming the episode, the step and the
// actions since reset, with the result so far (one that is not a
// std::exception too).
//
// When the agent says how many steps it repeats from the previous episode
// (Agent::repeated_steps) and the environment offers snapshots, an episode
// starts from the snapshot at that depth instead of reset() and a replay:
// the counts of episodes and steps stay what they would be (the paper's
// metric), only LearnResult::simulator_steps drops.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "plots/agent.h"
#include "plots/demonstration.h"
#include "plots/environment.h"
#include "plots/export.h"
#include "plots/run_report.h"

namespace plots {

class EnvironmentWatch;  // plots/isolation.h

struct PLOTS_API LearnResult : RunReport {
  std::vector<std::string> action_names;  // the environment's, index = action
  // The verified plan when learned; otherwise the longest prefix any
  // episode matched.
  std::vector<Action> plan;
  std::vector<std::string> plan_names;
};

// The LearnResult as a JSON document, with the plots version and commit.
PLOTS_API std::string to_json(const LearnResult& result, JsonOptions options = {});

// An environment threw (or broke its contract) during learning. The message
// names the episode, the step and the actions since reset; partial() is
// the result up to the failure (outcome budget_exhausted: not learned).
class PLOTS_API EnvironmentFailure : public EnvironmentContractError {
 public:
  EnvironmentFailure(const std::string& message, LearnResult partial);
  const LearnResult& partial() const { return *partial_; }

 private:
  std::shared_ptr<const LearnResult> partial_;  // shared: exceptions are copied
};

class PLOTS_API EpisodeRunner {
 public:
  // Throws InputError if the demonstration does not fit the environment.
  EpisodeRunner(EnvironmentFactory make_environment, Demonstration demo, RunnerOptions options = {});

  // Runs episodes until the agent has a verified plan, the budget is spent,
  // the agent reports that no plan exists, or the stop token is set.
  // `agent_name` labels the result.
  LearnResult learn(Agent& agent, const std::string& agent_name = "");

  const Demonstration& demonstration() const { return demo_; }

  // Tells `watch` (when not null) what the run is doing and where, before
  // and after every call into an environment, so that a supervisor can say
  // where an environment died or hung (plots/isolation.h). It must outlive
  // learn().
  void set_watch(EnvironmentWatch* watch) { watch_ = watch; }

 private:
  EnvironmentFactory make_environment_;
  Demonstration demo_;
  RunnerOptions options_;
  std::string demo_sha256_;
  EnvironmentWatch* watch_ = nullptr;
};

}  // namespace plots

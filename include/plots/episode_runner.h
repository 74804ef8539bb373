// The one owner of the environment. The EpisodeRunner resets and steps it,
// compares each observation with the demonstration, and counts episodes
// (resets) and environment steps; agents only propose actions. Before it
// reports success it replays the plan on a fresh environment instance and
// checks it step by step, so a reported plan is always a real one.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "plots/agent.h"
#include "plots/demonstration.h"
#include "plots/environment.h"
#include "plots/run_report.h"

namespace plots {

struct LearnResult : RunReport {
  std::vector<std::string> action_names;  // the environment's, index = action
  // The verified plan when learned; otherwise the longest prefix any
  // episode matched.
  std::vector<Action> plan;
  std::vector<std::string> plan_names;
};

// The LearnResult as a JSON document, with the plots version and commit.
std::string to_json(const LearnResult& result, JsonOptions options = {});

class EpisodeRunner {
 public:
  // Throws InputError if the demonstration does not fit the environment.
  EpisodeRunner(EnvironmentFactory make_environment, Demonstration demo, RunnerOptions options = {});

  // Runs episodes until the agent has a verified plan, the budget is spent,
  // the agent reports that no plan exists, or the stop token is set.
  // `agent_name` labels the result.
  LearnResult learn(Agent& agent, const std::string& agent_name = "");

  const Demonstration& demonstration() const { return demo_; }

 private:
  EnvironmentFactory make_environment_;
  Demonstration demo_;
  RunnerOptions options_;
  std::string demo_sha256_;
};

}  // namespace plots

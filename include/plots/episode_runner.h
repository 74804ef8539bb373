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

namespace plots {

enum class Outcome {
  learned,            // a plan reproducing the whole demonstration was found and verified
  budget_exhausted,   // not learned within the episode budget
  no_plan_exists,     // the agent exhausted the search space: no plan reproduces the demo
};

// "learned", "not learned within budget", "no plan reproduces this demonstration".
std::string describe(Outcome outcome);

struct RunnerOptions {
  std::uint64_t max_episodes = 100000;
  std::uint64_t seed = 1;
  // Record matched steps per episode (for learning curves). Costs 4 bytes an
  // episode.
  bool record_curve = true;
};

struct LearnResult {
  Outcome outcome = Outcome::budget_exhausted;
  std::string environment;
  std::string agent;
  std::uint64_t seed = 0;
  std::size_t horizon = 0;
  // The verified plan when learned; otherwise the longest prefix any
  // episode matched.
  std::vector<Action> plan;
  std::vector<std::string> plan_names;
  std::uint64_t episodes = 0;   // resets
  std::uint64_t steps = 0;      // environment steps, replays included
  long long backtracks = 0;     // as reported by the agent ("backtracks")
  AgentStats agent_stats;
  double wall_seconds = 0.0;
  // matched_per_episode[e] = number of consecutive demonstrated steps that
  // episode e reproduced. The learning curve is its running maximum.
  std::vector<std::uint32_t> matched_per_episode;

  bool learned() const { return outcome == Outcome::learned; }
};

// The LearnResult as a JSON document (the curve is included only when
// `with_curve`).
std::string to_json(const LearnResult& result, bool with_curve = false);

class EpisodeRunner {
 public:
  // Throws InputError if the demonstration does not fit the environment.
  EpisodeRunner(EnvironmentFactory make_environment, Demonstration demo, RunnerOptions options = {});

  // Runs episodes until the agent has a verified plan, the budget is spent,
  // or the agent reports that no plan exists. `environment_name` and
  // `agent_name` only label the result.
  LearnResult learn(Agent& agent, const std::string& agent_name = "");

  const Demonstration& demonstration() const { return demo_; }

 private:
  EnvironmentFactory make_environment_;
  Demonstration demo_;
  RunnerOptions options_;
};

}  // namespace plots

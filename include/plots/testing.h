// plots::testing, the checks plots holds its own agents and domains to,
// installed so that a user's agent or simulator is held to the same ones
// (link plots::testing). Two kinds:
//
// - The agent contract (check_agent): what every agent must do whatever it
//   learns: the same seed gives the same run; telling the runner which
//   steps it repeats (Agent::repeated_steps) changes no count; it reads the
//   demonstrated observations only if it refuses to run without them; it
//   refuses a demonstration that lacks what its entry says it needs; it
//   never reports that no plan exists for a demonstration that has one.
//   Each check
//   is a named ConformanceCheck, like the environment checks of
//   plots/conformance.h, so a report reads the same for both.
// - Learning targets (learns_within): a table of (environment, agent
//   family, budget) rows, each run over seeds, each run passing when it
//   learns within the budget (its plan verified by the runner). A domain states its
//   budgets once, with their derivation, and every agent of the family is
//   held to them, including agents registered after the domain was written.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "plots/agent.h"
#include "plots/conformance.h"
#include "plots/demonstration.h"
#include "plots/environment.h"
#include "plots/episode_runner.h"
#include "plots/export.h"
#include "plots/registry.h"

namespace plots::testing {

// An agent that forwards every decision to `inner`. It does not forward
// Agent::repeated_steps, so the runner asks it (and `inner`) at every step
// of every episode: the reference that the repeated-steps shortcut must
// equal. Wrappers that change one thing (what start() is told, say)
// override that and inherit the rest.
class PLOTS_API ForwardingAgent : public Agent {
 public:
  explicit ForwardingAgent(std::unique_ptr<Agent> inner) : inner_(std::move(inner)) {}
  void start(const Task& task) override { inner_->start(task); }
  bool begin_episode() override { return inner_->begin_episode(); }
  Action propose(std::size_t step, const Observation& observation, Rng& rng) override {
    return inner_->propose(step, observation, rng);
  }
  void observe(std::size_t step, Action action, const Observation& next, bool matched) override {
    inner_->observe(step, action, next, matched);
  }
  AgentStats stats() const override { return inner_->stats(); }

 protected:
  Agent& inner() { return *inner_; }

 private:
  std::unique_ptr<Agent> inner_;
};

// Builds a fresh agent for each run a check makes.
using AgentMaker = std::function<std::unique_ptr<Agent>()>;

struct PLOTS_API AgentContractOptions {
  std::uint64_t seed = 1;
  // Each run's budget. The checks compare runs with each other, so an agent
  // need not learn within it; a learned run is also replayed.
  std::uint64_t max_episodes = 2000;
};

// The names of the agent contract checks, in the order check_agent reports
// them: the one list the checks are made from.
PLOTS_API const std::vector<std::string>& agent_contract_check_names();

// Runs every agent contract check of an agent on one environment and a
// demonstration that environment reproduces (recorded from it, or its
// registered demo): the "no plan" check relies on that. `needs` is what the agent's entry declares it needs from
// the demonstration (AgentEntry::needs). Never throws for a misbehaving
// agent or environment: an exception is the failed check, named.
PLOTS_API ConformanceReport check_agent(const AgentMaker& make_agent, const EnvironmentFactory& make_environment,
                              const Demonstration& demo, const AgentNeeds& needs = {},
                              const AgentContractOptions& options = {});

// The same for a registered agent, made with its default parameters and
// held to the needs its entry declares.
PLOTS_API ConformanceReport check_agent(const AgentEntry& agent, const EnvironmentFactory& make_environment,
                              const Demonstration& demo, const AgentContractOptions& options = {});

// One row of a learning-target table: every registered discrete agent of
// one of `families` whose needs the environment's demo meets learns
// `environment` within `budget` episodes on each seed.
struct PLOTS_API LearningTarget {
  std::string environment;  // a registered spec, NAME or NAME(key=value,...)
  std::vector<AgentFamily> families;
  std::uint64_t budget = 0;
  std::vector<std::uint64_t> seeds = {1, 2, 3};
  // Agents of those families left out, each for a reason a reader should
  // see beside the table (e.g. a baseline that cannot learn an aliased
  // domain, held to its own test).
  std::vector<std::string> except;
};

// One run a target made, and what it found.
struct PLOTS_API LearningVerdict {
  std::string environment;
  std::string agent;
  std::uint64_t seed = 0;
  LearnResult result;
  bool passed = false;
  std::string problem;  // why it failed, when it did

  // "cpr x sketch, seed 2: ..." for test logs.
  std::string describe() const;
};

// Runs every agent `target` names on each of its seeds. A run passes when
// it learns within the budget (the runner has then replayed its plan on
// fresh instances; a divergence is a failed run naming it). Throws InputError for a target
// that names an unknown environment or agent, or that matches no agent.
PLOTS_API std::vector<LearningVerdict> learns_within(const LearningTarget& target,
                                           const Registry& registry = Registry::builtin());

}  // namespace plots::testing

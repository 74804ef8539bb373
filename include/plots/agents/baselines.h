// The paper's model-based baselines, RMax+ and UCB+ (section "Experiments"),
// registered as `rmax` and `ucb`. Both are tabular learners that build their
// tables as new states are seen, with the dense one-step reward of the paper
// (1 when the next observation matches the demonstration's, else 0 and the
// episode ends) and every state off the demonstrated trajectory grouped into
// one terminal state. Both try every action of a state before trusting one:
// RMax+ because an untried action's optimistic value (the most reward still
// obtainable, H - t) is never below a tried one's, and ties go to the
// untried; UCB+ because an unpulled arm's confidence bound is infinite. In a
// deterministic domain one try fixes an action's outcome, so on a Markov
// chain of H steps and k actions every wrong action costs one episode: at
// most 1 + H(k - 1) episodes, k/2 fewer on average because the last episode
// runs through states it has never seen without trying their other actions.
// Where they differ: RMax+ plans through its model (it prefers a matching
// action whose successor can still lead to the end of the demonstration),
// UCB+ is myopic (among actions that matched it picks at random).
//
// What "state" means. The tables are keyed by the current observation, the
// paper's choice and the Markov state of a Markov domain. In a partially
// observable domain (Piano: the observation is the note, not the hand) the
// same key can give different outcomes for the same action; the environment
// is deterministic, so such a contradiction proves the key is not a state.
// The agent then refines its key, observation -> step (on the demonstrated
// trajectory the step index stands for the whole observation history) ->
// action history (the actions since reset, the true state of any
// deterministic environment, but a table that can grow as |A|^H), and
// rebuilds its tables from everything it has seen. It also refines when the
// coarse model claims no plan exists, since that is a proof only under the
// exact key. Under the action-history key a contradiction means the
// environment broke determinism (EnvironmentContractError), and an exhausted
// model means no plan reproduces the demonstration.
#pragma once

#include <memory>
#include <string>

#include "plots/agent.h"

namespace plots {

// What the tables are keyed by, coarsest first.
enum class StateKey {
  observation,     // the current observation
  step,            // the step index (= the observation history on the trajectory)
  action_history,  // the actions since reset
};

// "observation", "step", "action history".
std::string describe(StateKey key);

enum class TabularRule {
  rmax,  // RMax+: optimistic values planned through the learned model
  ucb,   // UCB+: an independent bandit per state, upper confidence bounds
};

class TabularAgent final : public Agent {
 public:
  // `first_key` is where the refinement starts; the registered agents start
  // at StateKey::observation.
  explicit TabularAgent(TabularRule rule, StateKey first_key = StateKey::observation);
  ~TabularAgent() override;
  TabularAgent(const TabularAgent&) = delete;
  TabularAgent& operator=(const TabularAgent&) = delete;

  void start(const Task& task) override;
  bool begin_episode() override;
  Action propose(std::size_t step, const Observation& observation, Rng& rng) override;
  void observe(std::size_t step, Action action, const Observation& next, bool matched) override;

  // "state_key_level" (0 observation, 1 step, 2 action history),
  // "state_key_refinements", "contradictions" (outcomes that disproved a
  // key), "model_states" and "known_state_actions" (table sizes under the
  // current key).
  AgentStats stats() const override;

  // The key in use now.
  StateKey state_key() const;

 private:
  struct Model;
  std::unique_ptr<Model> model_;
};

}  // namespace plots

// The paper's model-based baselines, RMax+ and UCB+ (section "Experiments"),
// registered as `rmax` and `ucb`, and our RMax+ variant `rmax-history`. All
// are tabular learners that build their tables as new states are seen, with
// the dense one-step reward of the paper (1 when the next observation
// matches the demonstration's, else 0 and the episode ends) and every state
// off the demonstrated trajectory grouped into one terminal state. All try
// every action of a state before trusting one: RMax+ because an untried
// action's optimistic value (the most reward still obtainable, H - t) is
// never below a tried one's, and ties go to the untried; UCB+ because an
// unpulled arm's confidence bound is infinite. In a deterministic domain one
// try fixes an action's outcome, so on a Markov chain of H steps and k
// actions every wrong action costs one episode: at most 1 + H(k - 1)
// episodes, k/2 fewer on average because the last episode runs through
// states it has never seen without trying their other actions. Where they
// differ: RMax+ plans through its model (it prefers a matching action whose
// successor can still lead to the end of the demonstration), UCB+ is myopic
// (among actions that matched it picks at random).
//
// What "state" means. The paper keys the tables by the current observation,
// which is the Markov state of a Markov domain (Island, Gem, CPR), and so do
// `rmax` and `ucb`. As in R-max with m = 1, a state-action pair is known
// after one try and its entry is never revised. In a partially observable
// domain (Piano: the observation is the note, not the hand) the same
// observation and action can later give another outcome; such an outcome is
// counted ("contradictions") and otherwise ignored, so the agent can keep
// repeating a failure it believes is a success. That is the paper's finding
// on Piano (30,000+ episodes): these agents end "not learned within budget".
// They never report that no plan exists, because a table keyed by something
// that may not be a state proves nothing. (Keyed by the action history from
// the start, as some tests build them, the table is exact: there a
// contradiction is an EnvironmentContractError and an exhausted model means
// that no plan exists.)
//
// `rmax-history` is ours, not the paper's: RMax+ that treats a contradiction
// as proof that its key is not a state (the environment is deterministic)
// and refines it, observation -> step (on the demonstrated trajectory the
// step index stands for the whole observation history) -> action history
// (the actions since reset, the true state of any deterministic environment,
// but a table that can grow as |A|^H), rebuilding its tables from everything
// it has seen. It also refines when the coarse model claims no plan exists.
// On a Markov domain it never refines and chooses exactly as `rmax` does.
// Under the action-history key a contradiction means the environment broke
// determinism (EnvironmentContractError), and an exhausted model means no
// plan reproduces the demonstration.
//
// Randomness: ties are broken by a SplitMix64 counter stream (CounterRng)
// keyed by one draw from the runner's generator at the first step, so a
// seed fixes the run. A step the runner repeats for the agent still
// advances that stream by the draw choosing it would have made, in O(1),
// so a run is the same with or without snapshots.
#pragma once

#include <memory>
#include <string>

#include "plots/agent.h"
#include "plots/export.h"

namespace plots {

// What the tables are keyed by, coarsest first.
enum class StateKey {
  observation,     // the current observation
  step,            // the step index (= the observation history on the trajectory)
  action_history,  // the actions since reset
};

// "observation", "step", "action history".
PLOTS_API std::string describe(StateKey key);

enum class TabularRule {
  rmax,  // RMax+: optimistic values planned through the learned model
  ucb,   // UCB+: an independent bandit per state, upper confidence bounds
};

// What the agent does when an outcome contradicts its table.
enum class KeyRefinement {
  none,              // the paper's: keep the first outcome, count the contradiction
  on_contradiction,  // ours: move to the next finer key and rebuild the tables
};

class PLOTS_API TabularAgent final : public Agent {
 public:
  // The tables start keyed by `first_key` (every registered agent starts at
  // StateKey::observation) and change key only under
  // KeyRefinement::on_contradiction.
  explicit TabularAgent(TabularRule rule, StateKey first_key = StateKey::observation,
                        KeyRefinement refinement = KeyRefinement::none);
  ~TabularAgent() override;
  TabularAgent(const TabularAgent&) = delete;
  TabularAgent& operator=(const TabularAgent&) = delete;

  void start(const Task& task) override;
  bool begin_episode() override;
  Action propose(std::size_t step, const Observation& observation, Rng& rng) override;
  void observe(std::size_t step, Action action, const Observation& next, bool matched) override;
  // The steps from reset through states where the table leaves no choice
  // (every action tried, exactly one matched): the last episode took them
  // and this one would too. Amortised O(1) an episode.
  std::size_t repeated_steps() override;

  // "state_key_level" (0 observation, 1 step, 2 action history),
  // "state_key_refinements", "contradictions" (outcomes that disagreed with
  // the table; under refinement each one disproved a key), "model_states"
  // and "known_state_actions" (table sizes under the current key).
  AgentStats stats() const override;

  // The key in use now, and what happens to it on a contradiction.
  StateKey state_key() const;
  KeyRefinement refinement() const;

 private:
  struct Model;
  std::unique_ptr<Model> model_;
};

}  // namespace plots

// Internal (docs/developer-guide.md, "Public and internal"): machinery of the
// library, not exported and not a stable API. plots/internal/ is installed
// because public classes hold some of it as members.
// The learner behind all three policy-gradient baselines: stochastic
// policies and a critic over one-hot inputs, trained on batches of whole
// episodes with PPO's clipped surrogate (Schulman et al., 2017), advantages
// from generalised advantage estimation (GAE) against the critic, and Adam.
// The paper's GAIL used TRPO from OpenAI baselines; PPO is its clipped
// first-order successor, and the one Stable-Baselines3 ships.
//
// It holds one policy network or several (Modular's one module per subtask
// label) sharing one critic. Every decision names the policy that makes it,
// so a batch mixes modules freely. Run with one epoch and one minibatch,
// each update is one step of the plain advantage actor-critic gradient
// psketch uses, because the clipped surrogate's gradient at ratio 1 is the
// policy gradient.
//
// The learner never sees an environment. Its agent hands it the input of
// each decision (categorical feature values, encoded one-hot here), the
// rewards, and the ends of episodes; all randomness comes from the Rng passed
// in, so the same seed gives the same weights on any thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "plots/internal/neural/adam.h"
#include "plots/internal/neural/mlp.h"
#include "plots/internal/neural/one_hot.h"
#include "plots/rng.h"

namespace plots::neural {

struct ActorCriticSettings {
  int policies = 1;                   // policy networks (modules)
  int choices = 2;                    // outputs of each policy network
  std::size_t features = 1;           // categorical features per input
  // The policies see the first `policy_features` of them (0: all), the
  // critic all: Modular's critic also sees the global step, which its
  // modules must not (docs/baselines.md).
  std::size_t policy_features = 0;
  std::vector<int> hidden = {64, 64}; // tanh layers of every network
  // Initial output biases of every policy network, one per choice, or empty
  // for zeros. Modular starts its stop choice at -3, as psketch does.
  std::vector<double> initial_choice_bias;
  AdamSettings optimiser;             // for every network
  int epochs = 4;                     // passes over a batch
  int minibatch_size = 64;            // decisions per gradient step; 0: the whole batch
  double clip = 0.2;                  // PPO's clip range
  double entropy_bonus = 0.0;         // weight of the entropy term
  double discount = 0.99;             // gamma
  double gae_lambda = 0.95;           // lambda; 1 gives Monte Carlo returns minus the critic
  bool normalise_advantages = true;   // per minibatch, to mean 0 and standard deviation 1
};

// Generalised advantage estimation (Schulman et al., 2016) over a batch of
// episodes, decision after decision; episode e ends just before
// episode_ends[e], in a terminal state (value 0). With
// delta_t = r_t + gamma V_{t+1} - V_t, the advantage is
// A_t = delta_t + gamma lambda A_{t+1} and the critic's target R_t = A_t + V_t.
void generalised_advantages(const std::vector<Real>& rewards, const std::vector<Real>& values,
                            const std::vector<std::size_t>& episode_ends, double discount, double lambda,
                            std::vector<Real>& advantages, std::vector<Real>& returns);

class ActorCritic {
 public:
  // Builds and initialises the networks from `rng`. Throws Error on
  // settings that make no network.
  ActorCritic(ActorCriticSettings settings, Rng& rng);

  const ActorCriticSettings& settings() const { return settings_; }

  // Policy `policy` chooses among its first `allowed` choices for the input
  // `features` (settings().features values, of which it sees the leading
  // policy_features); the decision is recorded for the next update. Allocates only when the input meets a value never seen
  // before, or the batch outgrows its storage.
  int decide(int policy, const std::int32_t* features, int allowed, Rng& rng);

  // Adds `reward` to the latest decision's reward (which starts at 0).
  void reward(double reward);

  // The latest decision ended its episode.
  void end_episode();

  std::size_t episodes() const { return episode_ends_.size(); }
  std::size_t decisions() const { return policy_of_.size(); }

  // The rewards of the recorded decisions, in order, for a learner that sets
  // them after the fact (GAIL's discriminator).
  std::vector<Real>& rewards() { return rewards_; }

  // Trains on the recorded episodes, then forgets them. Every recorded
  // decision must belong to an ended episode.
  void update(Rng& rng);

  long long updates() const { return updates_; }
  // Mean entropy of the policy over the decisions of the last update, as
  // the first pass saw it (nats).
  double last_entropy() const { return last_entropy_; }

 private:
  struct Network {
    Mlp<Real> mlp;
    Adam<Real> adam;
  };
  void train_minibatch(const std::size_t* indices, std::size_t count);

  ActorCriticSettings settings_;
  OneHotEncoder encoder_;
  std::vector<Network> policies_;
  Network critic_;

  // The batch: decision d's input is slots_[d * features, (d + 1) * features).
  std::vector<Slot> slots_;
  std::vector<int> policy_of_;
  std::vector<int> choices_;
  std::vector<int> allowed_;
  std::vector<Real> log_probs_;
  std::vector<Real> rewards_;
  std::vector<std::size_t> episode_ends_;  // one past each episode's last decision

  // Update scratch, kept to reuse its storage.
  std::vector<Real> values_;
  std::vector<Real> advantages_;
  std::vector<Real> returns_;
  std::vector<std::size_t> order_;
  std::vector<std::vector<std::size_t>> by_policy_;
  struct Gathered {
    std::vector<Slot> slots;
    std::vector<int> choices;
    std::vector<int> allowed;
    std::vector<Real> log_probs;
    std::vector<Real> advantages;
    std::vector<Real> returns;
  } gathered_;
  Mlp<Real>::BatchWorkspace workspace_;
  MatrixX<Real> output_gradient_;

  long long updates_ = 0;
  double last_entropy_ = 0;
  double entropy_sum_ = 0;
  bool first_pass_ = false;
};

}  // namespace plots::neural

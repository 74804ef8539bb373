// The paper's policy-gradient baselines (section "Experiments"), registered
// as `pg` and `gail`. Both train a stochastic policy over the observation
// (and the step index in aliased domains, policy_learning.h) with PPO and a
// GAE critic, on batches of whole episodes, through the same EpisodeRunner
// as every other agent: an episode ends at the first step that does not
// reproduce the demonstrated observation. They differ only in the reward.
//
// * `pg` (Policy Gradient): the dense per-step reward the runner reports, 1
//   when the step reproduced the demonstrated observation, else 0.
// * `gail` (GAIL from observations): the reward of a discriminator that
//   tells the demonstrated (observation, next observation) pairs from the
//   policy's (plots/internal/neural/discriminator.h). It ignores the runner's verdict
//   (which still ends the episode) and learns from the demonstrated
//   observations, which it reads from Task::demonstration: imitation
//   learning trains on the demonstration itself. No actions, no sketch.
//   By default its learning comes from the early ending (a positive reward
//   per step while the episode lasts); with absorbing_state it comes from
//   the discriminator (docs/baselines.md, "Where the learning comes from").
//
// Neither uses a sketch, and neither can prove that no plan exists, so a
// run ends learned or at its budget.
#pragma once

#include <memory>
#include <string>

#include "plots/agent.h"
#include "plots/baselines/policy_learning.h"
#include "plots/export.h"
#include "plots/internal/neural/hyperparameters.h"

namespace plots {

enum class PolicyReward {
  demonstration_match,  // pg: 1 for a reproduced step, 0 for the step that ends the episode
  discriminator,        // gail: -log(1 - D(o, o'))
};

struct PLOTS_API PolicyGradientParameters : PolicyLearnerParameters {
  // GAIL's discriminator (ignored by pg).
  double discriminator_learning_rate = 1e-3;
  int discriminator_width = 64;
  int discriminator_epochs = 1;       // passes over the policy's pairs per update
  int discriminator_minibatch_size = 64;  // policy pairs per gradient step; 0: all at once
  // Off: an episode's return ends where the runner ends the episode, at the
  // first mismatch, so a positive reward per step pays for staying on the
  // demonstration whatever the discriminator says. On: the absorbing-state
  // treatment of Kostrikov et al. (2019) over the fixed horizon H. An
  // episode that ends at step t < H - 1 continues, for the return and for
  // the discriminator, in an absorbing state for its remaining H - t - 1
  // steps: each is one policy pair (absorbing, absorbing) for the
  // discriminator to judge, and the discounted sum of their rewards is the
  // value the return bootstraps from where the episode ended. The
  // demonstration never enters the absorbing state, so a short episode is
  // worth less only as far as the discriminator has learned that.
  bool absorbing_state = false;

  // Every field by name.
  static const neural::HyperparameterTable<PolicyGradientParameters>& table();

  // The defaults for `environment`: the generic ones above, then the
  // per-domain choices of the sweep in docs/baselines.md.
  static PolicyGradientParameters for_environment(PolicyReward reward, const std::string& environment);
};

class PLOTS_API PolicyGradientAgent final : public Agent {
 public:
  // `overrides` are applied by name over the environment's defaults. Throws
  // InputError now if one names no hyperparameter or does not fit it.
  explicit PolicyGradientAgent(PolicyReward reward, neural::HyperparameterValues overrides = {});
  ~PolicyGradientAgent() override;
  PolicyGradientAgent(const PolicyGradientAgent&) = delete;
  PolicyGradientAgent& operator=(const PolicyGradientAgent&) = delete;

  // Throws InputError (naming the demo) if gail gets no demonstrated
  // observations.
  void start(const Task& task) override;
  // Always true: a stochastic policy proves nothing about plans.
  bool begin_episode() override;
  Action propose(std::size_t step, const Observation& observation, Rng& rng) override;
  void observe(std::size_t step, Action action, const Observation& next, bool matched) override;

  // "updates" (batches trained on), "decisions" (steps recorded since the
  // last update), "policy_entropy_millinats" (the policy's mean entropy in
  // the last update, x 1000); gail adds "discriminator_loss_milli" (its
  // mean logistic loss in the last round, x 1000) and, with absorbing_state,
  // "absorbing_pairs" (absorbing steps padded onto early-ended episodes).
  AgentStats stats() const override;

  // The parameters in effect since start().
  const PolicyGradientParameters& parameters() const;

 private:
  struct Learner;
  std::unique_ptr<Learner> learner_;
};

}  // namespace plots

// Internal (docs/developer-guide.md, "Public and internal"): machinery of the
// library, not exported and not a stable API. plots/internal/ is installed
// because public classes hold some of it as members.
// GAIL's discriminator (Ho and Ermon, 2016), from observations only: a
// network that tells the demonstrated transitions, (observation, next
// observation) pairs, from the policy's, trained with the logistic loss.
// Its verdict is the policy's reward, -log(1 - D(o, o')), where D is the
// probability it gives that the pair is the demonstrator's, as in OpenAI
// baselines' GAIL. The reward is positive, so while a wrong step ends the
// episode it also pays to stay on the demonstration, whatever the
// discriminator says: the early ending is what lets the default `gail` learn
// (it learns as fast with a frozen discriminator). gail's absorbing_state
// pads an early-ended episode to the horizon with absorbing pairs instead
// (plots/baselines/policy_gradient.h, docs/baselines.md).
//
// A pair is given as its categorical features, the observation's then the
// next observation's, and encoded one-hot like any other input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "plots/internal/neural/adam.h"
#include "plots/internal/neural/mlp.h"
#include "plots/internal/neural/one_hot.h"
#include "plots/rng.h"

namespace plots::neural {

struct DiscriminatorSettings {
  std::size_t features = 2;            // twice the observation size
  std::vector<int> hidden = {64, 64};
  AdamSettings optimiser;
  int epochs = 1;                      // passes over the policy's pairs per training round
  int minibatch_size = 64;             // policy pairs per gradient step; 0: all at once
};

class Discriminator {
 public:
  // Throws Error on settings that make no network.
  Discriminator(DiscriminatorSettings settings, Rng& rng);

  // One demonstrated transition; `pair` holds settings().features values.
  void add_expert_pair(const std::int32_t* pair);
  std::size_t expert_pairs() const { return expert_count_; }

  // One transition of the policy, kept until clear_policy_pairs().
  void add_policy_pair(const std::int32_t* pair);
  std::size_t policy_pairs() const { return policy_count_; }

  // A training round on the policy pairs held: every pass shuffles them into
  // minibatches and joins to each as many demonstrated transitions drawn
  // uniformly at random from `rng`. Needs expert pairs.
  void train(Rng& rng);

  // The reward -log(1 - D) of every policy pair held, in the order added,
  // into rewards[0, policy_pairs()).
  void policy_rewards(Real* rewards, Rng& rng);

  void clear_policy_pairs();

  // Mean logistic loss of the last training round's first pass.
  double last_loss() const { return last_loss_; }

 private:
  const DiscriminatorSettings settings_;
  OneHotEncoder encoder_;
  Mlp<Real> mlp_;
  Adam<Real> adam_;
  std::vector<Slot> expert_slots_;
  std::size_t expert_count_ = 0;
  std::vector<Slot> policy_slots_;
  std::size_t policy_count_ = 0;

  std::vector<std::size_t> order_;
  std::vector<Slot> batch_slots_;
  std::vector<Real> batch_labels_;
  Mlp<Real>::BatchWorkspace workspace_;
  MatrixX<Real> output_gradient_;
  double last_loss_ = 0;
};

}  // namespace plots::neural

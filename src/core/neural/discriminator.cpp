#include "plots/internal/neural/discriminator.h"

#include <algorithm>

#include "plots/errors.h"
#include "plots/internal/neural/losses.h"
#include "plots/internal/neural/minibatches.h"

namespace plots::neural {

namespace {

const DiscriminatorSettings& checked(const DiscriminatorSettings& settings) {
  if (settings.epochs < 1 || settings.minibatch_size < 0) throw Error("Discriminator: needs an epoch and a minibatch size");
  return settings;
}

}  // namespace

Discriminator::Discriminator(DiscriminatorSettings settings, Rng& rng)
    : settings_(checked(settings)),
      encoder_(settings_.features),
      mlp_(MlpShape{settings_.features, settings_.hidden, 1, 1.0}, rng),
      adam_(settings_.optimiser) {}

void Discriminator::add_expert_pair(const std::int32_t* pair) {
  const std::size_t begin = expert_slots_.size();
  expert_slots_.resize(begin + settings_.features);
  encoder_.encode(pair, expert_slots_.data() + begin);
  ++expert_count_;
}

void Discriminator::add_policy_pair(const std::int32_t* pair) {
  const std::size_t begin = policy_slots_.size();
  policy_slots_.resize(begin + settings_.features);
  encoder_.encode(pair, policy_slots_.data() + begin);
  ++policy_count_;
}

void Discriminator::train(Rng& rng) {
  if (expert_count_ == 0) throw Error("Discriminator::train: no demonstrated pairs");
  if (policy_count_ == 0) return;
  mlp_.ensure_slots(encoder_.slots(), rng);
  const std::size_t features = settings_.features;
  const std::size_t n = policy_count_;
  const std::size_t minibatches = minibatch_count(n, static_cast<std::size_t>(settings_.minibatch_size));

  double first_pass_loss = 0;
  for (int epoch = 0; epoch < settings_.epochs; ++epoch) {
    shuffle_indices(order_, n, rng);
    for (std::size_t m = 0; m < minibatches; ++m) {
      const std::size_t begin = m * n / minibatches;
      const std::size_t count = (m + 1) * n / minibatches - begin;
      // The policy's pairs (label 0), then as many demonstrated ones (label 1).
      batch_slots_.clear();
      batch_labels_.clear();
      for (std::size_t k = 0; k < count; ++k) {
        const Slot* pair = policy_slots_.data() + order_[begin + k] * features;
        batch_slots_.insert(batch_slots_.end(), pair, pair + features);
        batch_labels_.push_back(0);
      }
      for (std::size_t k = 0; k < count; ++k) {
        const Slot* pair = expert_slots_.data() + uniform_index(rng, expert_count_) * features;
        batch_slots_.insert(batch_slots_.end(), pair, pair + features);
        batch_labels_.push_back(1);
      }
      mlp_.zero_gradients();
      mlp_.forward_batch(batch_slots_.data(), static_cast<Eigen::Index>(2 * count), workspace_);
      const double loss = logistic_loss(workspace_.outputs, batch_labels_.data(), 1.0 / static_cast<double>(2 * count),
                                        output_gradient_);
      if (epoch == 0) first_pass_loss += loss * static_cast<double>(count);
      mlp_.backward_batch(output_gradient_, workspace_);
      adam_.step(mlp_.blocks());
    }
  }
  last_loss_ = first_pass_loss / static_cast<double>(n);
}

void Discriminator::policy_rewards(Real* rewards, Rng& rng) {
  if (policy_count_ == 0) return;
  mlp_.ensure_slots(encoder_.slots(), rng);
  mlp_.forward_batch(policy_slots_.data(), static_cast<Eigen::Index>(policy_count_), workspace_);
  // -log(1 - sigma(z)) = softplus(z).
  for (std::size_t i = 0; i < policy_count_; ++i) rewards[i] = static_cast<Real>(softplus(workspace_.outputs(0, static_cast<Eigen::Index>(i))));
}

void Discriminator::clear_policy_pairs() {
  policy_slots_.clear();
  policy_count_ = 0;
}

}  // namespace plots::neural

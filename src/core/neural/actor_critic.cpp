#include "plots/internal/neural/actor_critic.h"

#include <algorithm>
#include <cmath>

#include "plots/errors.h"
#include "plots/internal/neural/losses.h"
#include "plots/internal/neural/minibatches.h"

namespace plots::neural {

namespace {

std::size_t policy_features(const ActorCriticSettings& settings) {
  return settings.policy_features == 0 ? settings.features : settings.policy_features;
}

MlpShape policy_shape(const ActorCriticSettings& settings) {
  // A near-uniform first policy (output weights at 1/100 of a hidden
  // layer's scale), as Stable-Baselines3 initialises its policy head.
  return MlpShape{policy_features(settings), settings.hidden, settings.choices, 0.01};
}

MlpShape critic_shape(const ActorCriticSettings& settings) {
  return MlpShape{settings.features, settings.hidden, 1, 1.0};
}

void check(const ActorCriticSettings& settings) {
  if (settings.policies < 1 || settings.choices < 1) throw Error("ActorCritic: needs a policy and a choice");
  if (settings.epochs < 1 || settings.minibatch_size < 0) throw Error("ActorCritic: needs an epoch and a minibatch size");
  if (settings.policy_features > settings.features) throw Error("ActorCritic: policies cannot see more features than there are");
  if (!settings.initial_choice_bias.empty() &&
      settings.initial_choice_bias.size() != static_cast<std::size_t>(settings.choices)) {
    throw Error("ActorCritic: initial_choice_bias needs one entry per choice");
  }
}

template <typename T>
void append(std::vector<T>& into, const T* from, std::size_t count) {
  into.insert(into.end(), from, from + count);
}

}  // namespace

void generalised_advantages(const std::vector<Real>& rewards, const std::vector<Real>& values,
                            const std::vector<std::size_t>& episode_ends, double discount, double lambda,
                            std::vector<Real>& advantages, std::vector<Real>& returns) {
  const std::size_t n = rewards.size();
  if (values.size() != n || (n > 0 && (episode_ends.empty() || episode_ends.back() != n))) {
    throw Error("generalised_advantages: rewards, values and episode ends disagree");
  }
  advantages.resize(n);
  returns.resize(n);
  std::size_t begin = 0;
  for (std::size_t end : episode_ends) {
    double next_value = 0;  // the terminal state's
    double next_advantage = 0;
    for (std::size_t t = end; t-- > begin;) {
      const double value = static_cast<double>(values[t]);
      const double delta = static_cast<double>(rewards[t]) + discount * next_value - value;
      const double advantage = delta + discount * lambda * next_advantage;
      advantages[t] = static_cast<Real>(advantage);
      returns[t] = static_cast<Real>(advantage + value);
      next_value = value;
      next_advantage = advantage;
    }
    begin = end;
  }
}

ActorCritic::ActorCritic(ActorCriticSettings settings, Rng& rng)
    : settings_((check(settings), std::move(settings))),
      encoder_(settings_.features),
      critic_{Mlp<Real>(critic_shape(settings_), rng), Adam<Real>(settings_.optimiser)} {
  for (int p = 0; p < settings_.policies; ++p) {
    policies_.push_back(Network{Mlp<Real>(policy_shape(settings_), rng), Adam<Real>(settings_.optimiser)});
    if (!settings_.initial_choice_bias.empty()) {
      auto& bias = policies_.back().mlp.blocks().back().value;
      for (int c = 0; c < settings_.choices; ++c) bias(c, 0) = static_cast<Real>(settings_.initial_choice_bias[c]);
    }
  }
  by_policy_.resize(policies_.size());
}

int ActorCritic::decide(int policy, const std::int32_t* features, int allowed, Rng& rng) {
  if (policy < 0 || policy >= settings_.policies) throw Error("ActorCritic::decide: no such policy");
  if (allowed < 1 || allowed > settings_.choices) throw Error("ActorCritic::decide: allowed choices out of range");
  const std::size_t begin = slots_.size();
  slots_.resize(begin + settings_.features);
  encoder_.encode(features, slots_.data() + begin);

  Mlp<Real>& network = policies_[static_cast<std::size_t>(policy)].mlp;
  network.ensure_slots(encoder_.slots(), rng);
  const auto& logits = network.forward(slots_.data() + begin);
  Real log_prob = 0;
  const int choice = sample_choice(logits.data(), allowed, rng, &log_prob);

  policy_of_.push_back(policy);
  choices_.push_back(choice);
  allowed_.push_back(allowed);
  log_probs_.push_back(log_prob);
  rewards_.push_back(0);
  return choice;
}

void ActorCritic::reward(double reward) {
  if (rewards_.empty()) throw Error("ActorCritic::reward: no decision to reward");
  rewards_.back() += static_cast<Real>(reward);
}

void ActorCritic::end_episode() {
  if (decisions() == 0 || (!episode_ends_.empty() && episode_ends_.back() == decisions())) {
    throw Error("ActorCritic::end_episode: the episode has no decision");
  }
  episode_ends_.push_back(decisions());
}

void ActorCritic::train_minibatch(const std::size_t* indices, std::size_t count) {
  const std::size_t features = settings_.features;
  const std::size_t seen_by_policy = policy_features(settings_);
  const double scale = 1.0 / static_cast<double>(count);

  // Advantages normalised over the minibatch, as Stable-Baselines3 does.
  double mean = 0;
  double spread = 1;
  if (settings_.normalise_advantages && count > 1) {
    double sum = 0;
    double squares = 0;
    for (std::size_t k = 0; k < count; ++k) {
      const double a = static_cast<double>(advantages_[indices[k]]);
      sum += a;
      squares += a * a;
    }
    mean = sum / static_cast<double>(count);
    const double variance = std::max(0.0, squares / static_cast<double>(count) - mean * mean);
    spread = std::sqrt(variance) + 1e-8;
  }

  for (auto& bucket : by_policy_) bucket.clear();
  for (std::size_t k = 0; k < count; ++k) by_policy_[static_cast<std::size_t>(policy_of_[indices[k]])].push_back(indices[k]);

  Gathered& g = gathered_;
  for (std::size_t p = 0; p < policies_.size(); ++p) {
    const std::vector<std::size_t>& bucket = by_policy_[p];
    if (bucket.empty()) continue;
    g.slots.clear();
    g.choices.clear();
    g.allowed.clear();
    g.log_probs.clear();
    g.advantages.clear();
    for (std::size_t d : bucket) {
      append(g.slots, slots_.data() + d * features, seen_by_policy);
      g.choices.push_back(choices_[d]);
      g.allowed.push_back(allowed_[d]);
      g.log_probs.push_back(log_probs_[d]);
      g.advantages.push_back(static_cast<Real>((static_cast<double>(advantages_[d]) - mean) / spread));
    }
    Network& policy = policies_[p];
    policy.mlp.zero_gradients();
    policy.mlp.forward_batch(g.slots.data(), static_cast<Eigen::Index>(bucket.size()), workspace_);
    PolicyLossReport report;
    clipped_policy_loss(workspace_.outputs,
                        PolicySamples<Real>{g.choices.data(), g.allowed.data(), g.log_probs.data(), g.advantages.data()},
                        settings_.clip, settings_.entropy_bonus, scale, output_gradient_, &report);
    if (first_pass_) entropy_sum_ += report.entropy;
    policy.mlp.backward_batch(output_gradient_, workspace_);
    policy.adam.step(policy.mlp.blocks());
  }

  g.slots.clear();
  g.returns.clear();
  for (std::size_t k = 0; k < count; ++k) {
    append(g.slots, slots_.data() + indices[k] * features, features);
    g.returns.push_back(returns_[indices[k]]);
  }
  critic_.mlp.zero_gradients();
  critic_.mlp.forward_batch(g.slots.data(), static_cast<Eigen::Index>(count), workspace_);
  squared_error_loss(workspace_.outputs, g.returns.data(), scale, output_gradient_);
  critic_.mlp.backward_batch(output_gradient_, workspace_);
  critic_.adam.step(critic_.mlp.blocks());
}

void ActorCritic::update(Rng& rng) {
  if (decisions() == 0) return;
  if (episode_ends_.empty() || episode_ends_.back() != decisions()) {
    throw Error("ActorCritic::update: the last episode has not ended");
  }
  // Every network gets weights for every slot the batch uses.
  critic_.mlp.ensure_slots(encoder_.slots(), rng);
  for (Network& policy : policies_) policy.mlp.ensure_slots(encoder_.slots(), rng);

  critic_.mlp.forward_batch(slots_.data(), static_cast<Eigen::Index>(decisions()), workspace_);
  values_.assign(workspace_.outputs.data(), workspace_.outputs.data() + decisions());
  generalised_advantages(rewards_, values_, episode_ends_, settings_.discount, settings_.gae_lambda, advantages_,
                         returns_);

  const std::size_t n = decisions();
  const std::size_t minibatches = minibatch_count(n, static_cast<std::size_t>(settings_.minibatch_size));
  entropy_sum_ = 0;
  for (int epoch = 0; epoch < settings_.epochs; ++epoch) {
    first_pass_ = epoch == 0;
    shuffle_indices(order_, n, rng);
    for (std::size_t m = 0; m < minibatches; ++m) {
      const std::size_t begin = m * n / minibatches;
      const std::size_t end = (m + 1) * n / minibatches;
      train_minibatch(order_.data() + begin, end - begin);
    }
  }
  last_entropy_ = entropy_sum_ / static_cast<double>(n);
  ++updates_;

  slots_.clear();
  policy_of_.clear();
  choices_.clear();
  allowed_.clear();
  log_probs_.clear();
  rewards_.clear();
  episode_ends_.clear();
}

}  // namespace plots::neural

#include "plots/baselines/policy_learning.h"

#include <algorithm>

#include "plots/errors.h"

namespace plots {

neural::ActorCriticSettings actor_critic_settings(const PolicyLearnerParameters& parameters, int policies,
                                                  int choices, std::size_t features) {
  neural::ActorCriticSettings settings;
  settings.policies = policies;
  settings.choices = choices;
  settings.features = features;
  settings.hidden.assign(static_cast<std::size_t>(parameters.hidden_layers), parameters.width);
  settings.optimiser.learning_rate = parameters.learning_rate;
  settings.optimiser.max_gradient_norm = parameters.max_gradient_norm;
  settings.epochs = parameters.epochs;
  settings.minibatch_size = parameters.minibatch_size;
  settings.clip = parameters.clip;
  settings.entropy_bonus = parameters.entropy_bonus;
  settings.discount = parameters.discount;
  settings.gae_lambda = parameters.gae_lambda;
  settings.normalise_advantages = parameters.normalise_advantages;
  return settings;
}

AgentStats actor_critic_stats(const neural::ActorCritic* learner) {
  if (!learner) return {{"updates", 0}, {"decisions", 0}, {"policy_entropy_millinats", 0}};
  return {{"updates", learner->updates()},
          {"decisions", static_cast<long long>(learner->decisions())},
          {"policy_entropy_millinats", static_cast<long long>(1000 * learner->last_entropy())}};
}

const std::int32_t* PolicyInput::build(const Observation& observation, std::initializer_list<std::int32_t> extras) {
  if (extras.size() != extras_) throw Error("PolicyInput::build: wrong number of extra features");
  if (values_.empty()) {
    observation_size_ = observation.size();
    values_.resize(observation_size_ + extras_);
    if (values_.empty()) {
      throw InputError("a policy-gradient baseline needs observations with at least one value, or step_input=1");
    }
  }
  if (observation.size() != observation_size_) {
    throw EnvironmentContractError("an observation has " + std::to_string(observation.size()) +
                                   " values, the first had " + std::to_string(observation_size_));
  }
  std::copy(observation.begin(), observation.end(), values_.begin());
  std::copy(extras.begin(), extras.end(), values_.begin() + static_cast<long>(observation_size_));
  return values_.data();
}

}  // namespace plots

#include "plots/baselines/policy_gradient.h"

#include <algorithm>
#include <optional>
#include <utility>
#include <vector>

#include "plots/errors.h"
#include "plots/internal/neural/actor_critic.h"
#include "plots/internal/neural/discriminator.h"
#include "plots/registry.h"

namespace plots {

namespace {

const char* agent_name(PolicyReward reward) { return reward == PolicyReward::discriminator ? "gail" : "pg"; }

// The per-domain defaults (docs/baselines.md, "The sweep"): the sweep's
// best setting on 3 seeds (docs/baselines-sweep.csv), kept where it also
// beat the generic defaults over seeds 1..10. On piano it did not, for
// either agent, so piano keeps the generic ones, as do Island and CPR,
// which were not swept.
const std::vector<DomainDefaults>& domain_defaults(PolicyReward reward) {
  static const std::vector<DomainDefaults> pg = {
      {"gem", {{"width", 128}}},
  };
  static const std::vector<DomainDefaults> gail = {
      {"gem", {{"learning_rate", 0.003}, {"width", 128}}},
  };
  return reward == PolicyReward::discriminator ? gail : pg;
}

}  // namespace

const neural::HyperparameterTable<PolicyGradientParameters>& PolicyGradientParameters::table() {
  static const neural::HyperparameterTable<PolicyGradientParameters> table = [] {
    using P = PolicyGradientParameters;
    auto entries = policy_learner_entries<P>();
    entries.push_back({"discriminator_learning_rate", "gail: Adam's step size for the discriminator",
                       &P::discriminator_learning_rate, 1e-7, 1.0});
    entries.push_back(
        {"discriminator_width", "gail: units per hidden layer of the discriminator", &P::discriminator_width, 1, 4096});
    entries.push_back({"discriminator_epochs", "gail: discriminator passes over the policy's pairs per update",
                       &P::discriminator_epochs, 1, 1000});
    entries.push_back({"discriminator_minibatch_size", "gail: policy pairs per discriminator step (0: all at once)",
                       &P::discriminator_minibatch_size, 0, 1000000});
    entries.push_back({"absorbing_state",
                       "gail: 1: an episode that ends early goes on in an absorbing state to the horizon, for the "
                       "return and the discriminator (Kostrikov et al. 2019)",
                       &P::absorbing_state, 0, 1});
    return neural::HyperparameterTable<P>(std::move(entries));
  }();
  return table;
}

PolicyGradientParameters PolicyGradientParameters::for_environment(PolicyReward reward,
                                                                   const std::string& environment) {
  return defaults_for_environment(table(), PolicyGradientParameters{}, domain_defaults(reward), environment);
}

struct PolicyGradientAgent::Learner {
  PolicyReward reward = PolicyReward::demonstration_match;
  neural::HyperparameterValues overrides;
  PolicyGradientParameters parameters;
  int num_actions = 0;
  std::size_t horizon = 0;
  std::vector<Observation> demonstration;  // gail only

  PolicyInput input;
  std::optional<neural::ActorCritic> actor_critic;  // built at the first step, when the observation size is known
  std::optional<neural::Discriminator> discriminator;
  std::vector<std::int32_t> pair;  // gail: the current (observation, next observation)[, absorbing flag]
  // gail with absorbing_state: the pair that stands for a step in the
  // absorbing state, and per decision since the last update the absorbing
  // steps that followed it (non-zero only where an episode ended early).
  std::vector<std::int32_t> absorbing_pair;
  std::vector<std::size_t> absorbing_steps_after;
  std::vector<neural::Real> pair_rewards;
  long long absorbing_pairs = 0;  // in all, for the stats

  bool absorbing() const { return reward == PolicyReward::discriminator && parameters.absorbing_state; }

  std::string where() const { return std::string("agent '") + agent_name(reward) + "'"; }

  void build(const Observation& observation, Rng& rng) {
    actor_critic.emplace(actor_critic_settings(parameters, 1, num_actions, input.features()), rng);
    if (reward != PolicyReward::discriminator) return;
    const std::size_t size = observation.size();
    neural::DiscriminatorSettings settings;
    // With absorbing_state a last feature tells the absorbing pair (1) from
    // the real ones (0).
    settings.features = 2 * size + (absorbing() ? 1 : 0);
    settings.hidden.assign(static_cast<std::size_t>(parameters.hidden_layers), parameters.discriminator_width);
    settings.optimiser.learning_rate = parameters.discriminator_learning_rate;
    settings.epochs = parameters.discriminator_epochs;
    settings.minibatch_size = parameters.discriminator_minibatch_size;
    discriminator.emplace(settings, rng);
    pair.assign(settings.features, 0);
    for (std::size_t t = 0; t + 1 < demonstration.size(); ++t) {
      std::copy(demonstration[t].begin(), demonstration[t].end(), pair.begin());
      std::copy(demonstration[t + 1].begin(), demonstration[t + 1].end(), pair.begin() + static_cast<long>(size));
      discriminator->add_expert_pair(pair.data());
    }
    if (absorbing()) {
      // The first demonstrated pair is every feature's reference value
      // (one_hot.h), so the absorbing pair switches on the flag's input alone.
      absorbing_pair.assign(settings.features, 0);
      std::copy(demonstration[0].begin(), demonstration[0].end(), absorbing_pair.begin());
      std::copy(demonstration[1].begin(), demonstration[1].end(), absorbing_pair.begin() + static_cast<long>(size));
      absorbing_pair.back() = 1;
    }
  }

  // The rewards of the decisions since the last update from the
  // discriminator's verdicts on their pairs: a decision's own pair, plus,
  // where its episode ended early, the discounted rewards of the absorbing
  // steps up to the horizon (gamma^i for the i-th step after it).
  void absorbing_rewards(Rng& rng) {
    pair_rewards.resize(discriminator->policy_pairs());
    discriminator->policy_rewards(pair_rewards.data(), rng);
    std::vector<neural::Real>& rewards = actor_critic->rewards();
    if (rewards.size() != absorbing_steps_after.size()) {
      throw Error(where() + ": " + std::to_string(rewards.size()) + " decisions but " +
                  std::to_string(absorbing_steps_after.size()) + " recorded pairs");
    }
    std::size_t next_pair = 0;
    for (std::size_t d = 0; d < rewards.size(); ++d) {
      rewards[d] = pair_rewards[next_pair++];
      const std::size_t steps = absorbing_steps_after[d];
      if (steps == 0) continue;
      const double absorbing_reward = pair_rewards[next_pair];
      next_pair += steps;
      double weight = 1.0;
      double tail = 0.0;
      for (std::size_t i = 0; i < steps; ++i) {
        weight *= parameters.discount;
        tail += weight * absorbing_reward;
      }
      rewards[d] += static_cast<neural::Real>(tail);
    }
    absorbing_steps_after.clear();
  }

  void train(Rng& rng) {
    if (discriminator) {
      discriminator->train(rng);
      if (absorbing()) {
        absorbing_rewards(rng);
      } else {
        discriminator->policy_rewards(actor_critic->rewards().data(), rng);
      }
      discriminator->clear_policy_pairs();
    }
    actor_critic->update(rng);
  }
};

PolicyGradientAgent::PolicyGradientAgent(PolicyReward reward, neural::HyperparameterValues overrides)
    : learner_(std::make_unique<Learner>()) {
  learner_->reward = reward;
  PolicyGradientParameters::table().check_all(overrides, learner_->where());
  learner_->overrides = std::move(overrides);
}

PolicyGradientAgent::~PolicyGradientAgent() = default;

void PolicyGradientAgent::start(const Task& task) {
  Learner& l = *learner_;
  if (task.num_actions <= 0) throw InputError(l.where() + ": the environment has no actions");
  if (l.reward == PolicyReward::discriminator && task.demonstration.size() != task.horizon + 1) {
    throw InputError(l.where() + " (GAIL) trains its discriminator on the demonstrated observations of " +
                     task.demo_source + ", but the task does not carry them");
  }
  l.parameters = PolicyGradientParameters::for_environment(l.reward, task.environment);
  PolicyGradientParameters::table().set_all(l.parameters, l.overrides, l.where());
  l.num_actions = task.num_actions;
  l.horizon = task.horizon;
  l.demonstration = l.reward == PolicyReward::discriminator ? task.demonstration : std::vector<Observation>{};
  l.input = PolicyInput(l.parameters.step_input ? 1 : 0);
  l.actor_critic.reset();
  l.discriminator.reset();
  l.absorbing_steps_after.clear();
  l.absorbing_pairs = 0;
}

bool PolicyGradientAgent::begin_episode() { return true; }

Action PolicyGradientAgent::propose(std::size_t step, const Observation& observation, Rng& rng) {
  Learner& l = *learner_;
  const auto step_index = static_cast<std::int32_t>(step);
  const std::int32_t* features =
      l.parameters.step_input ? l.input.build(observation, {step_index}) : l.input.build(observation, {});
  if (!l.actor_critic) l.build(observation, rng);
  // Updates fall between episodes, where the runner hands us its generator.
  if (step == 0 && l.actor_critic->episodes() >= static_cast<std::size_t>(l.parameters.batch_episodes)) l.train(rng);
  if (l.discriminator) std::copy(observation.begin(), observation.end(), l.pair.begin());
  return l.actor_critic->decide(0, features, l.num_actions, rng);
}

void PolicyGradientAgent::observe(std::size_t step, Action /*action*/, const Observation& next, bool matched) {
  Learner& l = *learner_;
  if (l.discriminator) {
    if (2 * next.size() + (l.absorbing() ? 1 : 0) != l.pair.size()) {
      throw EnvironmentContractError(l.where() + ": the observation after step " + std::to_string(step) +
                                     " has " + std::to_string(next.size()) + " values, the first had " +
                                     std::to_string((l.pair.size() - (l.absorbing() ? 1 : 0)) / 2));
    }
    std::copy(next.begin(), next.end(), l.pair.begin() + static_cast<long>(next.size()));
    l.discriminator->add_policy_pair(l.pair.data());
    if (l.absorbing()) {
      const std::size_t absorbing_steps = matched ? 0 : l.horizon - step - 1;
      for (std::size_t i = 0; i < absorbing_steps; ++i) l.discriminator->add_policy_pair(l.absorbing_pair.data());
      l.absorbing_pairs += static_cast<long long>(absorbing_steps);
      l.absorbing_steps_after.push_back(absorbing_steps);
    }
  } else {
    l.actor_critic->reward(matched ? 1.0 : 0.0);
  }
  if (!matched || step + 1 == l.horizon) l.actor_critic->end_episode();
}

AgentStats PolicyGradientAgent::stats() const {
  const Learner& l = *learner_;
  AgentStats stats = actor_critic_stats(l.actor_critic ? &*l.actor_critic : nullptr);
  if (l.discriminator) stats["discriminator_loss_milli"] = static_cast<long long>(1000 * l.discriminator->last_loss());
  if (l.absorbing()) stats["absorbing_pairs"] = l.absorbing_pairs;
  return stats;
}

const PolicyGradientParameters& PolicyGradientAgent::parameters() const { return learner_->parameters; }

namespace registrars {

void register_policy_gradient_baselines(Registry& registry) {
  const auto& table = PolicyGradientParameters::table();
  for (const PolicyReward reward : {PolicyReward::demonstration_match, PolicyReward::discriminator}) {
    const bool gail = reward == PolicyReward::discriminator;
    registry.add(AgentEntry{
        agent_name(reward),
        gail ? "GAIL (paper baseline): PPO on the reward of a discriminator of demonstrated vs own (observation, next "
               "observation) pairs; no sketch, no actions"
             : "Policy Gradient (paper baseline): PPO with a GAE critic on the dense per-step reward (1 for a "
               "reproduced step); no sketch",
        [reward, &table](const Parameters& parameters) {
          return std::make_unique<PolicyGradientAgent>(reward, given_hyperparameters(table, parameters));
        },
        registry_parameters(table, PolicyGradientParameters{}), /*needs=*/{},
        // GAIL is Table 1's last column; the paper reports PG only in Figure 3.
        gail ? std::optional<int>(7) : std::nullopt,
        // Minutes a run, where the other agents take milliseconds.
        /*benchmarked_by_default=*/false, AgentFamily::policy_gradient});
  }
}

}  // namespace registrars
}  // namespace plots

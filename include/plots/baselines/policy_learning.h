// What the paper's three policy-gradient baselines (`pg`, `gail`,
// `modular`; policy_gradient.h, modular.h) share: the hyperparameters of
// their actor-critic learner, named in one table, and the input their
// networks see. docs/baselines.md describes the learners, the sweep behind
// the defaults and its results.
//
// The input. Every network sees the current observation, one-hot per
// feature (plots/internal/neural/one_hot.h), and the step index, one-hot
// (`step_input`, on by default). Where a domain is aliased, so that the
// demonstration shows the same observation at steps that need different
// actions (CPR's 30 pushes in a row, Piano's notes heard from different hand
// positions), the step is what makes the procedure representable: it is an
// open-loop plan, a function of the step, and a reactive policy of an
// aliased observation cannot represent it, whatever its training. Where the
// domain is not aliased (Island, Gem, the chains) the step adds no
// information: the runner ends an episode at the first mismatch, so a
// policy only ever acts on demonstrated observations, and there each one
// names its step. It changes how the network generalises, though: on the
// observation alone, pg and gail learned Gem on none of 3 seeds within
// 30,000 episodes (docs/baselines.md), we think because a never-reached
// step looks like the steps around it and inherits their choices.
//
// The defaults a learner starts from are the generic ones below, then the
// per-domain choices its agent registers for the Task's environment, then
// the user's assignments by name.
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <variant>
#include <vector>

#include "plots/agent.h"
#include "plots/environment.h"
#include "plots/export.h"
#include "plots/internal/neural/actor_critic.h"
#include "plots/internal/neural/hyperparameters.h"
#include "plots/parameters.h"

namespace plots {

struct PLOTS_API PolicyLearnerParameters {
  double learning_rate = 1e-3;     // Adam's step size, policy and critic alike
  int batch_episodes = 8;          // whole episodes per update
  int epochs = 4;                  // passes over a batch
  int minibatch_size = 64;         // decisions per gradient step; 0: the whole batch
  int width = 64;                  // units per hidden layer
  int hidden_layers = 1;           // tanh layers
  double entropy_bonus = 0.1;      // weight of the policy's entropy in the loss
  double clip = 0.2;               // PPO's clip range
  double discount = 0.99;          // gamma
  double gae_lambda = 0.95;        // GAE's lambda
  double max_gradient_norm = 0.5;  // global norm the gradients are clipped to
  // Off by default: centring advantages per minibatch makes the failure that
  // ends an episode at the frontier look better than the batch's average
  // and reinforces it (docs/baselines.md).
  bool normalise_advantages = false;
  bool step_input = true;          // the step index joins the observation
};

// Entries for the fields of PolicyLearnerParameters, for the table of an
// agent's parameter struct that extends it.
template <typename Parameters>
std::vector<typename neural::HyperparameterTable<Parameters>::Entry> policy_learner_entries() {
  using P = PolicyLearnerParameters;
  return {
      {"learning_rate", "Adam's step size for the policy and the critic", &P::learning_rate, 1e-7, 1.0},
      {"batch_episodes", "whole episodes per update", &P::batch_episodes, 1, 100000},
      {"epochs", "passes over a batch", &P::epochs, 1, 1000},
      {"minibatch_size", "decisions per gradient step (0: the whole batch)", &P::minibatch_size, 0, 1000000},
      {"width", "units per hidden layer", &P::width, 1, 4096},
      {"hidden_layers", "tanh layers per network", &P::hidden_layers, 1, 8},
      {"entropy_bonus", "weight of the policy's entropy in the loss", &P::entropy_bonus, 0.0, 10.0},
      {"clip", "PPO's clip range for the probability ratio", &P::clip, 1e-3, 10.0},
      {"discount", "discount factor gamma", &P::discount, 0.0, 1.0},
      {"gae_lambda", "lambda of generalised advantage estimation (1: Monte Carlo returns)", &P::gae_lambda, 0.0, 1.0},
      {"max_gradient_norm", "global gradient norm clipped to before each step (0: no clipping)", &P::max_gradient_norm,
       0.0, 1e6},
      {"normalise_advantages", "1: advantages scaled to mean 0, sd 1 per minibatch", &P::normalise_advantages, 0, 1},
      {"step_input", "1: the step index joins the observation in the input", &P::step_input, 0, 1},
  };
}

// A domain's defaults: named assignments applied over the generic defaults
// when the Task's environment is `environment`.
struct PLOTS_API DomainDefaults {
  std::string environment;
  neural::HyperparameterValues values;
};

template <typename Parameters>
Parameters defaults_for_environment(const neural::HyperparameterTable<Parameters>& table, Parameters parameters,
                                    const std::vector<DomainDefaults>& domains, const std::string& environment) {
  for (const DomainDefaults& domain : domains) {
    if (domain.environment == environment) table.set_all(parameters, domain.values, "defaults for " + environment);
  }
  return parameters;
}

// The fields of `table` as registry parameters (plots/parameters.h) with
// the values of `defaults`, so that a spec such as
// `gail(learning_rate=0.003)` sets one; the table still checks its range.
template <typename Settings>
ParameterSpecs registry_parameters(const neural::HyperparameterTable<Settings>& table, const Settings& defaults) {
  ParameterSpecs specs;
  for (const auto& entry : table.entries()) {
    const double value = table.get(defaults, entry);
    if (std::holds_alternative<double Settings::*>(entry.field)) {
      specs.push_back(real_parameter(entry.name, value, entry.description));
    } else if (std::holds_alternative<int Settings::*>(entry.field)) {
      specs.push_back(integer_parameter(entry.name, static_cast<std::int64_t>(value), entry.description));
    } else {
      specs.push_back(boolean_parameter(entry.name, value != 0, entry.description));
    }
  }
  return specs;
}

// The parameters a spec gave (Parameters::given), as assignments by name:
// what an agent applies over its domain's defaults.
template <typename Settings>
neural::HyperparameterValues given_hyperparameters(const neural::HyperparameterTable<Settings>& table,
                                                   const Parameters& parameters) {
  neural::HyperparameterValues values;
  for (const auto& entry : table.entries()) {
    if (!parameters.given(entry.name)) continue;
    if (std::holds_alternative<double Settings::*>(entry.field)) {
      values.emplace_back(entry.name, parameters.real(entry.name));
    } else if (std::holds_alternative<int Settings::*>(entry.field)) {
      values.emplace_back(entry.name, static_cast<double>(parameters.integer(entry.name)));
    } else {
      values.emplace_back(entry.name, parameters.boolean(entry.name) ? 1.0 : 0.0);
    }
  }
  return values;
}

// The learner's settings for `policies` policies of `choices` choices each
// over inputs of `features` categorical features.
PLOTS_API neural::ActorCriticSettings actor_critic_settings(const PolicyLearnerParameters& parameters, int policies,
                                                  int choices, std::size_t features);

// "updates", "decisions" (recorded since the last update) and
// "policy_entropy_millinats" (the policy's mean entropy in the last update,
// x 1000) of `learner`, or zeros before it exists.
PLOTS_API AgentStats actor_critic_stats(const neural::ActorCritic* learner);

// The input of a decision: the observation's values, then `extras` more
// categorical features (step indices). Sized by the first observation;
// throws EnvironmentContractError if a later one has another size.
class PLOTS_API PolicyInput {
 public:
  explicit PolicyInput(std::size_t extras = 0) : extras_(extras) {}

  // The number of features, once the first observation is known, else 0.
  std::size_t features() const { return values_.size(); }

  // The observation's values followed by `extras` (as many as the
  // constructor said), in a buffer valid until the next call.
  const std::int32_t* build(const Observation& observation, std::initializer_list<std::int32_t> extras);

 private:
  std::size_t extras_ = 0;
  std::size_t observation_size_ = 0;
  std::vector<std::int32_t> values_;
};

}  // namespace plots

#include "plots/baselines/modular.h"

#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "plots/errors.h"
#include "plots/internal/neural/actor_critic.h"
#include "plots/registry.h"

namespace plots {

namespace {

// The per-domain defaults (docs/baselines.md, "The sweep"): the sweep's
// best setting on 3 seeds (docs/baselines-sweep.csv), kept where it also
// beat the generic defaults over seeds 1..10, as it did on both domains
// swept. Island and CPR were not swept and keep psketch's settings.
const std::vector<DomainDefaults>& domain_defaults() {
  static const std::vector<DomainDefaults> modular = {
      {"gem", {{"learning_rate", 0.003}, {"entropy_bonus", 0.1}}},
      {"piano", {{"learning_rate", 0.003}, {"entropy_bonus", 0.1}}},
  };
  return modular;
}

const char* const kWhere = "agent 'modular'";

}  // namespace

// psketch's ModularACModel: one hidden layer of 128 units, Monte Carlo
// returns discounted by 0.9 against the critic, one gradient step per batch,
// an entropy weight of 0.001, a step size of 0.001, and gradients rescaled
// when their norm exceeds 1.
ModularParameters::ModularParameters() {
  learning_rate = 1e-3;
  epochs = 1;
  minibatch_size = 0;
  width = 128;
  hidden_layers = 1;
  entropy_bonus = 1e-3;
  discount = 0.9;
  gae_lambda = 1.0;
  max_gradient_norm = 1.0;
  normalise_advantages = false;
}

const neural::HyperparameterTable<ModularParameters>& ModularParameters::table() {
  static const neural::HyperparameterTable<ModularParameters> table = [] {
    using P = ModularParameters;
    auto entries = policy_learner_entries<P>();
    entries.push_back({"stop_bias", "initial output bias of every module's stop choice", &P::stop_bias, -100.0, 100.0});
    return neural::HyperparameterTable<P>(std::move(entries));
  }();
  return table;
}

ModularParameters ModularParameters::for_environment(const std::string& environment) {
  return defaults_for_environment(table(), ModularParameters{}, domain_defaults(), environment);
}

struct ModularAgent::Learner {
  neural::HyperparameterValues overrides;
  ModularParameters parameters;
  int num_actions = 0;
  std::size_t horizon = 0;
  std::vector<int> module_of_element;  // per sketch element, the module of its label
  int modules = 0;

  PolicyInput input;
  std::optional<neural::ActorCritic> actor_critic;  // built at the first step, when the observation size is known
  std::size_t element = 0;        // the sketch element whose module is acting
  std::size_t element_start = 0;  // the step at which it took over
  long long stops = 0;

  // The module sees the observation and its own step (steps since it took
  // over), so that one module can serve every instance of its label; the
  // critic also sees the global step. Without step_input, the observation.
  const std::int32_t* features(std::size_t step, const Observation& observation) {
    if (!parameters.step_input) return input.build(observation, {});
    return input.build(observation, {static_cast<std::int32_t>(step - element_start), static_cast<std::int32_t>(step)});
  }
};

ModularAgent::ModularAgent(neural::HyperparameterValues overrides) : learner_(std::make_unique<Learner>()) {
  ModularParameters::table().check_all(overrides, kWhere);
  learner_->overrides = std::move(overrides);
}

ModularAgent::~ModularAgent() = default;

void ModularAgent::start(const Task& task) {
  Learner& l = *learner_;
  if (!task.structure.sketch || task.structure.sketch->empty()) {
    throw InputError(std::string(kWhere) + " (Modular) needs the demonstration's sketch, but " + task.demo_source +
                     " has no field 'sketch'; use 'pg' or 'gail' for a demo without one");
  }
  if (task.num_actions <= 0) throw InputError(std::string(kWhere) + ": the environment has no actions");
  l.parameters = ModularParameters::for_environment(task.environment);
  ModularParameters::table().set_all(l.parameters, l.overrides, kWhere);
  l.num_actions = task.num_actions;
  l.horizon = task.horizon;
  std::map<std::string, int> module_of_label;
  l.module_of_element.clear();
  for (const std::string& label : *task.structure.sketch) {
    auto [it, fresh] = module_of_label.try_emplace(label, static_cast<int>(module_of_label.size()));
    l.module_of_element.push_back(it->second);
  }
  l.modules = static_cast<int>(module_of_label.size());
  l.input = PolicyInput(l.parameters.step_input ? 2 : 0);
  l.actor_critic.reset();
  l.stops = 0;
}

bool ModularAgent::begin_episode() {
  learner_->element = 0;
  learner_->element_start = 0;
  return true;
}

Action ModularAgent::propose(std::size_t step, const Observation& observation, Rng& rng) {
  Learner& l = *learner_;
  const int stop = l.num_actions;  // the choice after the environment's actions
  const std::int32_t* features = l.features(step, observation);
  if (!l.actor_critic) {
    neural::ActorCriticSettings settings =
        actor_critic_settings(l.parameters, l.modules, l.num_actions + 1, l.input.features());
    if (l.parameters.step_input) settings.policy_features = settings.features - 1;  // not the global step
    settings.initial_choice_bias.assign(static_cast<std::size_t>(l.num_actions + 1), 0.0);
    settings.initial_choice_bias[static_cast<std::size_t>(stop)] = l.parameters.stop_bias;
    l.actor_critic.emplace(std::move(settings), rng);
  }
  // Updates fall between episodes, where the runner hands us its generator.
  if (step == 0 && l.actor_critic->episodes() >= static_cast<std::size_t>(l.parameters.batch_episodes)) {
    l.actor_critic->update(rng);
  }
  for (;;) {
    // The last module cannot stop (nothing follows it), nor can a module
    // that has not acted: every sketch element covers an action.
    const bool may_stop = step > l.element_start && l.element + 1 < l.module_of_element.size();
    const int choice = l.actor_critic->decide(l.module_of_element[l.element], features,
                                              may_stop ? l.num_actions + 1 : l.num_actions, rng);
    if (choice != stop) return choice;
    // A stop: a decision of its own, reward 0, and the next module takes
    // over at the same step.
    ++l.stops;
    ++l.element;
    l.element_start = step;
    features = l.features(step, observation);
  }
}

void ModularAgent::observe(std::size_t step, Action /*action*/, const Observation& /*next*/, bool matched) {
  Learner& l = *learner_;
  l.actor_critic->reward(matched ? 1.0 : 0.0);
  if (!matched || step + 1 == l.horizon) l.actor_critic->end_episode();
}

AgentStats ModularAgent::stats() const {
  const Learner& l = *learner_;
  AgentStats stats = actor_critic_stats(l.actor_critic ? &*l.actor_critic : nullptr);
  stats["modules"] = l.modules;
  stats["stops"] = l.stops;
  return stats;
}

const ModularParameters& ModularAgent::parameters() const { return learner_->parameters; }

namespace registrars {

void register_modular_baseline(Registry& registry) {
  const auto& table = ModularParameters::table();
  AgentEntry entry{"modular",
                          "Modular (paper baseline, Andreas et al.'s policy sketches): one actor-critic module per "
                          "sketch label plus a stop action, run in the sketch's order, dense per-step reward",
                          [&table](const Parameters& parameters) {
                            return std::make_unique<ModularAgent>(given_hyperparameters(table, parameters));
                          },
                          registry_parameters(table, ModularParameters{}), AgentNeeds{/*sketch=*/true},
                          /*table1_column=*/std::nullopt, /*benchmarked_by_default=*/false,
                          AgentFamily::policy_gradient};
  entry.reads = DemonstrationUse::sketch;
  registry.add(std::move(entry));
}

}  // namespace registrars
}  // namespace plots

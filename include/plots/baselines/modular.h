// The paper's Modular baseline (section "Experiments"), registered as
// `modular`: the policy-sketch agent of Andreas, Klein and Levine (ICML
// 2017; github.com/jacobandreas/psketch, whose ModularACModel it follows).
// One policy module per distinct subtask label of the demonstration's
// sketch, each choosing among the environment's actions plus a stop
// action. The modules run in the order of the sketch: the module of the
// current element acts until it chooses stop, and then the next element's
// module takes over at the same step. As the paper did, it learns from the
// dense per-step reward (1 when a step reproduces the demonstrated
// observation), with an actor-critic update (one gradient step per batch of
// episodes, Monte Carlo returns minus a critic, as psketch). A module sees
// the observation and its own step, the steps since it took over, so one
// module can play every instance of its label (Piano's twenty figures); the
// critic also sees the global step.
//
// Where it departs from psketch, because the runner, not the agent, ends
// episodes here: the last element's module cannot stop (there is no module
// after it), and no module may stop before it has acted (every element of a
// sketch covers at least one action); psketch's forced stop after 15 steps
// is dropped, because CPR's compressions are longer than that. A stop is a
// decision of its own with reward 0 and no environment step, as in psketch.
//
// Needs the demo's sketch; throws InputError naming the demo without one.
#pragma once

#include <memory>
#include <string>

#include "plots/agent.h"
#include "plots/baselines/policy_learning.h"
#include "plots/export.h"
#include "plots/internal/neural/hyperparameters.h"

namespace plots {

struct PLOTS_API ModularParameters : PolicyLearnerParameters {
  // The initial output bias of the stop choice: psketch starts it at -3, so
  // a fresh module rarely stops.
  double stop_bias = -3.0;

  ModularParameters();

  // Every field by name.
  static const neural::HyperparameterTable<ModularParameters>& table();

  // The defaults for `environment`: the generic ones above, then the
  // per-domain choices of the sweep in docs/baselines.md.
  static ModularParameters for_environment(const std::string& environment);
};

class PLOTS_API ModularAgent final : public Agent {
 public:
  // `overrides` are applied by name over the environment's defaults. Throws
  // InputError now if one names no hyperparameter or does not fit it.
  explicit ModularAgent(neural::HyperparameterValues overrides = {});
  ~ModularAgent() override;
  ModularAgent(const ModularAgent&) = delete;
  ModularAgent& operator=(const ModularAgent&) = delete;

  // Throws InputError (naming the demo) without a sketch.
  void start(const Task& task) override;
  // Always true: a stochastic policy proves nothing about plans. Starts the
  // episode at the sketch's first element.
  bool begin_episode() override;
  Action propose(std::size_t step, const Observation& observation, Rng& rng) override;
  void observe(std::size_t step, Action action, const Observation& next, bool matched) override;

  // "updates", "decisions", "policy_entropy_millinats" as for pg, "modules"
  // (distinct labels), "stops" (stop decisions so far).
  AgentStats stats() const override;

  const ModularParameters& parameters() const;

 private:
  struct Learner;
  std::unique_ptr<Learner> learner_;
};

}  // namespace plots

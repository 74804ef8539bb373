#include "plots/continuous/runner.h"

#include <cmath>
#include <utility>

#include <nlohmann/json.hpp>

#include "detail/observation_distance.h"
#include "detail/run_bookkeeping.h"

namespace plots {

namespace {

// Bit-identical, without Eigen's size assertion on vectors of different lengths.
bool identical(const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return a.size() == b.size() && a == b; }

}  // namespace

// Everything the oracle needs lives in the runner's learn() call; the oracle
// only refers to it, and exposes none of it but run_episode's reports, so an
// agent cannot reach the environment or the demonstration through it.
struct EpisodeOracle::State {
  ContinuousEnvironment* environment = nullptr;
  const ContinuousDemonstration* demo = nullptr;
  ActionBounds bounds;
  std::string agent_name;
  std::uint64_t max_episodes = 0;
  ContinuousObservation initial;  // what reset() returns, every time
  ContinuousLearnResult* result = nullptr;  // counts episodes and steps
  detail::RunBookkeeping* bookkeeping = nullptr;

  bool complete = false;
  bool stopped = false;
  // The longest matched prefix any episode reached, with what it observed.
  std::vector<ContinuousAction> best_plan;
  std::vector<ContinuousObservation> best_observations;
  std::vector<double> best_distances;
};

std::uint64_t EpisodeOracle::episodes_used() const { return state_.result->episodes; }

std::uint64_t EpisodeOracle::episodes_remaining() const {
  if (state_.complete || state_.stopped) return 0;
  const std::uint64_t used = state_.result->episodes;
  return state_.max_episodes > used ? state_.max_episodes - used : 0;
}

std::size_t EpisodeOracle::horizon() const { return state_.demo->horizon(); }

EpisodeReport EpisodeOracle::run_episode(const std::vector<ContinuousAction>& actions) {
  State& state = state_;
  const ContinuousDemonstration& demo = *state.demo;
  ContinuousLearnResult& result = *state.result;
  const std::string who = "agent '" + state.agent_name + "'";
  if (state.complete) {
    throw NoEpisodesLeft(who + " asked for an episode after the demonstration was already reproduced");
  }
  if (state.stopped || state.bookkeeping->stop_requested()) {
    state.stopped = true;
    throw NoEpisodesLeft(who + ": the run was asked to stop");
  }
  if (result.episodes >= state.max_episodes) {
    throw NoEpisodesLeft(who + ": the budget of " + std::to_string(state.max_episodes) + " episodes is spent");
  }
  if (actions.empty() || actions.size() > demo.horizon()) {
    throw Error(who + " asked for an episode of " + std::to_string(actions.size()) +
                " actions; an episode holds 1 to " + std::to_string(demo.horizon()) + " (the horizon)");
  }
  // Checked before the reset so that a refused request costs no episode.
  for (std::size_t t = 0; t < actions.size(); ++t) {
    check_action(actions[t], state.bounds, who + ", action " + std::to_string(t));
  }

  const ContinuousObservation initial = state.environment->reset();
  ++result.episodes;
  ++result.episodes_per_step[actions.size() - 1];
  if (!identical(initial, state.initial)) {
    throw EnvironmentContractError("environment '" + demo.environment +
                                   "': reset() returned a different observation than before; it must be bit-identical "
                                   "every time");
  }

  EpisodeReport report;
  report.observations.reserve(actions.size());
  report.distances.reserve(actions.size());
  for (std::size_t t = 0; t < actions.size(); ++t) {
    ContinuousObservation next = state.environment->step(actions[t]);
    ++result.steps;
    const double distance = detail::observation_distance(next, demo.observations[t + 1]);
    report.observations.push_back(std::move(next));
    report.distances.push_back(distance);
    if (!(distance <= demo.tolerance)) break;
    ++report.matched;
  }
  report.complete = report.matched == demo.horizon();
  state.complete = report.complete;

  if (report.matched > state.best_plan.size()) {
    state.best_plan.assign(actions.begin(), actions.begin() + static_cast<std::ptrdiff_t>(report.matched));
    state.best_observations.assign(report.observations.begin(),
                                   report.observations.begin() + static_cast<std::ptrdiff_t>(report.matched));
    state.best_distances.assign(report.distances.begin(),
                                report.distances.begin() + static_cast<std::ptrdiff_t>(report.matched));
  }
  state.bookkeeping->episode_ended(report.matched, state.best_plan.size());
  return report;
}

ContinuousEpisodeRunner::ContinuousEpisodeRunner(ContinuousEnvironmentFactory make_environment,
                                                 ContinuousDemonstration demo, RunnerOptions options)
    : make_environment_(std::move(make_environment)), demo_(std::move(demo)), options_(std::move(options)) {
  if (!make_environment_) throw Error("ContinuousEpisodeRunner: no environment factory given");
  demo_.validate();
  auto probe = make_environment_();
  check_action_bounds(probe->action_bounds(), "environment '" + demo_.environment + "'");
  check_fits(demo_, *probe);
  initial_observation_ = probe->reset();
  demo_sha256_ = continuous_demonstration_sha256(demo_);
}

namespace {

// Replays `plan` on a brand-new environment: it must reproduce, bit for bit,
// the observations the learning episodes saw (and so match within tolerance
// at every step). A difference means the environment is not deterministic.
void verify_on_fresh_instance(const ContinuousEnvironmentFactory& make_environment,
                              const ContinuousDemonstration& demo, const std::vector<ContinuousAction>& plan,
                              const std::vector<ContinuousObservation>& seen) {
  auto fresh = make_environment();
  const std::vector<ContinuousObservation> replayed = continuous_rollout(*fresh, plan);
  for (std::size_t t = 0; t < replayed.size(); ++t) {
    if (!identical(replayed[t], seen[t])) {
      throw EnvironmentContractError("verification: replaying the learned plan on a fresh '" + demo.environment +
                                     "' environment gives a different observation at step " + std::to_string(t) +
                                     "; the environment is not deterministic");
    }
    if (!(detail::observation_distance(replayed[t], demo.observations[t]) <= demo.tolerance)) {
      throw EnvironmentContractError("verification: the learned plan misses the demonstration at step " +
                                     std::to_string(t) + " on a fresh '" + demo.environment + "' environment");
    }
  }
}

}  // namespace

ContinuousLearnResult ContinuousEpisodeRunner::learn(ContinuousAgent& agent, const std::string& agent_name) {
  ContinuousLearnResult result;
  detail::RunBookkeeping bookkeeping(result, options_, demo_.environment, agent_name, demo_.horizon(), demo_.source,
                                     demo_sha256_);
  auto environment = make_environment_();

  ContinuousTask task;
  task.bounds = environment->action_bounds();
  check_action_bounds(task.bounds, "environment '" + demo_.environment + "'");
  for (std::size_t i = 0; i < task.action_dimension(); ++i) task.action_names.push_back(environment->action_component_name(i));
  task.observation_dimension = environment->observation_dimension();
  task.horizon = demo_.horizon();
  task.tolerance = demo_.tolerance;
  task.structure = demo_.structure;
  task.demo_source = demo_.source;
  agent.start(task);

  result.tolerance = demo_.tolerance;
  result.action_names = task.action_names;
  result.episodes_per_step.assign(demo_.horizon(), 0);

  EpisodeOracle::State state;
  state.environment = environment.get();
  state.demo = &demo_;
  state.bounds = task.bounds;
  state.agent_name = agent_name;
  state.max_episodes = options_.max_episodes;
  state.initial = initial_observation_;
  state.result = &result;
  state.bookkeeping = &bookkeeping;
  EpisodeOracle oracle(state);

  Rng rng = make_rng(options_.seed, kAgentStream);
  try {
    agent.search(oracle, rng);
  } catch (const NoEpisodesLeft&) {
    // The budget ran out, the run was stopped, or the agent asked again
    // after success; the outcome below says which.
  }

  result.plan = state.best_plan;
  result.observations.push_back(initial_observation_);
  result.observations.insert(result.observations.end(), state.best_observations.begin(), state.best_observations.end());
  result.distances = state.best_distances;

  if (state.complete) {
    verify_on_fresh_instance(make_environment_, demo_, result.plan, result.observations);
    result.outcome = Outcome::learned;
  } else if (state.stopped) {
    result.outcome = Outcome::stopped;
  } else if (result.episodes >= options_.max_episodes) {
    result.outcome = Outcome::budget_exhausted;
  } else {
    result.outcome = Outcome::gave_up;
  }
  bookkeeping.finish(agent.stats(), result.plan.size());
  return result;
}

namespace {

nlohmann::json vectors(const std::vector<Eigen::VectorXd>& values) {
  nlohmann::json array = nlohmann::json::array();
  for (const Eigen::VectorXd& value : values) array.push_back(std::vector<double>(value.data(), value.data() + value.size()));
  return array;
}

}  // namespace

std::string to_json(const ContinuousLearnResult& result, JsonOptions options) {
  nlohmann::json document = detail::run_report_json(result, options);
  document["tolerance"] = result.tolerance;
  document["action_names"] = result.action_names;
  document["plan"] = vectors(result.plan);
  document["plan_length"] = result.plan.size();
  document["observations"] = vectors(result.observations);
  document["distances"] = result.distances;
  document["episodes_per_step"] = result.episodes_per_step;
  return detail::dump(document, options);
}

}  // namespace plots

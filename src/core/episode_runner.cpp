#include "plots/episode_runner.h"

#include <utility>

#include "detail/run_bookkeeping.h"

namespace plots {

EpisodeRunner::EpisodeRunner(EnvironmentFactory make_environment, Demonstration demo, RunnerOptions options)
    : make_environment_(std::move(make_environment)), demo_(std::move(demo)), options_(std::move(options)) {
  if (!make_environment_) throw Error("EpisodeRunner: no environment factory given");
  auto probe = make_environment_();
  check_fits(demo_, *probe);
  demo_sha256_ = demonstration_sha256(demo_);
}

namespace {

// Replays `plan` on a brand-new environment and compares every observation
// with the demonstration. A failure means the environment is not
// deterministic (or not freshly constructed the same way), which breaks the
// contract every agent relies on.
void verify_on_fresh_instance(const EnvironmentFactory& make_environment, const Demonstration& demo,
                              const std::vector<Action>& plan) {
  auto fresh = make_environment();
  if (fresh->reset() != demo.observations[0]) {
    throw EnvironmentContractError("verification: a fresh '" + demo.environment +
                                   "' environment does not reset to the demonstrated initial observation");
  }
  for (std::size_t t = 0; t < plan.size(); ++t) {
    if (fresh->step(plan[t]) != demo.observations[t + 1]) {
      throw EnvironmentContractError("verification: replaying the learned plan on a fresh '" + demo.environment +
                                     "' environment diverges from the demonstration at step " + std::to_string(t) +
                                     "; the environment is not deterministic");
    }
  }
}

}  // namespace

LearnResult EpisodeRunner::learn(Agent& agent, const std::string& agent_name) {
  const std::size_t horizon = demo_.horizon();
  LearnResult result;
  detail::RunBookkeeping bookkeeping(result, options_, demo_.environment, agent_name, horizon, demo_.source,
                                     demo_sha256_);
  auto environment = make_environment_();

  Task task;
  task.num_actions = environment->num_actions();
  for (Action a = 0; a < task.num_actions; ++a) task.action_names.push_back(environment->action_name(a));
  task.horizon = horizon;
  task.structure = demo_.structure;
  task.demo_source = demo_.source;
  task.environment = demo_.environment;
  task.demonstration = demo_.observations;
  agent.start(task);

  Rng rng = make_rng(options_.seed, kAgentStream);
  std::vector<Action> episode_actions;
  episode_actions.reserve(horizon);
  bool finished = false;

  while (!finished && result.episodes < options_.max_episodes) {
    if (bookkeeping.stop_requested()) {
      result.outcome = Outcome::stopped;
      break;
    }
    if (!agent.begin_episode()) {
      result.outcome = Outcome::no_plan_exists;
      break;
    }
    Observation observation = environment->reset();
    ++result.episodes;
    episode_actions.clear();

    std::size_t step = 0;
    for (; step < horizon; ++step) {
      const Action action = agent.propose(step, observation, rng);
      observation = environment->step(action);
      ++result.steps;
      const bool matched = observation == demo_.observations[step + 1];
      agent.observe(step, action, observation, matched);
      if (!matched) break;
      episode_actions.push_back(action);
    }
    if (episode_actions.size() > result.plan.size()) result.plan = episode_actions;
    bookkeeping.episode_ended(episode_actions.size(), result.plan.size());
    if (step == horizon) {
      verify_on_fresh_instance(make_environment_, demo_, result.plan);
      result.outcome = Outcome::learned;
      finished = true;
    }
  }

  result.action_names = task.action_names;
  for (Action a : result.plan) result.plan_names.push_back(task.action_names[static_cast<std::size_t>(a)]);
  bookkeeping.finish(agent.stats(), result.plan.size());
  return result;
}

std::string to_json(const LearnResult& result, JsonOptions options) {
  nlohmann::json document = detail::run_report_json(result, options);
  document["action_names"] = result.action_names;
  document["plan"] = result.plan;
  document["plan_names"] = result.plan_names;
  document["plan_length"] = result.plan.size();
  return detail::dump(document, options);
}

}  // namespace plots

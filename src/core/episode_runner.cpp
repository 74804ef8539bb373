#include "plots/episode_runner.h"

#include <chrono>
#include <utility>

#include <nlohmann/json.hpp>

namespace plots {

std::string describe(Outcome outcome) {
  switch (outcome) {
    case Outcome::learned: return "learned";
    case Outcome::budget_exhausted: return "not learned within budget";
    case Outcome::no_plan_exists: return "no plan reproduces this demonstration";
  }
  return "unknown";
}

EpisodeRunner::EpisodeRunner(EnvironmentFactory make_environment, Demonstration demo, RunnerOptions options)
    : make_environment_(std::move(make_environment)), demo_(std::move(demo)), options_(options) {
  if (!make_environment_) throw Error("EpisodeRunner: no environment factory given");
  auto probe = make_environment_();
  check_fits(demo_, *probe);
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
  const auto started = std::chrono::steady_clock::now();
  const std::size_t horizon = demo_.horizon();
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

  LearnResult result;
  result.environment = demo_.environment;
  result.agent = agent_name;
  result.seed = options_.seed;
  result.horizon = horizon;

  Rng rng = make_rng(options_.seed, kAgentStream);
  std::vector<Action> episode_actions;
  episode_actions.reserve(horizon);
  bool finished = false;

  while (!finished && result.episodes < options_.max_episodes) {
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
    if (options_.record_curve) result.matched_per_episode.push_back(static_cast<std::uint32_t>(episode_actions.size()));
    if (episode_actions.size() > result.plan.size()) result.plan = episode_actions;
    if (step == horizon) {
      verify_on_fresh_instance(make_environment_, demo_, result.plan);
      result.outcome = Outcome::learned;
      finished = true;
    }
  }

  for (Action a : result.plan) result.plan_names.push_back(environment->action_name(a));
  result.agent_stats = agent.stats();
  if (auto it = result.agent_stats.find("backtracks"); it != result.agent_stats.end()) result.backtracks = it->second;
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

std::string to_json(const LearnResult& result, bool with_curve) {
  nlohmann::json document;
  document["environment"] = result.environment;
  document["agent"] = result.agent;
  document["seed"] = result.seed;
  document["outcome"] = describe(result.outcome);
  document["learned"] = result.learned();
  document["horizon"] = result.horizon;
  document["plan"] = result.plan;
  document["plan_names"] = result.plan_names;
  document["plan_length"] = result.plan.size();
  document["episodes"] = result.episodes;
  document["steps"] = result.steps;
  document["backtracks"] = result.backtracks;
  document["agent_stats"] = result.agent_stats;
  document["wall_seconds"] = result.wall_seconds;
  if (with_curve) document["matched_per_episode"] = result.matched_per_episode;
  return document.dump(2);
}

}  // namespace plots

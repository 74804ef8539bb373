// plots-scale: one learning run of one agent on a long sketched chain
// (bench/sketch_chains.h), for the scale figures of docs/benchmarks.md and
// docs/agents.md. Prints one JSON line: H, episodes, steps, the CPU seconds
// of the whole run and of the agent's exploration strategy alone (the
// tracker, the repeat table or the oracle's lookups; the rest is the
// runner's replay of the matched prefix and BPS's bookkeeping), and the
// process's peak RSS. Run one agent per process so peak RSS is its own:
//
//   /usr/bin/time -v build/bench/plots-scale --agent sketch --horizon 10000
//
// With --tracker-only the agent is not run: the strategy is fed the expert
// plan directly, one extension and one suggestion per step, which is the
// strategy's work on a run that never guesses wrong.
//
// Exit codes: 0 learned (or fed), 1 not learned within the budget, 2 usage
// error, 3 internal error.
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "plots/agents/nosketch.h"
#include "plots/agents/oracle.h"
#include "plots/agents/sketch_hypotheses.h"
#include "plots/plots.h"
#include "sketch_chains.h"

namespace {

std::unique_ptr<plots::ExplorationStrategy> make_strategy(const std::string& agent, std::size_t hypotheses) {
  if (agent == "sketch") return std::make_unique<plots::PlotsSketch>(hypotheses);
  if (agent == "nosketch") return std::make_unique<plots::PlotsNoSketch>();
  if (agent == "oracle") return std::make_unique<plots::OracleAlignment>();
  if (agent == "bps") return nullptr;
  throw plots::InputError("plots-scale: --agent must be sketch, nosketch, oracle or bps, not '" + agent + "'");
}

double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

double peak_rss_megabytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"One learning run of one agent on a long sketched synthetic chain; prints a JSON line.", "plots-scale"};
  std::string agent = "sketch";
  std::size_t horizon = 10000;
  std::size_t labels = 8;
  int actions = 5;
  std::uint64_t chain_seed = 1;
  std::uint64_t seed = 1;
  std::size_t hypotheses = 0;
  std::uint64_t max_episodes = 1000000;
  bool tracker_only = false;
  std::size_t alias_every = 0;
  app.add_option("--agent", agent, "sketch, nosketch, oracle or bps")->capture_default_str();
  app.add_option("--horizon", horizon, "about how many actions the chain has")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--labels", labels, "distinct subtasks in the sketch")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--actions", actions, "actions k")->check(CLI::Range(2, 1000))->capture_default_str();
  app.add_option("--chain-seed", chain_seed, "draws the sketch and the subtasks' actions")->capture_default_str();
  app.add_option("--seed", seed, "the learning run's seed")->capture_default_str();
  app.add_option("--hypotheses", hypotheses, "sketch's N1 (0 = default)")->capture_default_str();
  app.add_option("--max-episodes", max_episodes, "episode budget")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--alias-every", alias_every,
                 "every N-th step gets a decoy that dooms the run 3 steps later (0 = none), to make the search backtrack")
      ->capture_default_str();
  app.add_flag("--tracker-only", tracker_only, "feed the expert plan to the strategy instead of learning");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  try {
    plots::ChainSpec spec = plots::bench::sketch_chain(horizon, labels, chain_seed, actions);
    spec.alias_every = alias_every;
    spec.alias_depth = 3;
    plots::SyntheticChain chain(spec);
    const plots::Demonstration demo = chain.record("chain-sketch");
    double strategy_seconds = 0;
    const double cpu_before = process_cpu_seconds();
    std::unique_ptr<plots::ExplorationStrategy> strategy = make_strategy(agent, hypotheses);
    std::uint64_t episodes = 0, steps = 0;
    bool learned = true;
    plots::AgentStats stats;
    if (tracker_only) {
      if (!strategy) throw plots::InputError("plots-scale: --tracker-only needs an agent with a strategy, not bps");
      plots::Task task;
      task.num_actions = actions;
      task.horizon = demo.horizon();
      task.structure = demo.structure;
      task.demo_source = "generated sketch chain";
      plots::bench::TimedStrategy timed(std::move(strategy), strategy_seconds);
      timed.start(task);
      plots::Rng rng = plots::make_rng(seed, plots::kAgentStream);
      std::vector<plots::Action> plan;
      const std::vector<bool> none_failed(static_cast<std::size_t>(actions), false);
      for (plots::Action action : chain.expert_plan()) {
        (void)timed.suggest(plan, none_failed, rng);
        plan.push_back(action);
        timed.on_extend(plan);
      }
      timed.add_stats(stats);
    } else {
      plots::PlanSearchAgent search(strategy ? std::make_unique<plots::bench::TimedStrategy>(std::move(strategy), strategy_seconds)
                                             : nullptr);
      plots::RunnerOptions options;
      options.seed = seed;
      options.max_episodes = max_episodes;
      options.record_curve = false;
      plots::EpisodeRunner runner([spec] { return std::make_unique<plots::SyntheticChain>(spec); }, demo, options);
      const plots::LearnResult result = runner.learn(search, agent);
      episodes = result.episodes;
      steps = result.steps;
      learned = result.learned();
      stats = result.agent_stats;
    }
    const double cpu = process_cpu_seconds() - cpu_before;
    std::string counters;
    for (const auto& [name, value] : stats) {
      counters += (counters.empty() ? "\"" : ",\"") + name + "\":" + std::to_string(value);
    }
    std::printf(
        "{\"agent\":\"%s\",\"mode\":\"%s\",\"horizon\":%zu,\"sketch_elements\":%zu,\"labels\":%zu,\"actions\":%d,"
        "\"alias_every\":%zu,\"seed\":%llu,\"learned\":%s,\"episodes\":%llu,\"steps\":%llu,\"cpu_seconds\":%.3f,"
        "\"strategy_cpu_seconds\":%.3f,\"peak_rss_mb\":%.1f,\"agent_stats\":{%s}}\n",
        agent.c_str(), tracker_only ? "tracker-only" : "learn", demo.horizon(), spec.sketch.size(), labels, actions,
        alias_every, static_cast<unsigned long long>(seed), learned ? "true" : "false", static_cast<unsigned long long>(episodes),
        static_cast<unsigned long long>(steps), cpu, strategy_seconds, peak_rss_megabytes(), counters.c_str());
    return learned ? 0 : 1;
  } catch (const plots::InputError& e) {
    std::cerr << "plots-scale: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "plots-scale: " << e.what() << "\n";
    return 3;
  }
}

// plots-scale: one learning run of one agent on a long sketched chain
// (bench/sketch_chains.h), or with --plain on a plain chain of --horizon
// steps, for the scale figures of docs/benchmarks.md and docs/agents.md.
// Prints one JSON line: H, episodes, steps (the paper's count), the steps
// the simulator executed, the CPU seconds of the whole run and of the
// agent's exploration strategy alone (the tracker, the repeat table or the
// oracle's lookups; only with --time-strategy, whose clock reads around
// every strategy call are system calls that inflate the run's own CPU time,
// or --tracker-only), the wall time against a bare loop of as many
// simulator steps (how close the run is to the simulator's own cost), and
// the process's peak RSS. Run one agent per process so peak RSS is its own:
//
//   /usr/bin/time -v build/bench/plots-scale --agent sketch --horizon 10000
//   build/bench/plots-scale --plain --agent rmax --horizon 100000
//
// With --tracker-only the agent is not run: the strategy is fed the expert
// plan directly, one extension and one suggestion per step, which is the
// strategy's work on a run that never guesses wrong.
//
// Exit codes: 0 learned (or fed), 1 not learned within the budget, 2 usage
// error, 3 internal error.
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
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
  throw plots::InputError("plots-scale: --agent must be sketch, nosketch, oracle, bps, auto, rmax or ucb, not '" + agent +
                          "'");
}

bool is_tabular(const std::string& agent) { return agent == "rmax" || agent == "ucb"; }

// Agents run whole from the registry rather than as PlanSearchAgent with one
// of the strategies above: the tabular baselines and PLOTS-Auto (whose
// strategy also watches observations, through its own agent).
bool is_registered_whole(const std::string& agent) { return is_tabular(agent) || agent == "auto"; }

// Seconds a bare loop takes to execute `steps` steps of `chain` along its
// expert plan (reset, then step_into into one reused buffer): the least
// any run that simulates that many steps can cost. Timed over at least
// 10^6 steps and scaled, so that short runs get a stable figure.
double bare_step_loop_seconds(plots::SyntheticChain& chain, std::uint64_t steps) {
  const std::vector<plots::Action>& plan = chain.expert_plan();
  const std::uint64_t timed = std::max<std::uint64_t>(steps, 1000000);
  plots::Observation next;
  std::int64_t checksum = 0;
  const auto start = std::chrono::steady_clock::now();
  for (std::uint64_t done = 0; done < timed;) {
    chain.reset();
    for (std::size_t t = 0; t < plan.size() && done < timed; ++t, ++done) {
      chain.step_into(plan[t], next);
      checksum += next[0];
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (checksum == -1) std::puts("");  // keeps the loop from being optimised away
  return seconds * static_cast<double>(steps) / static_cast<double>(timed);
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
  bool plain = false;
  bool no_snapshots = false;
  std::size_t alias_every = 0;
  app.add_option("--agent", agent, "sketch, nosketch, oracle, bps or auto; with --plain also rmax or ucb")->capture_default_str();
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
  app.add_flag("--plain", plain, "a plain chain of --horizon steps (no sketch), for bps, rmax and ucb");
  bool time_strategy = false;
  app.add_flag("--time-strategy", time_strategy,
               "also time the strategy alone (strategy_cpu_seconds); its clock reads are system calls that add "
               "to cpu_seconds");
  app.add_flag("--no-snapshots", no_snapshots, "reset and replay the matched prefix every episode, as before snapshots");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  try {
    plots::ChainSpec spec;
    if (plain) {
      spec.horizon = horizon;
      spec.num_actions = actions;
      spec.seed = chain_seed;
    } else {
      spec = plots::bench::sketch_chain(horizon, labels, chain_seed, actions);
    }
    if (is_tabular(agent) && !plain) throw plots::InputError("plots-scale: --agent " + agent + " needs --plain");
    spec.alias_every = alias_every;
    spec.alias_depth = 3;
    plots::SyntheticChain chain(spec);
    const plots::Demonstration demo = chain.record("chain-sketch");
    double strategy_seconds = 0;
    const double cpu_before = process_cpu_seconds();
    std::unique_ptr<plots::ExplorationStrategy> strategy =
        is_registered_whole(agent) ? nullptr : make_strategy(agent, hypotheses);
    std::uint64_t episodes = 0, steps = 0, simulator_steps = 0;
    double wall_seconds = 0;
    bool learned = true;
    plots::AgentStats stats;
    if (tracker_only) {
      if (!strategy) {
        throw plots::InputError("plots-scale: --tracker-only needs sketch, nosketch or oracle, not " + agent);
      }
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
      std::unique_ptr<plots::Agent> learner;
      if (is_registered_whole(agent)) {
        learner = plots::Registry::builtin().choose_agent(agent).make();
      } else {
        if (strategy && time_strategy) {
          strategy = std::make_unique<plots::bench::TimedStrategy>(std::move(strategy), strategy_seconds);
        }
        learner = std::make_unique<plots::PlanSearchAgent>(std::move(strategy));
      }
      plots::RunnerOptions options;
      options.seed = seed;
      options.max_episodes = max_episodes;
      options.record_curve = false;
      options.use_snapshots = !no_snapshots;
      plots::EpisodeRunner runner([spec] { return std::make_unique<plots::SyntheticChain>(spec); }, demo, options);
      const plots::LearnResult result = runner.learn(*learner, agent);
      episodes = result.episodes;
      steps = result.steps;
      simulator_steps = result.simulator_steps;
      wall_seconds = result.wall_seconds;
      learned = result.learned();
      stats = result.agent_stats;
    }
    const double cpu = process_cpu_seconds() - cpu_before;
    const double bare_seconds = bare_step_loop_seconds(chain, simulator_steps);
    // null when the strategy was not timed (a learning run without --time-strategy, or bps, auto, rmax, ucb).
    std::string strategy_timing = "null";
    if (tracker_only || (time_strategy && !is_registered_whole(agent) && agent != "bps")) {
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "%.3f", strategy_seconds);
      strategy_timing = buffer;
    }
    std::string counters;
    for (const auto& [name, value] : stats) {
      counters += (counters.empty() ? "\"" : ",\"") + name + "\":" + std::to_string(value);
    }
    std::printf(
        "{\"agent\":\"%s\",\"mode\":\"%s\",\"horizon\":%zu,\"sketch_elements\":%zu,\"labels\":%zu,\"actions\":%d,"
        "\"alias_every\":%zu,\"seed\":%llu,\"snapshots\":%s,\"learned\":%s,\"episodes\":%llu,\"steps\":%llu,"
        "\"simulator_steps\":%llu,\"cpu_seconds\":%.3f,\"strategy_cpu_seconds\":%s,\"wall_seconds\":%.3f,"
        "\"bare_step_loop_seconds\":%.7f,\"peak_rss_mb\":%.1f,\"agent_stats\":{%s}}\n",
        agent.c_str(), tracker_only ? "tracker-only" : "learn", demo.horizon(), spec.sketch.size(), plain ? 0 : labels,
        actions, alias_every, static_cast<unsigned long long>(seed), no_snapshots ? "false" : "true",
        learned ? "true" : "false", static_cast<unsigned long long>(episodes), static_cast<unsigned long long>(steps),
        static_cast<unsigned long long>(simulator_steps), cpu, strategy_timing.c_str(), wall_seconds, bare_seconds,
        peak_rss_megabytes(), counters.c_str());
    return learned ? 0 : 1;
  } catch (const plots::InputError& e) {
    std::cerr << "plots-scale: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "plots-scale: " << e.what() << "\n";
    return 3;
  }
}

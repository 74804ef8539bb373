// plots-microbench: what a step and a learning run cost, per registered
// domain and agent, and how the cost grows with the procedure's length and
// the number of actions (docs/benchmarks.md).
//
//   env_step/ENV            reset + replay of a matching plan: simulator
//                           throughput on the demonstrated trajectory
//   learn/ENV/AGENT         one whole learning run (the paper's budget of
//                           30000 episodes), seeds 1..10 in turn; step_ratio
//                           is its CPU time per counted step over a raw
//                           env_step's, measured just before it
//   chain_scaling/AGENT/H/k one learning run on a synthetic chain of H
//                           steps and k actions
//   sketch_tracker/H        PLOTS-Sketch's hypothesis tracker fed the expert
//                           plan of a sketched chain of about H actions (one
//                           extension and one suggestion per step): the
//                           tracker's own cost, without any environment
//   nosketch_table/H        the same for PLOTS-NoSketch's table of repeats
//   sketch_chain/AGENT/H    one learning run of sketch, nosketch or oracle on
//                           that chain (the runner's replay included)
//   neural/...              the policy-gradient baselines (neural.cpp)
//   arm/...                 the Box2D arm and the COBYLA agents (continuous.cpp)
//
// Counters: steps and episodes per run, and the rate of environment steps.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <iostream>
#include <string>

#include "plots/domains/synthetic_chain.h"
#include "plots/plots.h"
#include "sketch_chains.h"

namespace {

constexpr std::uint64_t kBudget = 30000;
constexpr std::uint64_t kSeedCycle = 10;

// A plan that reproduces the demo, found once (untimed) by BPS, so the step
// benchmark walks the demonstrated trajectory rather than falling off it.
std::vector<plots::Action> matching_plan(const plots::EnvironmentEntry& entry, const plots::Demonstration& demo) {
  plots::RunnerOptions options;
  options.record_curve = false;
  plots::EpisodeRunner runner(entry.make, demo, options);
  plots::PlanSearchAgent bps;
  const plots::LearnResult result = runner.learn(bps, "bps");
  if (!result.learned()) throw plots::Error("microbench: bps did not learn " + entry.name);
  return result.plan;
}

void register_environment_steps(const plots::Registry& registry) {
  for (const std::string& name : registry.environment_names()) {
    const plots::EnvironmentEntry& entry = registry.environment(name);
    benchmark::RegisterBenchmark(("env_step/" + name).c_str(), [&entry, name, &registry](benchmark::State& state) {
      const std::vector<plots::Action> plan = matching_plan(entry, registry.default_demo(name));
      auto environment = entry.make();
      // step_into() a reused buffer, as the runner steps: no allocation per
      // step for an environment that overrides apply_into().
      plots::Observation next;
      for (auto _ : state) {
        benchmark::DoNotOptimize(environment->reset());
        for (plots::Action action : plan) {
          environment->step_into(action, next);
          benchmark::DoNotOptimize(next.data());
        }
      }
      state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(plan.size()));
      state.counters["H"] = static_cast<double>(plan.size());
    });
  }
}

// CPU seconds of one raw environment step on the demonstrated trajectory:
// reset and the matching plan, stepped into one buffer as the runner steps,
// repeated for at least 20 ms of CPU time. The unit of the learning runs'
// step_ratio, measured in the same process just before them. The clock is
// read once per batch of at least kStepsPerClockRead steps: reading the
// thread CPU clock is a system call of about half a microsecond, which read
// once per reset would be most of a short plan's time (Piano's three steps)
// and would make every ratio over this unit look smaller than it is.
double raw_step_cpu_seconds(const plots::EnvironmentEntry& entry, const plots::Demonstration& demo) {
  constexpr std::uint64_t kStepsPerClockRead = 100000;
  const std::vector<plots::Action> plan = matching_plan(entry, demo);
  auto environment = entry.make();
  plots::Observation next;
  std::uint64_t steps = 0;
  const double begin = plots::bench::thread_cpu_seconds();
  double elapsed = 0;
  do {
    const std::uint64_t batch_end = steps + kStepsPerClockRead;
    while (steps < batch_end) {
      benchmark::DoNotOptimize(environment->reset());
      for (plots::Action action : plan) {
        environment->step_into(action, next);
        benchmark::DoNotOptimize(next.data());
      }
      steps += std::max<std::size_t>(plan.size(), 1);
    }
    elapsed = plots::bench::thread_cpu_seconds() - begin;
  } while (elapsed < 0.02);
  return elapsed / static_cast<double>(steps);
}

// Runs learn() once per iteration, cycling through seeds, and reports the
// mean episodes and steps per run and the step rate. With a raw step's CPU
// time it also reports the run's CPU time per counted step in raw steps
// (step_ratio): what the agent and the runner add per step the paper
// counts (below 1 where snapshots spare the simulator repeated steps).
void time_learning(benchmark::State& state, const plots::EnvironmentFactory& make, const plots::Demonstration& demo,
                   const plots::AgentEntry& agent_entry, double raw_step_seconds = 0) {
  std::uint64_t episodes = 0, steps = 0, runs = 0;
  double cpu_seconds = 0;
  for (auto _ : state) {
    const double begin = plots::bench::thread_cpu_seconds();
    plots::RunnerOptions options;
    options.seed = 1 + runs % kSeedCycle;
    options.max_episodes = kBudget;
    options.record_curve = false;
    plots::EpisodeRunner runner(make, demo, options);
    auto agent = agent_entry.make_default();
    const plots::LearnResult result = runner.learn(*agent, agent_entry.name);
    cpu_seconds += plots::bench::thread_cpu_seconds() - begin;
    episodes += result.episodes;
    steps += result.steps;
    ++runs;
  }
  if (raw_step_seconds > 0 && steps > 0) {
    const double per_step = cpu_seconds / static_cast<double>(steps);
    state.counters["raw_step_ns"] = benchmark::Counter(1e9 * raw_step_seconds);
    state.counters["cpu_per_step_ns"] = benchmark::Counter(1e9 * per_step);
    state.counters["step_ratio"] = benchmark::Counter(per_step / raw_step_seconds);
  }
  state.counters["episodes"] = benchmark::Counter(static_cast<double>(episodes) / static_cast<double>(runs));
  state.counters["steps"] = benchmark::Counter(static_cast<double>(steps) / static_cast<double>(runs));
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}

void register_learning(const plots::Registry& registry) {
  for (const std::string& environment : registry.environment_names()) {
    for (const std::string& agent : registry.agent_names()) {
      const plots::EnvironmentEntry& entry = registry.environment(environment);
      const plots::AgentEntry& agent_entry = registry.agent(agent);
      // Minutes per domain; neural.cpp times them on a chain.
      if (agent_entry.family == plots::AgentFamily::policy_gradient) continue;
      benchmark::RegisterBenchmark(("learn/" + environment + "/" + agent).c_str(),
                                   [&entry, &agent_entry, environment, &registry](benchmark::State& state) {
                                     const plots::Demonstration demo = registry.default_demo(environment);
                                     // An agent that cannot work on this demo (it needs a sketch
                                     // the demo lacks, by its registry entry) is skipped, saying why.
                                     if (auto unmet = agent_entry.needs.unmet(demo.structure, demo.source)) {
                                       state.SkipWithError(unmet->c_str());
                                       return;
                                     }
                                     time_learning(state, entry.make, demo, agent_entry,
                                                   raw_step_cpu_seconds(entry, demo));
                                   })
          ->Unit(benchmark::kMillisecond);
    }
  }
}

void register_chain_scaling(const plots::Registry& registry) {
  for (const std::string agent : {"bps", "rmax", "ucb"}) {
    const auto names = registry.agent_names();
    if (std::find(names.begin(), names.end(), agent) == names.end()) continue;
    const plots::AgentEntry& agent_entry = registry.agent(agent);
    benchmark::RegisterBenchmark(("chain_scaling/" + agent).c_str(),
                                 [&agent_entry](benchmark::State& state) {
                                   plots::ChainSpec spec;
                                   spec.horizon = static_cast<std::size_t>(state.range(0));
                                   spec.num_actions = static_cast<int>(state.range(1));
                                   const plots::Demonstration demo = plots::SyntheticChain(spec).record("chain");
                                   time_learning(state, [spec] { return std::make_unique<plots::SyntheticChain>(spec); },
                                                 demo, agent_entry);
                                 })
        ->ArgNames({"H", "k"})
        ->ArgsProduct({{30, 60, 120, 240, 480}, {5, 10, 20}})
        ->Unit(benchmark::kMillisecond);
  }
}

// The long sketched chains of bench/sketch_chains.h (8 labels, subtasks of
// 2 to 6 actions, k = 5).
constexpr std::int64_t kSketchHorizons[] = {1000, 10000, 100000};

void register_sketch_scaling(const plots::Registry& registry) {
  benchmark::RegisterBenchmark("sketch_tracker", [](benchmark::State& state) {
    const plots::ChainSpec spec = plots::bench::sketch_chain(static_cast<std::size_t>(state.range(0)));
    const std::vector<plots::Action> plan = plots::SyntheticChain(spec).expert_plan();
    std::size_t peak = 0;
    for (auto _ : state) {
      plots::SketchHypothesisTracker tracker(spec.sketch, plan.size());
      for (plots::Action action : plan) {
        benchmark::DoNotOptimize(tracker.best_suggestion({}));
        tracker.extend(action);
      }
      peak = tracker.stats().peak_live;
    }
    state.counters["H"] = static_cast<double>(plan.size());
    state.counters["peak_live"] = static_cast<double>(peak);
  })->ArgName("H")->Arg(kSketchHorizons[0])->Arg(kSketchHorizons[1])->Arg(kSketchHorizons[2])->Unit(benchmark::kMillisecond);

  benchmark::RegisterBenchmark("nosketch_table", [](benchmark::State& state) {
    const plots::ChainSpec spec = plots::bench::sketch_chain(static_cast<std::size_t>(state.range(0)));
    const std::vector<plots::Action> plan = plots::SyntheticChain(spec).expert_plan();
    std::size_t subtasks = 0;
    for (auto _ : state) {
      plots::RepeatedSubsequences table;
      for (plots::Action action : plan) {
        benchmark::DoNotOptimize(table.suggest({}));
        table.extend(action);
      }
      subtasks = table.size();
    }
    state.counters["H"] = static_cast<double>(plan.size());
    state.counters["subtasks"] = static_cast<double>(subtasks);
  })->ArgName("H")->Arg(kSketchHorizons[0])->Arg(kSketchHorizons[1])->Arg(kSketchHorizons[2])->Unit(benchmark::kMillisecond);

  for (const std::string agent : {"sketch", "nosketch", "oracle"}) {
    const plots::AgentEntry& agent_entry = registry.agent(agent);
    auto* family = benchmark::RegisterBenchmark(("sketch_chain/" + agent).c_str(), [&agent_entry](benchmark::State& state) {
      const plots::ChainSpec spec = plots::bench::sketch_chain(static_cast<std::size_t>(state.range(0)));
      const plots::Demonstration demo = plots::SyntheticChain(spec).record("chain-sketch");
      time_learning(state, [spec] { return std::make_unique<plots::SyntheticChain>(spec); }, demo, agent_entry);
    });
    family->ArgName("H")->Arg(kSketchHorizons[0])->Arg(kSketchHorizons[1])->Unit(benchmark::kMillisecond);
    // nosketch at H = 10^5 learns in about 10^5 episodes whose replay of the
    // matched prefix alone is 6 * 10^9 simulator steps: the runner's cost,
    // not the agent's, so it waits for the runner's snapshots.
    if (agent != "nosketch") family->Arg(kSketchHorizons[2]);
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const plots::Registry& registry = plots::Registry::builtin();
    register_environment_steps(registry);
    register_learning(registry);
    register_chain_scaling(registry);
    register_sketch_scaling(registry);
  } catch (const std::exception& e) {
    std::cerr << "plots-microbench: " << e.what() << "\n";
    return 3;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

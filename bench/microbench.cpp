// plots-microbench: what a step and a learning run cost, per registered
// domain and agent, and how the cost grows with the procedure's length and
// the number of actions (docs/benchmarks.md).
//
//   env_step/ENV            reset + replay of a matching plan: simulator
//                           throughput on the demonstrated trajectory
//   learn/ENV/AGENT         one whole learning run (the paper's budget of
//                           30000 episodes), seeds 1..10 in turn
//   chain_scaling/AGENT/H/k one learning run on a synthetic chain of H
//                           steps and k actions
//   neural/...              the policy-gradient baselines (neural.cpp)
//
// Counters: steps and episodes per run, and the rate of environment steps.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <iostream>
#include <string>

#include "plots/domains/synthetic_chain.h"
#include "plots/plots.h"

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
      for (auto _ : state) {
        benchmark::DoNotOptimize(environment->reset());
        for (plots::Action action : plan) benchmark::DoNotOptimize(environment->step(action));
      }
      state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(plan.size()));
      state.counters["H"] = static_cast<double>(plan.size());
    });
  }
}

// Runs learn() once per iteration, cycling through seeds, and reports the
// mean episodes and steps per run and the step rate.
void time_learning(benchmark::State& state, const plots::EnvironmentFactory& make, const plots::Demonstration& demo,
                   const plots::AgentEntry& agent_entry) {
  std::uint64_t episodes = 0, steps = 0, runs = 0;
  for (auto _ : state) {
    plots::RunnerOptions options;
    options.seed = 1 + runs % kSeedCycle;
    options.max_episodes = kBudget;
    options.record_curve = false;
    plots::EpisodeRunner runner(make, demo, options);
    auto agent = agent_entry.make({});
    const plots::LearnResult result = runner.learn(*agent, agent_entry.name);
    episodes += result.episodes;
    steps += result.steps;
    ++runs;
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
      if (agent_entry.policy_gradient) continue;  // hours per domain; neural.cpp times them on a chain
      benchmark::RegisterBenchmark(("learn/" + environment + "/" + agent).c_str(),
                                   [&entry, &agent_entry, environment, &registry](benchmark::State& state) {
                                     const plots::Demonstration demo = registry.default_demo(environment);
                                     // An agent that cannot work on this demo (it needs a sketch
                                     // the demo lacks) is skipped, saying why.
                                     try {
                                       time_learning(state, entry.make, demo, agent_entry);
                                     } catch (const plots::InputError& e) {
                                       state.SkipWithError(e.what());
                                     }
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

}  // namespace

int main(int argc, char** argv) {
  try {
    const plots::Registry& registry = plots::Registry::builtin();
    register_environment_steps(registry);
    register_learning(registry);
    register_chain_scaling(registry);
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

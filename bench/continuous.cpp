// plots-microbench's continuous family: what the Box2D arm costs, and so
// what replaying prefixes (the continuous runner has no snapshots: Box2D
// cannot copy a b2World) costs a learning run (docs/continuous.md).
//
//   arm/reset                   one reset(): a fresh b2World with its bodies
//                               and joints built
//   arm/step                    one action (10 physics steps) on the expert's
//                               path; the reset every 34 actions is untimed
//   arm/learn/AGENT             one learning run of the committed demo,
//                               seeds 1..10 once each; counters: episodes,
//                               steps, and prefix_steps = steps - episodes,
//                               the actions a snapshot at the end of each
//                               episode's prefix would not have simulated
#include <benchmark/benchmark.h>

#include <string>

#include "plots/continuous/continuous.h"

namespace {

void arm_reset(benchmark::State& state) {
  plots::ArmEnvironment arm;
  for (auto _ : state) benchmark::DoNotOptimize(arm.reset());
}
BENCHMARK(arm_reset)->Name("arm/reset");

void arm_step(benchmark::State& state) {
  plots::ArmEnvironment arm;
  const std::vector<plots::ContinuousAction> plan = plots::arm_stirring_expert_plan();
  std::size_t t = 0;
  arm.reset();
  for (auto _ : state) {
    if (t == plan.size()) {
      state.PauseTiming();
      arm.reset();
      t = 0;
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(arm.step(plan[t++]));
  }
}
BENCHMARK(arm_step)->Name("arm/step");

void arm_learn(benchmark::State& state, const std::string& agent_name) {
  const plots::Registry& registry = plots::builtin_with_continuous();
  const plots::ContinuousSection& section = plots::continuous_section(registry);
  const plots::ContinuousEnvironmentChoice environment = section.choose_environment("arm");
  const plots::ContinuousDemonstration demo = environment.demo();
  const plots::ContinuousAgentChoice agent = section.choose_agent(agent_name);
  std::uint64_t seed = 0;
  double episodes = 0;
  double steps = 0;
  double runs = 0;
  for (auto _ : state) {
    plots::RunnerOptions options;
    options.seed = seed++ % 10 + 1;
    options.max_episodes = 30000;
    plots::ContinuousEpisodeRunner runner(environment.make, demo, options);
    auto learner = agent.make();
    const plots::ContinuousLearnResult result = runner.learn(*learner, agent.name);
    episodes += static_cast<double>(result.episodes);
    steps += static_cast<double>(result.steps);
    ++runs;
  }
  state.counters["episodes"] = episodes / runs;
  state.counters["steps"] = steps / runs;
  state.counters["prefix_steps"] = (steps - episodes) / runs;
}
// Ten iterations: seeds 1..10 once each, so the counters are those seeds' means.
BENCHMARK_CAPTURE(arm_learn, cobyla_sketch, std::string("cobyla-sketch"))
    ->Name("arm/learn/cobyla-sketch")
    ->Iterations(10)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(arm_learn, cobyla, std::string("cobyla"))
    ->Name("arm/learn/cobyla")
    ->Iterations(10)
    ->Unit(benchmark::kMillisecond);

}  // namespace

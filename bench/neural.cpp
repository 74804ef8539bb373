// The policy-gradient baselines' speed (docs/baselines.md): environment
// steps per CPU second of whole learning runs on the 20-step, 5-action chain
// (the procedure Stable-Baselines3's PPO was timed on), and what a step costs
// inside: the acting policy's forward pass and the learner's update.
//
//   neural/learn/AGENT      one learning run (budget 30000 episodes), seeds
//                           1..10 in turn: pg and gail on the H = 20 chain,
//                           modular on a 20-step sketched chain
//   neural/decide           one decision: encode the input, the policy's
//                           batch-1 forward pass, sampling
//   neural/update/EPISODES  one update on a batch of EPISODES episodes of
//                           20 decisions (pg's generic settings)
#include <benchmark/benchmark.h>

#include <cstdint>
#include <memory>
#include <string>

#include "plots/baselines/policy_gradient.h"
#include "plots/domains/synthetic_chain.h"
#include "plots/episode_runner.h"
#include "plots/internal/neural/actor_critic.h"
#include "plots/registry.h"

namespace {

constexpr std::size_t kHorizon = 20;
constexpr int kActions = 5;
constexpr std::uint64_t kSeedCycle = 10;

plots::ChainSpec benchmark_chain(bool sketched) {
  plots::ChainSpec spec;
  spec.num_actions = kActions;
  spec.horizon = kHorizon;
  if (sketched) {
    // Five elements over two labels of 4 actions each: 20 steps.
    spec.sketch = {"b1", "b2", "b1", "b2", "b1"};
    spec.min_subtask_length = 4;
    spec.max_subtask_length = 4;
  }
  return spec;
}

void learn(benchmark::State& state, const std::string& agent_name) {
  const plots::ChainSpec spec = benchmark_chain(agent_name == "modular");
  const plots::Demonstration demo = plots::SyntheticChain(spec).record("chain");
  std::uint64_t episodes = 0, steps = 0, runs = 0, learned = 0;
  for (auto _ : state) {
    plots::RunnerOptions options;
    options.seed = 1 + runs % kSeedCycle;
    options.max_episodes = 30000;
    options.record_curve = false;
    plots::EpisodeRunner runner([spec] { return std::make_unique<plots::SyntheticChain>(spec); }, demo, options);
    auto agent = plots::Registry::builtin().agent(agent_name).make_default();
    const plots::LearnResult result = runner.learn(*agent, agent_name);
    episodes += result.episodes;
    steps += result.steps;
    learned += result.learned() ? 1 : 0;
    ++runs;
  }
  state.counters["episodes"] = benchmark::Counter(static_cast<double>(episodes) / static_cast<double>(runs));
  state.counters["learned"] = benchmark::Counter(static_cast<double>(learned) / static_cast<double>(runs));
  // Benchmark rates divide by CPU time: environment steps per CPU second.
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}

void BM_learn_pg(benchmark::State& state) { learn(state, "pg"); }
void BM_learn_gail(benchmark::State& state) { learn(state, "gail"); }
void BM_learn_modular(benchmark::State& state) { learn(state, "modular"); }
BENCHMARK(BM_learn_pg)->Name("neural/learn/pg")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_learn_gail)->Name("neural/learn/gail")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_learn_modular)->Name("neural/learn/modular")->Unit(benchmark::kMillisecond);

// pg's learner on the chain: its input is the position and the step.
plots::neural::ActorCriticSettings chain_settings() {
  const plots::PolicyGradientParameters parameters =
      plots::PolicyGradientParameters::for_environment(plots::PolicyReward::demonstration_match, "chain");
  return plots::actor_critic_settings(parameters, 1, kActions, parameters.step_input ? 2 : 1);
}

// Records `episodes` episodes of kHorizon decisions at positions 0..H-1.
void record_episodes(plots::neural::ActorCritic& learner, std::int64_t episodes, plots::Rng& rng) {
  for (std::int64_t e = 0; e < episodes; ++e) {
    for (std::int32_t t = 0; t < static_cast<std::int32_t>(kHorizon); ++t) {
      const std::int32_t input[] = {t, t};
      learner.decide(0, input, kActions, rng);
      learner.reward(1.0);
    }
    learner.end_episode();
  }
}

void BM_decide(benchmark::State& state) {
  plots::Rng rng = plots::make_rng(1, plots::kAgentStream);
  plots::neural::ActorCritic learner(chain_settings(), rng);
  record_episodes(learner, 1, rng);  // every slot exists
  learner.update(rng);
  std::int32_t t = 0;
  std::int64_t decisions = 0;
  for (auto _ : state) {
    const std::int32_t input[] = {t, t};
    benchmark::DoNotOptimize(learner.decide(0, input, kActions, rng));
    t = (t + 1) % static_cast<std::int32_t>(kHorizon);
    // Keep the recorded batch small without timing the update.
    if (++decisions % 4096 == 0) {
      state.PauseTiming();
      learner.end_episode();
      learner.update(rng);
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_decide)->Name("neural/decide");

void BM_update(benchmark::State& state) {
  plots::Rng rng = plots::make_rng(1, plots::kAgentStream);
  plots::neural::ActorCritic learner(chain_settings(), rng);
  for (auto _ : state) {
    state.PauseTiming();
    record_episodes(learner, state.range(0), rng);
    state.ResumeTiming();
    learner.update(rng);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0) * static_cast<std::int64_t>(kHorizon));
}
BENCHMARK(BM_update)->Name("neural/update")->Arg(8)->Arg(32)->Unit(benchmark::kMicrosecond);

}  // namespace

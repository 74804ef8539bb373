// Snapshots and repeated steps, and the runner's contract checks: starting
// an episode from a snapshot changes no count the paper's metric rests on,
// only the simulator's work; a broken environment is named, with where it
// broke.
#include <pthread.h>

#include <catch2/catch.hpp>

#include "plots/baselines/tabular.h"
#include "plots/domains/synthetic_chain.h"
#include "support/test_support.h"

using namespace plots;

namespace {

// Every step of every episode is proposed and observed, as before
// Agent::repeated_steps existed: the reference the shortcut must equal.
using EveryStepAgent = plots::testing::ForwardingAgent;

LearnResult learn(const EnvironmentFactory& make, const Demonstration& demo, std::unique_ptr<Agent> agent,
                  std::uint64_t seed, std::uint64_t budget, bool snapshots) {
  RunnerOptions options;
  options.seed = seed;
  options.max_episodes = budget;
  options.use_snapshots = snapshots;
  EpisodeRunner runner(make, demo, options);
  return runner.learn(*agent, "agent");
}

void check_same_run(const LearnResult& a, const LearnResult& b) {
  CHECK(outcome_id(a.outcome) == outcome_id(b.outcome));
  CHECK(a.episodes == b.episodes);
  CHECK(a.steps == b.steps);
  CHECK(a.plan == b.plan);
  CHECK(a.matched_per_episode == b.matched_per_episode);
  CHECK(a.backtracks == b.backtracks);
  CHECK(a.agent_stats == b.agent_stats);
}

}  // namespace

TEST_CASE("Snapshots and repeated steps change no count, for every registered environment and agent") {
  const Registry& registry = Registry::builtin();
  constexpr std::uint64_t kBudget = 1500;
  int pairs = 0;
  int pairs_with_less_work = 0;
  for (const std::string& environment : registry.environment_names_of_kind(Registry::kDiscrete)) {
    const EnvironmentEntry& entry = registry.environment(environment);
    const Demonstration demo = registry.default_demo(environment);
    for (const std::string& agent_name : registry.agent_names_of_kind(Registry::kDiscrete)) {
      const AgentEntry& agent = registry.agent(agent_name);
      if (agent.needs.unmet(demo.structure, demo.source)) continue;
      for (const std::uint64_t seed : {std::uint64_t{1}, std::uint64_t{2}}) {
        INFO(environment << " x " << agent_name << ", seed " << seed);
        const LearnResult every_step =
            learn(entry.make, demo, std::make_unique<EveryStepAgent>(agent.make_default()), seed, kBudget, false);
        const LearnResult replayed = learn(entry.make, demo, agent.make_default(), seed, kBudget, false);
        const LearnResult restored = learn(entry.make, demo, agent.make_default(), seed, kBudget, true);
        check_same_run(every_step, replayed);
        check_same_run(every_step, restored);
        // Without snapshots every counted step is simulated, and the
        // verification of a learned plan replays it on two fresh instances.
        const std::uint64_t verification = every_step.learned() ? 2 * every_step.plan.size() : 0;
        if (every_step.outcome != Outcome::no_plan_exists) {
          CHECK(every_step.simulator_steps == every_step.steps + verification);
        }
        CHECK(replayed.simulator_steps == every_step.simulator_steps);
        CHECK(restored.simulator_steps <= replayed.simulator_steps);
        ++pairs;
        if (restored.simulator_steps < replayed.simulator_steps) ++pairs_with_less_work;
      }
    }
  }
  CHECK(pairs > 50);
  // Every built-in domain offers snapshots and both agent families repeat
  // their matched prefix, so nearly every run simulates less.
  CHECK(pairs_with_less_work > pairs / 2);
}

TEST_CASE("With snapshots, BPS on a chain simulates one new step an episode (and the verification)") {
  ChainSpec spec;
  spec.horizon = 5000;
  const Demonstration demo = SyntheticChain(spec).record("chain");
  const EnvironmentFactory make = [spec] { return std::make_unique<SyntheticChain>(spec); };
  const LearnResult restored = learn(make, demo, std::make_unique<PlanSearchAgent>(), 3, 1000000, true);
  const LearnResult replayed = learn(make, demo, std::make_unique<PlanSearchAgent>(), 3, 1000000, false);
  REQUIRE(restored.learned());
  check_same_run(restored, replayed);
  // Each episode restores its matched prefix and simulates only what is
  // new: every failed try once (all episodes but the last end in one) and
  // every step of the plan once; the learned plan is then replayed on two
  // fresh instances.
  CHECK(restored.simulator_steps == (restored.episodes - 1) + spec.horizon + 2 * spec.horizon);
  CHECK(replayed.simulator_steps == replayed.steps + 2 * spec.horizon);
  // About k/2 + 1/2 tries a step, each replaying the prefix: k H^2 / 4 steps.
  CHECK(replayed.steps > 10 * restored.simulator_steps);
}

TEST_CASE("Every built-in domain's snapshot, restored on a fresh instance, continues exactly as the original") {
  const Registry& registry = Registry::builtin();
  for (const std::string& name : registry.environment_names_of_kind(Registry::kDiscrete)) {
    INFO(name);
    const EnvironmentEntry& entry = registry.environment(name);
    auto original = entry.make();
    REQUIRE(original->supports_snapshots());
    const std::size_t horizon = registry.default_demo(name).horizon();
    Rng rng = make_rng(7, 1);
    std::vector<Action> actions;
    for (std::size_t t = 0; t < 2 * horizon + 10; ++t) {
      actions.push_back(static_cast<Action>(uniform_index(rng, static_cast<std::size_t>(original->num_actions()))));
    }
    for (std::size_t cut : {std::size_t{0}, horizon / 2, horizon + 3}) {
      original->reset();
      for (std::size_t t = 0; t < cut; ++t) original->step(actions[t]);
      std::vector<std::int64_t> words = {-7};  // save_state() appends
      original->save_state(words);
      const std::string rendered_at_cut = original->render();

      auto fresh = entry.make();
      fresh->reset();
      fresh->step(actions.back());  // somewhere else first
      fresh->restore_state(words.data() + 1, words.size() - 1);
      CHECK(fresh->render() == rendered_at_cut);
      for (std::size_t t = cut; t < actions.size(); ++t) {
        INFO("cut " << cut << ", step " << t);
        REQUIRE(fresh->step(actions[t]) == original->step(actions[t]));
      }
      CHECK(fresh->render() == original->render());
    }
  }
}

namespace {

// A small chain-like environment whose flaws the tests choose: observation
// {position}, action 0 advances, any other leaves the trajectory ({-1}).
struct Flaws {
  bool reset_keeps_position = false;
  std::size_t long_observation_at = 0;  // 0 = never; else the step (1-based count of steps) that returns 2 values
  std::size_t throw_at = 0;             // 0 = never; else the step count at which apply() throws
  std::shared_ptr<bool> honest;         // null = always honest; else the trajectory exists only while *honest
};

class FlawedChain final : public Environment {
 public:
  explicit FlawedChain(Flaws flaws) : flaws_(std::move(flaws)) {}
  int num_actions() const override { return 3; }
  std::string action_name(Action action) const override { return "a" + std::to_string(action); }
  std::size_t observation_size() const override { return 1; }
  Observation reset() override {
    if (!flaws_.reset_keeps_position) position_ = 0;
    return {position_};
  }

 protected:
  Observation apply(Action action) override {
    ++steps_;
    if (flaws_.throw_at != 0 && steps_ == flaws_.throw_at) throw std::runtime_error("motor jammed");
    const bool honest = !flaws_.honest || *flaws_.honest;
    position_ = (action == 0 && position_ >= 0 && honest) ? position_ + 1 : -1;
    if (flaws_.long_observation_at != 0 && steps_ == flaws_.long_observation_at) return {position_, 0};
    return {position_};
  }

 private:
  Flaws flaws_;
  std::int32_t position_ = 0;
  std::size_t steps_ = 0;
};

Demonstration flawed_chain_demo(std::size_t horizon) {
  Demonstration demo;
  demo.environment = "flawed";
  demo.source = "<flawed chain demo>";
  for (std::size_t t = 0; t <= horizon; ++t) demo.observations.push_back({static_cast<std::int32_t>(t)});
  return demo;
}

// What learning with BPS throws, as EnvironmentFailure.
std::string environment_failure(const Flaws& flaws, const Demonstration& demo, bool snapshots,
                                LearnResult* partial = nullptr) {
  RunnerOptions options;
  options.use_snapshots = snapshots;
  EpisodeRunner runner([flaws] { return std::make_unique<FlawedChain>(flaws); }, demo, options);
  PlanSearchAgent bps;
  try {
    runner.learn(bps, "bps");
  } catch (const EnvironmentFailure& e) {
    if (partial) *partial = e.partial();
    return e.what();
  }
  return "(nothing thrown)";
}

}  // namespace

TEST_CASE("A reset() that leaves state behind is named, with the episode") {
  Flaws flaws;
  flaws.reset_keeps_position = true;
  // The constructor's probe is a fresh instance; the learning instance's
  // second reset returns where the first episode left it. (With snapshots
  // an episode that repeats a prefix restores instead of resetting, so a
  // broken reset() shows only once an episode starts from scratch.)
  const std::string message = environment_failure(flaws, flawed_chain_demo(12), /*snapshots=*/false);
  CHECK_THAT(message, Catch::Contains("episode 2") && Catch::Contains("reset() did not restore the initial state") &&
                          Catch::Contains("the demonstration starts with [0]"));
}

TEST_CASE("An observation of the wrong length is named at the step it comes") {
  Flaws flaws;
  flaws.long_observation_at = 3;
  const std::string message = environment_failure(flaws, flawed_chain_demo(6), true);
  CHECK_THAT(message, Catch::Contains("the observation has 2 values") &&
                          Catch::Contains("observation_size() is 1"));
}

TEST_CASE("An exception from apply() comes back with the episode, step, actions and the result so far") {
  Flaws flaws;
  flaws.throw_at = 5;
  LearnResult partial;
  const std::string message = environment_failure(flaws, flawed_chain_demo(6), true, &partial);
  CHECK_THAT(message, Catch::Contains("motor jammed") && Catch::Contains("step() threw") &&
                          Catch::Contains("episode ") && Catch::Contains("after the actions ["));
  CHECK(partial.outcome == Outcome::budget_exhausted);
  CHECK(partial.episodes >= 1);
  CHECK(partial.simulator_steps == 4);  // the four steps before the one that threw
  // The exception type maps to exit code 3 (environment contract).
  Flaws again = flaws;
  EpisodeRunner runner([again] { return std::make_unique<FlawedChain>(again); }, flawed_chain_demo(6));
  PlanSearchAgent bps;
  CHECK_THROWS_AS(runner.learn(bps, "bps"), EnvironmentContractError);
}

TEST_CASE("A 'no plan' verdict is confirmed by replaying its evidence") {
  SECTION("a real one stands, and its confirmation is counted as simulator work") {
    // No action ever reaches observation {1}: the demo is unreachable.
    Demonstration demo = flawed_chain_demo(2);
    demo.observations[1] = {5};
    EpisodeRunner runner([] { return std::make_unique<FlawedChain>(Flaws{}); }, demo);
    PlanSearchAgent bps;
    const LearnResult result = runner.learn(bps, "bps");
    CHECK(result.outcome == Outcome::no_plan_exists);
    CHECK(result.episodes == 3);  // each of the 3 actions fails at step 0
    CHECK(result.steps == 3);
    // The 3 episodes, then on each of two fresh instances each failed step
    // twice (it must fail again, the same way): 3 + 2 x 3 x 2.
    CHECK(result.simulator_steps == 15);
  }
  SECTION("one that a nondeterministic environment faked is a contract violation") {
    // The environment hides the trajectory until the agent has given up;
    // the confirmation, on a fresh instance, then finds a match.
    Flaws flaws;
    flaws.honest = std::make_shared<bool>(false);
    class GivesAwayTheTrick final : public Agent {
     public:
      explicit GivesAwayTheTrick(std::shared_ptr<bool> honest) : honest_(std::move(honest)) {}
      void start(const Task& task) override { bps_.start(task); }
      bool begin_episode() override {
        const bool more = bps_.begin_episode();
        if (!more) *honest_ = true;
        return more;
      }
      Action propose(std::size_t step, const Observation& o, Rng& rng) override { return bps_.propose(step, o, rng); }
      void observe(std::size_t step, Action a, const Observation& next, bool matched) override {
        bps_.observe(step, a, next, matched);
      }

     private:
      PlanSearchAgent bps_;
      std::shared_ptr<bool> honest_;
    };
    // The constructor checks the reset observation only, which is honest.
    EpisodeRunner runner([flaws] { return std::make_unique<FlawedChain>(flaws); }, flawed_chain_demo(3));
    GivesAwayTheTrick agent(flaws.honest);
    try {
      runner.learn(agent, "tricked");
      FAIL("the faked verdict was reported");
    } catch (const EnvironmentContractError& e) {
      CHECK_THAT(e.what(), Catch::Contains("no plan reproduces this demonstration") &&
                               Catch::Contains("does not hold up") && Catch::Contains("now matches"));
    }
  }
}

TEST_CASE("The runner refuses a sketch longer than the procedure, as the file loader does") {
  ChainSpec spec;
  spec.horizon = 3;
  Demonstration demo = SyntheticChain(spec).record("chain");
  demo.source = "long-sketch.json";
  demo.structure.sketch = std::vector<std::string>{"a", "b", "c", "d"};
  std::string from_memory;
  try {
    EpisodeRunner runner([spec] { return std::make_unique<SyntheticChain>(spec); }, demo);
  } catch (const InputError& e) {
    from_memory = e.what();
  }
  std::string from_file;
  try {
    parse_demonstration(demonstration_to_json(demo), "long-sketch.json");
  } catch (const InputError& e) {
    from_file = e.what();
  }
  CHECK_THAT(from_memory, Catch::Contains("long-sketch.json") && Catch::Contains("sketch"));
  CHECK(from_memory == from_file);
}

namespace {

struct DeepRun {
  std::size_t horizon = 0;
  bool learned = false;
};

void* learn_deep_chain(void* argument) {
  auto* run = static_cast<DeepRun*>(argument);
  ChainSpec spec;
  spec.num_actions = 2;  // the fewest a chain takes
  spec.horizon = run->horizon;
  const Demonstration demo = SyntheticChain(spec).record("chain");
  RunnerOptions options;
  options.record_curve = false;
  EpisodeRunner runner([spec] { return std::make_unique<SyntheticChain>(spec); }, demo, options);
  // Refining RMax+ values the root before every episode, a search down the
  // whole known plan.
  TabularAgent agent(TabularRule::rmax, StateKey::observation, KeyRefinement::on_contradiction);
  run->learned = runner.learn(agent, "rmax-history").learned();
  return nullptr;
}

}  // namespace

TEST_CASE("RMax+'s value search does not recurse once per step of the plan") {
  // On a thread with a 128 KiB stack a search recursing once per step
  // (some 100 bytes a level) overflows well before 4,000 steps.
  DeepRun run;
  run.horizon = 4000;
  pthread_attr_t attributes;
  pthread_attr_init(&attributes);
  REQUIRE(pthread_attr_setstacksize(&attributes, 128 * 1024) == 0);
  pthread_t thread;
  REQUIRE(pthread_create(&thread, &attributes, learn_deep_chain, &run) == 0);
  pthread_join(thread, nullptr);
  pthread_attr_destroy(&attributes);
  CHECK(run.learned);
}

TEST_CASE("A run past its memory limit stops with outcome 'memory_limit'") {
  ChainSpec spec;
  spec.horizon = 100000;
  const Demonstration demo = SyntheticChain(spec).record("chain");
  RunnerOptions options;
  options.max_memory_bytes = 1;  // any process is above it; the first check (after 50 ms) stops the run
  options.use_snapshots = false;  // so that the run lasts that long
  EpisodeRunner runner([spec] { return std::make_unique<SyntheticChain>(spec); }, demo, options);
  PlanSearchAgent bps;
  const LearnResult result = runner.learn(bps, "bps");
  CHECK(result.outcome == Outcome::memory_limit);
  CHECK(outcome_id(result.outcome) == "memory_limit");
  CHECK(!result.learned());
}

// The registered structure-exploiting agents inside the plan search:
// completeness on randomised synthetic procedures (Markov and aliased, with
// wrong sketches and wrong alignments), their expected speed where theory
// gives it, the Gem equivalence of the paper's Table 1, and refusals.
#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "plots/domains/synthetic_chain.h"
#include "support/test_support.h"

using namespace plots;
using plots::testing::learn_with;

namespace {

const std::vector<std::string> kAgents = {"bps", "sketch", "nosketch", "oracle", "auto", "sketch-paper"};

EnvironmentFactory chain_factory(const ChainSpec& spec) {
  return [spec] { return std::make_unique<SyntheticChain>(spec); };
}

// A random sketched procedure: 2-6 actions, 3-10 sketch elements over 2-4
// labels, subtasks of 1-5 actions; aliased (a decoy that dooms the run a
// few steps later) when `aliased`.
ChainSpec random_procedure(std::uint64_t seed, bool aliased) {
  Rng rng = make_rng(seed, 0x70726f63);
  ChainSpec spec;
  spec.seed = seed;
  spec.num_actions = 2 + static_cast<int>(uniform_index(rng, 5));
  const std::size_t labels = 2 + uniform_index(rng, 3);
  const std::size_t elements = 3 + uniform_index(rng, 8);
  for (std::size_t k = 0; k < elements; ++k) spec.sketch.push_back("L" + std::to_string(uniform_index(rng, labels)));
  spec.min_subtask_length = 1;
  spec.max_subtask_length = 5;
  if (aliased) {
    spec.alias_every = 3 + uniform_index(rng, 5);
    spec.alias_depth = 2 + uniform_index(rng, 2);
  }
  return spec;
}

// Replays `plan` on a fresh environment and compares every observation with
// the demonstration, independently of the runner's own check.
bool replays(const ChainSpec& spec, const Demonstration& demo, const std::vector<Action>& plan) {
  SyntheticChain chain(spec);
  if (plan.size() != demo.horizon() || chain.reset() != demo.observations[0]) return false;
  for (std::size_t t = 0; t < plan.size(); ++t) {
    if (chain.step(plan[t]) != demo.observations[t + 1]) return false;
  }
  return true;
}

double mean_episodes(const EnvironmentFactory& factory, const Demonstration& demo, const std::string& agent,
                     int seeds) {
  double total = 0.0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const LearnResult result = learn_with(factory, demo, agent, static_cast<std::uint64_t>(seed));
    REQUIRE(result.learned());
    total += static_cast<double>(result.episodes);
  }
  return total / seeds;
}

}  // namespace

TEST_CASE("Every agent learns random sketched procedures, Markov and aliased, and its plan replays") {
  long long backtracks = 0;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    for (bool aliased : {false, true}) {
      const ChainSpec spec = random_procedure(seed, aliased);
      const Demonstration demo = SyntheticChain(spec).record("chain-sketch");
      const std::size_t horizon = demo.horizon();
      for (const std::string& agent : kAgents) {
        INFO("seed " << seed << (aliased ? " aliased" : " Markov") << ", agent " << agent << ", H = " << horizon);
        const LearnResult result = learn_with(chain_factory(spec), demo, agent, seed);
        REQUIRE(result.learned());
        CHECK(replays(spec, demo, result.plan));
        // The search never retries a failed action after the same prefix,
        // so on a Markov chain (no backtracking) no strategy can need more
        // than (k-1) failures per step.
        if (!aliased) CHECK(result.episodes <= 1 + horizon * static_cast<std::size_t>(spec.num_actions - 1));
        backtracks += result.backtracks;
      }
    }
  }
  CHECK(backtracks > 0);  // the aliased procedures did force backtracking
}

TEST_CASE("NoSketch and auto learn procedures without a sketch, sketch and oracle refuse them") {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    ChainSpec spec;
    spec.seed = seed;
    spec.horizon = 40;
    spec.alias_every = seed % 2 == 0 ? 6 : 0;
    const Demonstration demo = SyntheticChain(spec).record("chain");
    for (const char* agent : {"nosketch", "auto"}) {
      INFO("agent " << agent << ", seed " << seed);
      const LearnResult result = learn_with(chain_factory(spec), demo, agent, seed);
      REQUIRE(result.learned());
      CHECK(replays(spec, demo, result.plan));
      // No backtracking on the Markov ones, so at most k - 1 failures a step.
      const std::size_t most = 1 + spec.horizon * static_cast<std::size_t>(spec.num_actions - 1);
      if (spec.alias_every == 0) CHECK(result.episodes <= most);
    }
    CHECK_THROWS_AS(learn_with(chain_factory(spec), demo, "sketch", seed), InputError);
    CHECK_THROWS_AS(learn_with(chain_factory(spec), demo, "oracle", seed), InputError);
  }
}

TEST_CASE("The sketch agent given a wrong sketch still learns, more slowly than with the right one") {
  // The demo claims a sketch unrelated to how the procedure was generated.
  // Hypotheses built on it are wrong, but they only reorder the actions the
  // search tries, so it still learns; the right sketch saves episodes the
  // wrong one cannot.
  double right = 0.0;
  double wrong = 0.0;
  const int procedures = 12;
  for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(procedures); ++seed) {
    for (bool aliased : {false, true}) {
      const ChainSpec spec = random_procedure(seed + 100, aliased);
      Demonstration demo = SyntheticChain(spec).record("chain-sketch");
      const LearnResult with_right = learn_with(chain_factory(spec), demo, "sketch", seed);
      REQUIRE(with_right.learned());
      Rng rng = make_rng(seed, 0x77726f6e67);
      std::vector<std::string> sketch;
      const std::size_t elements = 2 + uniform_index(rng, std::min<std::size_t>(demo.horizon() - 1, 9));
      for (std::size_t k = 0; k < elements; ++k) sketch.push_back("W" + std::to_string(uniform_index(rng, 3)));
      demo.structure.sketch = sketch;
      demo.structure.alignment.reset();
      const LearnResult with_wrong = learn_with(chain_factory(spec), demo, "sketch", seed);
      REQUIRE(with_wrong.learned());
      CHECK(replays(spec, demo, with_wrong.plan));
      right += static_cast<double>(with_right.episodes);
      wrong += static_cast<double>(with_wrong.episodes);
    }
  }
  CHECK(wrong > right);
}

TEST_CASE("The oracle given a wrong alignment still learns") {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    for (bool aliased : {false, true}) {
      const ChainSpec spec = random_procedure(seed + 200, aliased);
      Demonstration demo = SyntheticChain(spec).record("chain-sketch");
      // A valid but wrong alignment: every element after the first starts
      // at a random position, kept strictly increasing and below H.
      std::vector<std::size_t> alignment(demo.structure.sketch->size());
      Rng rng = make_rng(seed, 0x616c69676e);
      const std::size_t horizon = demo.horizon();
      for (std::size_t k = 1; k < alignment.size(); ++k) {
        const std::size_t lowest = alignment[k - 1] + 1;
        const std::size_t highest = horizon - (alignment.size() - k);
        alignment[k] = lowest + uniform_index(rng, highest - lowest + 1);
      }
      const bool differs = alignment != *demo.structure.alignment;
      demo.structure.alignment = alignment;
      demo.structure.validate(horizon, "wrong alignment");
      const LearnResult result = learn_with(chain_factory(spec), demo, "oracle", seed);
      INFO("seed " << seed << ", alignment differs from the truth: " << differs);
      REQUIRE(result.learned());
      CHECK(replays(spec, demo, result.plan));
    }
  }
}

TEST_CASE("The auto agent told a wrong sketch and a lying alignment learns at BPS's cost plus a bounded margin") {
  // Both the sketch and the alignment are wrong, so the assignment,
  // optimistic and alignment sources mostly suggest wrong actions. auto
  // follows a source only while its posterior hit rate (Beta(1, 1) prior)
  // beats a uniform guess among the m untried actions; a source that never
  // hits is judged wrong at every resolved step where it suggests (followed
  // or not), and after m - 2 <= k - 2 misses its rate 1/(2 + misses) is no
  // better than 1/m. Following a wrong action first costs one episode at
  // most, so each lying source costs at most about k - 1 episodes over BPS
  // (a source right by chance at rate q < 1/m is followed longer, but each
  // following then costs only 1 - qm); three lying sources, 3(k - 1). The
  // means are over 4 seeds of 24 procedures, whose BPS standard error is
  // about 1.5 episodes, well inside the margin.
  double with_lies = 0.0;
  double bps = 0.0;
  double margin = 0.0;
  int runs = 0;
  for (std::uint64_t procedure = 1; procedure <= 12; ++procedure) {
    for (bool aliased : {false, true}) {
      const ChainSpec spec = random_procedure(procedure + 300, aliased);
      Demonstration demo = SyntheticChain(spec).record("chain-sketch");
      const std::size_t horizon = demo.horizon();
      Rng rng = make_rng(procedure, 0x6c696573);
      std::vector<std::string> sketch;
      const std::size_t elements = 2 + uniform_index(rng, std::min<std::size_t>(horizon - 1, 9));
      for (std::size_t k = 0; k < elements; ++k) sketch.push_back("W" + std::to_string(uniform_index(rng, 3)));
      std::vector<std::size_t> alignment(elements);
      for (std::size_t k = 1; k < elements; ++k) {
        const std::size_t lowest = alignment[k - 1] + 1;
        const std::size_t highest = horizon - (elements - k);
        alignment[k] = lowest + uniform_index(rng, highest - lowest + 1);
      }
      demo.structure.sketch = sketch;
      demo.structure.alignment = alignment;
      demo.structure.validate(horizon, "lying structure");
      for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        const LearnResult lied_to = learn_with(chain_factory(spec), demo, "auto", seed);
        INFO("procedure " << procedure << (aliased ? " aliased" : " Markov") << ", seed " << seed);
        REQUIRE(lied_to.learned());
        CHECK(replays(spec, demo, lied_to.plan));
        with_lies += static_cast<double>(lied_to.episodes);
        bps += static_cast<double>(learn_with(chain_factory(spec), demo, "bps", seed).episodes);
        margin += 3.0 * (spec.num_actions - 1);
        ++runs;
      }
    }
  }
  INFO("auto with lies " << with_lies / runs << ", bps " << bps / runs << ", margin " << margin / runs);
  CHECK(with_lies / runs <= bps / runs + margin / runs);
}

TEST_CASE("The oracle pays BPS's price only on the first instance of each subtask") {
  // On a Markov chain built from a sketch, a later instance of a label
  // repeats the first one's actions exactly, so with the true alignment the
  // oracle's suggestions there never fail. The U steps of first instances
  // cost BPS's (k-1)/2 failed episodes each on average (variance
  // (k^2-1)/12), so the mean is 1 + U(k-1)/2. For chain-sketch's demo,
  // k = 5; over 300 seeds the standard error is sqrt(2U/300), under 0.3 for
  // U <= 12, and the 5% tolerance is several standard errors wide.
  const Registry& registry = Registry::builtin();
  const Demonstration demo = registry.default_demo("chain-sketch");
  const std::vector<std::string>& sketch = *demo.structure.sketch;
  const std::vector<std::size_t>& alignment = *demo.structure.alignment;
  std::size_t first_instance_steps = 0;
  for (std::size_t k = 0; k < sketch.size(); ++k) {
    if (std::find(sketch.begin(), sketch.begin() + static_cast<std::ptrdiff_t>(k), sketch[k]) !=
        sketch.begin() + static_cast<std::ptrdiff_t>(k)) {
      continue;
    }
    const std::size_t end = k + 1 < sketch.size() ? alignment[k + 1] : demo.horizon();
    first_instance_steps += end - alignment[k];
  }
  const double expected = 1.0 + static_cast<double>(first_instance_steps) * (5 - 1) / 2.0;
  const double mean = mean_episodes(registry.environment("chain-sketch").make, demo, "oracle", 300);
  INFO("U = " << first_instance_steps << ", expected " << expected << ", measured " << mean);
  CHECK(std::abs(mean - expected) <= 0.05 * expected);
}

TEST_CASE("On a procedure with repeated subtasks the sketch agent gets most of the oracle's saving") {
  // BPS needs 1 + H(k-1)/2 episodes on average; the oracle, told the
  // alignment, 1 + U(k-1)/2 (previous test). PLOTS-Sketch must infer the
  // alignment; it should still close more than half the gap. Per-run
  // standard deviations are at most sqrt(H(k^2-1)/12) ~ 9 for chain-sketch,
  // so 100 seeds give standard errors under 1, far below the gap (> 20
  // episodes).
  const Registry& registry = Registry::builtin();
  const Demonstration demo = registry.default_demo("chain-sketch");
  const EnvironmentFactory factory = registry.environment("chain-sketch").make;
  const double bps = mean_episodes(factory, demo, "bps", 100);
  const double oracle = mean_episodes(factory, demo, "oracle", 100);
  const double sketch = mean_episodes(factory, demo, "sketch", 100);
  const double nosketch = mean_episodes(factory, demo, "nosketch", 100);
  INFO("bps " << bps << ", oracle " << oracle << ", sketch " << sketch << ", nosketch " << nosketch);
  CHECK(oracle < bps - 20.0);
  CHECK(sketch < (bps + oracle) / 2.0);
  // NoSketch sees repeats too, without knowing where subtasks lie.
  CHECK(nosketch < bps - 5.0);
}

TEST_CASE("On Gem, which has no repeated subtask, every agent's mean lies within 10%") {
  // Gem's sketch has no repeated label, so sketch and oracle never suggest
  // and behave as BPS; NoSketch finds only short repeats. BPS's per-run
  // standard deviation there is sqrt(H(k^2-1)/12) = sqrt(21 * 2) = 6.5, so
  // with 400 seeds a mean's standard error is 0.32 and a difference of two
  // means' at most 0.46, while 10% of the ~43-episode mean is 4.3: a true
  // difference under ~6% (NoSketch's, measured over 100 seeds) passes with
  // about 4 standard errors to spare, and a real 10% gap would not.
  std::vector<double> means;
  for (const std::string& agent : kAgents) {
    double total = 0.0;
    const int seeds = 400;
    for (int seed = 1; seed <= seeds; ++seed) {
      const LearnResult result = plots::testing::learn_registered("gem", agent, static_cast<std::uint64_t>(seed));
      REQUIRE(result.learned());
      total += static_cast<double>(result.episodes);
    }
    means.push_back(total / seeds);
  }
  const double lowest = *std::min_element(means.begin(), means.end());
  const double highest = *std::max_element(means.begin(), means.end());
  INFO("bps " << means[0] << ", sketch " << means[1] << ", nosketch " << means[2] << ", oracle " << means[3]
              << ", auto " << means[4] << ", sketch-paper " << means[5]);
  CHECK(highest <= 1.10 * lowest);
}

TEST_CASE("plots-run --agent sketch on a demo without a sketch exits 2 naming the demo") {
  const auto result = plots::testing::run_command(std::string(PLOTS_RUN_PATH) + " --env chain --agent sketch");
  CHECK(result.exit_code == 2);
  CHECK(result.output.find("chain.json") != std::string::npos);
  CHECK(result.output.find("sketch") != std::string::npos);
  const auto oracle = plots::testing::run_command(std::string(PLOTS_RUN_PATH) + " --env chain --agent oracle");
  CHECK(oracle.exit_code == 2);
  const auto learned =
      plots::testing::run_command(std::string(PLOTS_RUN_PATH) + " --env chain-sketch --agent sketch --hypotheses 2");
  CHECK(learned.exit_code == 0);
}

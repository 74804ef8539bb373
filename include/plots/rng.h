// Randomness in plots flows only through an explicit, seeded generator that
// is handed in; there is no global RNG. The helpers below are written out
// rather than taken from <random>'s distributions, whose output is
// implementation-defined, so a seed gives the same result with any standard
// library.
#pragma once

#include <cstddef>
#include <cstdint>
#include <random>

#include "plots/export.h"

namespace plots {

using Rng = std::mt19937_64;

// Independent streams for independent purposes: the generator for stream
// `stream` with seed `seed`. Without this, an environment that draws its
// layout from seed 1 and an agent seeded with 1 would make the same draws,
// and the agent would "guess" the answer. std::seed_seq's mixing is fixed by
// the standard, so this is portable.
inline Rng make_rng(std::uint64_t seed, std::uint64_t stream) {
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                         static_cast<std::uint32_t>(stream), static_cast<std::uint32_t>(stream >> 32)};
  return Rng(sequence);
}

// Stream tags used by the library itself.
inline constexpr std::uint64_t kAgentStream = 0x6167656e74ull;        // "agent"
inline constexpr std::uint64_t kEnvironmentStream = 0x656e76ull;      // "env"

// A generator whose state is a counter: SplitMix64 (Steele, Lea and Flood,
// "Fast splittable pseudorandom number generators", OOPSLA 2014), the draw
// at position i being a fixed mix of key + (i + 1) * gamma. Skipping n draws
// is one addition, where std::mt19937_64 must run its recurrence n times
// (discard() is O(n)). An agent that owes the stream draws it did not make
// (RMax+/UCB+ on steps the runner repeats for it) keeps its choices a pure
// function of the seed at O(1) a skip. Satisfies UniformRandomBitGenerator.
class PLOTS_API CounterRng {
 public:
  using result_type = std::uint64_t;
  CounterRng() = default;
  explicit CounterRng(std::uint64_t key) : state_(key) {}
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type{0}; }
  result_type operator()() {
    state_ += kGamma;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  void discard(std::uint64_t draws) { state_ += draws * kGamma; }  // wraps modulo 2^64, as the draws would

 private:
  static constexpr std::uint64_t kGamma = 0x9e3779b97f4a7c15ull;
  std::uint64_t state_ = 0;
};

// Uniform integer in [0, n), n > 0, by rejection (no modulo bias), from Rng
// or CounterRng (any generator of 64 random bits a call).
template <class Generator>
std::size_t uniform_index(Generator& rng, std::size_t n) {
  static_assert(Generator::min() == 0 && Generator::max() == ~std::uint64_t{0}, "needs 64 random bits a call");
  const std::uint64_t range = static_cast<std::uint64_t>(n);
  // A power of two (1 included) divides 2^64, so nothing is rejected and the
  // remainder is a mask: the same draws and results as below without its
  // three 64-bit divisions, which dominate a choice among few actions.
  if ((range & (range - 1)) == 0) return static_cast<std::size_t>(rng() & (range - 1));
  // The largest accepted draw is at least max - (range - 1), so a draw up to
  // that is accepted without the division that computes the limit exactly
  // (all but about range / 2^64 of the draws): the same results, one
  // division a draw instead of two.
  std::uint64_t draw = rng();
  if (draw > Generator::max() - (range - 1)) {
    const std::uint64_t limit = Generator::max() - (Generator::max() % range + 1) % range;
    while (draw > limit) draw = rng();
  }
  return static_cast<std::size_t>(draw % range);
}

// Uniform real in [0, 1) with 53 random bits.
inline double uniform_unit(Rng& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}

}  // namespace plots

// Randomness in plots flows only through an explicit, seeded generator that
// is handed in; there is no global RNG. The helpers below are written out
// rather than taken from <random>'s distributions, whose output is
// implementation-defined, so a seed gives the same result with any standard
// library.
#pragma once

#include <cstddef>
#include <cstdint>
#include <random>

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

// Uniform integer in [0, n), n > 0, by rejection (no modulo bias).
inline std::size_t uniform_index(Rng& rng, std::size_t n) {
  const std::uint64_t range = static_cast<std::uint64_t>(n);
  const std::uint64_t limit = Rng::max() - (Rng::max() % range + 1) % range;
  std::uint64_t draw = rng();
  while (draw > limit) draw = rng();
  return static_cast<std::size_t>(draw % range);
}

// Uniform real in [0, 1) with 53 random bits.
inline double uniform_unit(Rng& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}

}  // namespace plots

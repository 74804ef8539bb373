// Private to the agents (src/core/agents/): the one hash step the hypothesis
// tables use to key action sequences and hypotheses. Keys only pick a bucket;
// every lookup compares the contents exactly, so a collision costs time, not
// correctness.
#pragma once

#include <cstdint>

namespace plots::detail {

// Folds `value` into the running `hash` (a splitmix64 finaliser over the
// running hash: cheap and well spread).
inline std::uint64_t mix_hash(std::uint64_t hash, std::uint64_t value) {
  std::uint64_t z = hash ^ (value + 0x9e3779b97f4a7c15ull + (hash << 6) + (hash >> 2));
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace plots::detail

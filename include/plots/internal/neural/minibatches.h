// Internal (docs/developer-guide.md, "Public and internal"): machinery of the
// library, not exported and not a stable API. plots/internal/ is installed
// because public classes hold some of it as members.
// How the neural learners cut a batch into minibatches: a fresh random
// order every pass, drawn from the run's generator, and minibatches of
// nearly equal size.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "plots/rng.h"

namespace plots::neural {

// `order` becomes a uniformly random permutation of 0 .. n-1 (Fisher-Yates
// with the library's portable uniform_index).
inline void shuffle_indices(std::vector<std::size_t>& order, std::size_t n, Rng& rng) {
  order.resize(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  for (std::size_t i = n; i > 1; --i) std::swap(order[i - 1], order[uniform_index(rng, i)]);
}

// Minibatches for `samples` samples of at most `minibatch_size` each (0: the
// whole batch at once). Minibatch m of M covers [m n / M, (m + 1) n / M).
inline std::size_t minibatch_count(std::size_t samples, std::size_t minibatch_size) {
  if (samples == 0) return 0;
  if (minibatch_size == 0) return 1;
  return (samples + minibatch_size - 1) / minibatch_size;
}

}  // namespace plots::neural

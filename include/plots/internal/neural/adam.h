// Internal (docs/developer-guide.md, "Public and internal"): machinery of the
// library, not exported and not a stable API. plots/internal/ is installed
// because public classes hold some of it as members.
// Adam (Kingma and Ba, 2015), the optimiser of every neural learner in
// plots, with the global gradient-norm clipping PPO implementations apply
// before it. One Adam keeps the moment estimates of one network's parameter
// blocks; the estimates follow the blocks when an input layer grows (new
// columns start with zero moments, as a parameter that never had a gradient
// would).
#pragma once

#include <cstddef>
#include <vector>

#include "plots/internal/neural/mlp.h"

namespace plots::neural {

struct AdamSettings {
  double learning_rate = 3e-4;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
  // Gradients whose global L2 norm exceeds this are scaled down to it before
  // the step; 0 turns clipping off.
  double max_gradient_norm = 0.0;
};

template <typename Scalar>
class Adam {
 public:
  explicit Adam(AdamSettings settings = {}) : settings_(settings) {}

  const AdamSettings& settings() const { return settings_; }

  // One step on the used columns of `blocks` from their accumulated
  // gradients (which it leaves as they are). Always the same blocks, in the
  // same order, for the life of this Adam.
  void step(std::vector<ParameterBlock<Scalar>>& blocks);

  long long steps() const { return steps_; }

 private:
  struct Moments {
    MatrixX<Scalar> first;
    MatrixX<Scalar> second;
  };
  AdamSettings settings_;
  std::vector<Moments> moments_;
  long long steps_ = 0;
};

extern template class Adam<float>;
extern template class Adam<double>;

}  // namespace plots::neural

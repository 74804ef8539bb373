// Internal (docs/developer-guide.md, "Public and internal"): machinery of the
// library, not exported and not a stable API. plots/internal/ is installed
// because public classes hold some of it as members.
// The small multilayer perceptron every neural learner in plots is built
// from (policies, critics, GAIL's discriminator), with its gradient written
// out by hand. Its input is one-hot (one_hot.h): each sample names, per
// feature, its active slot or kNoSlot, and the first layer adds up the
// columns of the active slots. That is the product of the weights with the
// one-hot vector, at the cost of a few column additions instead of a
// product with a mostly zero vector. Tanh hidden layers follow, and a
// linear output layer.
//
// Two ways to run it. forward() evaluates one input into buffers allocated
// at construction: the per-step pass of an acting policy, which allocates
// nothing. forward_batch() / backward_batch() evaluate a minibatch with
// matrix products and accumulate the gradient of a loss given its gradient
// with respect to the outputs; the tests check that gradient against finite
// differences. The input layer grows as the encoder hands out slots
// (ensure_slots); the other layers have a fixed shape.
//
// The scalar type is a template parameter so that the learners run in float
// (twice the SIMD lanes of double) while the gradient checks run in double,
// where finite differences are accurate; it is instantiated for both.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "plots/internal/neural/one_hot.h"
#include "plots/rng.h"

namespace plots::neural {

template <typename Scalar>
using MatrixX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
template <typename Scalar>
using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

// The scalar type the learners run in.
using Real = float;

// A weight matrix or bias vector with its gradient. Only the leading
// `used_columns` columns take part in training: for the input layer these
// are the slots handed out so far; for every other block, all columns.
template <typename Scalar>
struct ParameterBlock {
  MatrixX<Scalar> value;
  MatrixX<Scalar> gradient;
  Eigen::Index used_columns = 0;

  auto used_value() { return value.leftCols(used_columns); }
  auto used_gradient() { return gradient.leftCols(used_columns); }
};

// The shape of a network.
struct MlpShape {
  std::size_t features = 1;          // slots per input, one per categorical feature (kNoSlot: none)
  std::vector<int> hidden = {64};    // widths of the tanh layers, at least one
  int outputs = 1;
  // Scale of the output layer's initial weights relative to the hidden
  // layers': 0.01 starts a policy near uniform (as Stable-Baselines3 does),
  // 1 suits a critic or a discriminator.
  double output_gain = 1.0;
};

template <typename Scalar>
class Mlp {
 public:
  using Matrix = MatrixX<Scalar>;
  using Vector = VectorX<Scalar>;

  // Draws the initial weights of the fixed-shape layers from `rng`; the input
  // layer starts with no slots. Biases start at 0.
  Mlp(MlpShape shape, Rng& rng);

  const MlpShape& shape() const { return shape_; }
  std::size_t slots() const { return static_cast<std::size_t>(blocks_[0].used_columns); }

  // Makes input slots [0, slots) usable, drawing the weights of new ones from
  // `rng` so that the first layer's pre-activation has unit variance at the
  // start. Allocates only when the input layer outgrows its capacity (which
  // doubles).
  void ensure_slots(std::size_t slots, Rng& rng);

  // The outputs for one input: `slots` holds shape().features slots, each
  // kNoSlot or below this->slots(). The result lives in a buffer of this network,
  // valid until the next call; nothing is allocated.
  const Vector& forward(const Slot* slots);

  // What a minibatch pass keeps for the backward pass.
  struct BatchWorkspace {
    const Slot* slots = nullptr;       // features() slots per sample, sample after sample
    Eigen::Index samples = 0;
    std::vector<Matrix> activations;   // per hidden layer, width x samples (after tanh)
    Matrix outputs;                    // outputs x samples
  };

  // The outputs of `samples` inputs (one column each) into workspace.outputs.
  void forward_batch(const Slot* slots, Eigen::Index samples, BatchWorkspace& workspace) const;

  // Adds to the gradients the gradient of a loss whose gradient with respect
  // to workspace.outputs is `output_gradient` (same shape), for the batch
  // that forward_batch() last put in `workspace`.
  void backward_batch(const Matrix& output_gradient, BatchWorkspace& workspace);

  void zero_gradients();

  // Weights and biases, layer by layer: the input layer's weights are
  // blocks()[0], its biases blocks()[1], and so on. For optimisers and tests.
  std::vector<ParameterBlock<Scalar>>& blocks() { return blocks_; }
  const std::vector<ParameterBlock<Scalar>>& blocks() const { return blocks_; }

 private:
  MlpShape shape_;
  std::vector<ParameterBlock<Scalar>> blocks_;  // weight, bias per layer
  std::vector<Vector> step_activations_;        // forward()'s buffers
  Vector step_outputs_;
};

extern template class Mlp<float>;
extern template class Mlp<double>;

}  // namespace plots::neural

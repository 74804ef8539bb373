// The MLP's backward pass against finite differences, its two forward
// passes against each other, and the growth of its input layer.
#include <catch2/catch.hpp>

#include <vector>

#include "core/neural/gradient_check.h"
#include "plots/internal/neural/mlp.h"

using namespace plots;
using namespace plots::neural;

namespace {

// Samples of three categorical features over seven slots, sharing some
// slots across samples (so the input layer's scatter-add meets shared
// columns), with features at their reference value (kNoSlot), and a last
// sample that is the reference input itself.
const std::vector<Slot> kSlots = {0, 3, 5, /**/ 1, kNoSlot, 6, /**/ 0, 4, 5, /**/ 2, 3, kNoSlot, /**/ kNoSlot, kNoSlot, kNoSlot};
constexpr Eigen::Index kSamples = 5;

// A loss that is not linear in the outputs: sum_ij c_ij y_ij + y_ij^2 / 2,
// whose gradient with respect to y is c + y.
double loss_of(const MatrixX<double>& outputs, const MatrixX<double>& weights) {
  return (weights.array() * outputs.array()).sum() + 0.5 * outputs.squaredNorm();
}

}  // namespace

TEST_CASE("The MLP's backward pass is the gradient of the loss, for every weight and bias") {
  for (const std::vector<int>& hidden : {std::vector<int>{5}, std::vector<int>{5, 4}, std::vector<int>{3, 4, 2}}) {
    INFO("hidden layers: " << hidden.size());
    Rng rng = make_rng(3, 0);
    Mlp<double> mlp(MlpShape{3, hidden, 3, 0.5}, rng);
    mlp.ensure_slots(7, rng);
    MatrixX<double> loss_weights(3, kSamples);
    for (Eigen::Index i = 0; i < loss_weights.size(); ++i) loss_weights(i) = uniform_unit(rng) - 0.5;
    // Non-zero biases, so that their use in the forward pass matters too.
    for (std::size_t b = 1; b < mlp.blocks().size(); b += 2) {
      for (Eigen::Index r = 0; r < mlp.blocks()[b].value.rows(); ++r) mlp.blocks()[b].value(r, 0) = uniform_unit(rng) - 0.5;
    }

    Mlp<double>::BatchWorkspace workspace;
    mlp.zero_gradients();
    mlp.forward_batch(kSlots.data(), kSamples, workspace);
    const MatrixX<double> output_gradient = loss_weights + workspace.outputs;
    mlp.backward_batch(output_gradient, workspace);
    const auto analytic = testing::gradients_of(mlp);

    const auto loss = [&] {
      Mlp<double>::BatchWorkspace w;
      mlp.forward_batch(kSlots.data(), kSamples, w);
      return loss_of(w.outputs, loss_weights);
    };
    const int checked = testing::check_parameters(mlp, analytic, loss);
    CHECK(checked > 40);
  }
}

TEST_CASE("Gradients accumulate over backward passes until zeroed") {
  Rng rng = make_rng(4, 0);
  Mlp<double> mlp(MlpShape{3, {4}, 2, 1.0}, rng);
  mlp.ensure_slots(7, rng);
  Mlp<double>::BatchWorkspace workspace;
  mlp.zero_gradients();
  mlp.forward_batch(kSlots.data(), kSamples, workspace);
  const MatrixX<double> ones = MatrixX<double>::Ones(2, kSamples);
  mlp.backward_batch(ones, workspace);
  const auto once = testing::gradients_of(mlp);
  mlp.backward_batch(ones, workspace);
  const auto twice = testing::gradients_of(mlp);
  for (std::size_t b = 0; b < once.size(); ++b) CHECK(twice[b].isApprox(2 * once[b]));
  mlp.zero_gradients();
  for (auto& block : mlp.blocks()) CHECK(block.used_gradient().isZero());
  // Slots no sample uses get no gradient.
  mlp.ensure_slots(9, rng);
  mlp.forward_batch(kSlots.data(), kSamples, workspace);
  mlp.backward_batch(ones, workspace);
  CHECK(mlp.blocks()[0].gradient.col(7).isZero());
  CHECK(mlp.blocks()[0].gradient.col(8).isZero());
  CHECK(!mlp.blocks()[0].gradient.col(0).isZero());
}

TEST_CASE("The one-input forward pass equals the batch pass, in float and in double") {
  Rng rng_double = make_rng(5, 0);
  Rng rng_float = make_rng(5, 0);
  Mlp<double> exact(MlpShape{3, {6, 5}, 4, 1.0}, rng_double);
  Mlp<float> fast(MlpShape{3, {6, 5}, 4, 1.0}, rng_float);
  exact.ensure_slots(7, rng_double);
  fast.ensure_slots(7, rng_float);
  Mlp<double>::BatchWorkspace workspace;
  exact.forward_batch(kSlots.data(), kSamples, workspace);
  for (Eigen::Index i = 0; i < kSamples; ++i) {
    const VectorX<double> one = exact.forward(kSlots.data() + 3 * i);
    CHECK(one.isApprox(workspace.outputs.col(i), 1e-12));
    // The same seed draws the same weights in either precision (rounded to
    // float), so float agrees to float's precision.
    const VectorX<double> single = fast.forward(kSlots.data() + 3 * i).cast<double>();
    CHECK(single.isApprox(one, 1e-5));
  }
}

TEST_CASE("Growing the input layer keeps the weights it has and starts new slots at unit pre-activation variance") {
  Rng rng = make_rng(6, 0);
  const std::size_t features = 20;
  Mlp<double> mlp(MlpShape{features, {400}, 1, 1.0}, rng);
  mlp.ensure_slots(3, rng);
  const MatrixX<double> before = mlp.blocks()[0].used_value();
  mlp.ensure_slots(2000, rng);  // past the initial capacity: the storage moves
  CHECK(mlp.slots() == 2000);
  CHECK(mlp.blocks()[0].value.leftCols(3) == before);
  // Each column entry is uniform with variance 1 / features, so a sum of
  // `features` distinct columns has variance 1 per unit. Over 400 units the
  // sample variance of such a sum has standard error sqrt(2 / 400) = 0.071
  // (near-Gaussian sums); we allow 4 of them.
  VectorX<double> sum = VectorX<double>::Zero(400);
  for (std::size_t f = 0; f < features; ++f) sum += mlp.blocks()[0].value.col(static_cast<Eigen::Index>(100 + 37 * f));
  const double variance = sum.squaredNorm() / 400;
  CHECK(variance == Approx(1.0).margin(4 * 0.071));
}

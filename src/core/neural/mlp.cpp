#include "plots/internal/neural/mlp.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "plots/errors.h"

namespace plots::neural {

namespace {

// Uniform on [-bound, bound): variance bound^2 / 3.
template <typename Scalar>
Scalar uniform_weight(Rng& rng, double bound) {
  return static_cast<Scalar>((2.0 * uniform_unit(rng) - 1.0) * bound);
}

// Weights of variance gain^2 / fan_in (LeCun's initialisation, which keeps
// tanh units out of saturation at the start).
template <typename Scalar>
void initialise_weights(MatrixX<Scalar>& weights, double gain, Rng& rng) {
  const double bound = gain * std::sqrt(3.0 / static_cast<double>(weights.cols()));
  for (Eigen::Index c = 0; c < weights.cols(); ++c) {
    for (Eigen::Index r = 0; r < weights.rows(); ++r) weights(r, c) = uniform_weight<Scalar>(rng, bound);
  }
}

template <typename Scalar>
ParameterBlock<Scalar> make_block(Eigen::Index rows, Eigen::Index cols) {
  ParameterBlock<Scalar> block;
  block.value = MatrixX<Scalar>::Zero(rows, cols);
  block.gradient = MatrixX<Scalar>::Zero(rows, cols);
  block.used_columns = cols;
  return block;
}

}  // namespace

template <typename Scalar>
Mlp<Scalar>::Mlp(MlpShape shape, Rng& rng) : shape_(std::move(shape)) {
  if (shape_.hidden.empty()) throw Error("Mlp: needs at least one hidden layer");
  if (shape_.features == 0 || shape_.outputs <= 0) throw Error("Mlp: needs at least one feature and one output");
  for (int width : shape_.hidden) {
    if (width <= 0) throw Error("Mlp: hidden widths must be positive");
  }
  // The input layer: a weight column per slot (none yet) and a bias.
  blocks_.push_back(make_block<Scalar>(shape_.hidden[0], 0));
  blocks_.push_back(make_block<Scalar>(shape_.hidden[0], 1));
  for (std::size_t l = 1; l < shape_.hidden.size(); ++l) {
    blocks_.push_back(make_block<Scalar>(shape_.hidden[l], shape_.hidden[l - 1]));
    initialise_weights(blocks_.back().value, 1.0, rng);
    blocks_.push_back(make_block<Scalar>(shape_.hidden[l], 1));
  }
  blocks_.push_back(make_block<Scalar>(shape_.outputs, shape_.hidden.back()));
  initialise_weights(blocks_.back().value, shape_.output_gain, rng);
  blocks_.push_back(make_block<Scalar>(shape_.outputs, 1));

  for (int width : shape_.hidden) step_activations_.push_back(Vector::Zero(width));
  step_outputs_ = Vector::Zero(shape_.outputs);
}

template <typename Scalar>
void Mlp<Scalar>::ensure_slots(std::size_t slots, Rng& rng) {
  ParameterBlock<Scalar>& input = blocks_[0];
  const Eigen::Index wanted = static_cast<Eigen::Index>(slots);
  if (wanted <= input.used_columns) return;
  if (wanted > input.value.cols()) {
    const Eigen::Index capacity = std::max<Eigen::Index>({wanted, 2 * input.value.cols(), 16});
    input.value.conservativeResize(Eigen::NoChange, capacity);
    input.gradient.conservativeResize(Eigen::NoChange, capacity);
  }
  // A sample sums at most `features` columns, so columns of variance
  // 1 / features keep the first pre-activation's variance at most 1.
  const double bound = std::sqrt(3.0 / static_cast<double>(shape_.features));
  for (Eigen::Index c = input.used_columns; c < wanted; ++c) {
    for (Eigen::Index r = 0; r < input.value.rows(); ++r) input.value(r, c) = uniform_weight<Scalar>(rng, bound);
    input.gradient.col(c).setZero();
  }
  input.used_columns = wanted;
}

template <typename Scalar>
const typename Mlp<Scalar>::Vector& Mlp<Scalar>::forward(const Slot* slots) {
  const std::size_t layers = shape_.hidden.size();
  Vector& first = step_activations_[0];
  first = blocks_[1].value.col(0);
  for (std::size_t f = 0; f < shape_.features; ++f) {
    if (slots[f] != kNoSlot) first += blocks_[0].value.col(slots[f]);
  }
  first = first.array().tanh().matrix();
  for (std::size_t l = 1; l < layers; ++l) {
    Vector& next = step_activations_[l];
    next.noalias() = blocks_[2 * l].value * step_activations_[l - 1];
    next += blocks_[2 * l + 1].value.col(0);
    next = next.array().tanh().matrix();
  }
  step_outputs_.noalias() = blocks_[2 * layers].value * step_activations_[layers - 1];
  step_outputs_ += blocks_[2 * layers + 1].value.col(0);
  return step_outputs_;
}

template <typename Scalar>
void Mlp<Scalar>::forward_batch(const Slot* slots, Eigen::Index samples, BatchWorkspace& workspace) const {
  const std::size_t layers = shape_.hidden.size();
  const Eigen::Index features = static_cast<Eigen::Index>(shape_.features);
  workspace.slots = slots;
  workspace.samples = samples;
  workspace.activations.resize(layers);

  Matrix& first = workspace.activations[0];
  first.resize(shape_.hidden[0], samples);
  first.colwise() = blocks_[1].value.col(0);
  for (Eigen::Index i = 0; i < samples; ++i) {
    for (Eigen::Index f = 0; f < features; ++f) {
      const Slot slot = slots[i * features + f];
      if (slot != kNoSlot) first.col(i) += blocks_[0].value.col(slot);
    }
  }
  first = first.array().tanh().matrix();
  for (std::size_t l = 1; l < layers; ++l) {
    Matrix& next = workspace.activations[l];
    next.resize(shape_.hidden[l], samples);
    next.noalias() = blocks_[2 * l].value * workspace.activations[l - 1];
    next.colwise() += blocks_[2 * l + 1].value.col(0);
    next = next.array().tanh().matrix();
  }
  workspace.outputs.resize(shape_.outputs, samples);
  workspace.outputs.noalias() = blocks_[2 * layers].value * workspace.activations[layers - 1];
  workspace.outputs.colwise() += blocks_[2 * layers + 1].value.col(0);
}

template <typename Scalar>
void Mlp<Scalar>::backward_batch(const Matrix& output_gradient, BatchWorkspace& workspace) {
  const std::size_t layers = shape_.hidden.size();
  const Eigen::Index features = static_cast<Eigen::Index>(shape_.features);
  if (output_gradient.rows() != shape_.outputs || output_gradient.cols() != workspace.samples) {
    throw Error("Mlp::backward_batch: the output gradient does not match the last forward_batch");
  }
  blocks_[2 * layers].gradient.noalias() += output_gradient * workspace.activations[layers - 1].transpose();
  blocks_[2 * layers + 1].gradient.col(0) += output_gradient.rowwise().sum();

  // delta: the gradient with respect to the pre-activation of layer l, where
  // tanh' = 1 - tanh^2 is read off the stored activation.
  Matrix delta = blocks_[2 * layers].value.transpose() * output_gradient;
  for (std::size_t l = layers - 1;; --l) {
    delta.array() *= 1 - workspace.activations[l].array().square();
    if (l == 0) break;
    blocks_[2 * l].gradient.noalias() += delta * workspace.activations[l - 1].transpose();
    blocks_[2 * l + 1].gradient.col(0) += delta.rowwise().sum();
    delta = blocks_[2 * l].value.transpose() * delta;
  }
  blocks_[1].gradient.col(0) += delta.rowwise().sum();
  Matrix& input_gradient = blocks_[0].gradient;
  for (Eigen::Index i = 0; i < workspace.samples; ++i) {
    for (Eigen::Index f = 0; f < features; ++f) {
      const Slot slot = workspace.slots[i * features + f];
      if (slot != kNoSlot) input_gradient.col(slot) += delta.col(i);
    }
  }
}

template <typename Scalar>
void Mlp<Scalar>::zero_gradients() {
  for (ParameterBlock<Scalar>& block : blocks_) block.used_gradient().setZero();
}

template class Mlp<float>;
template class Mlp<double>;

}  // namespace plots::neural

#include "plots/internal/neural/adam.h"

#include <cmath>

#include "plots/errors.h"

namespace plots::neural {

template <typename Scalar>
void Adam<Scalar>::step(std::vector<ParameterBlock<Scalar>>& blocks) {
  if (moments_.empty()) moments_.resize(blocks.size());
  if (moments_.size() != blocks.size()) throw Error("Adam::step: called with a different set of parameter blocks");

  double scale = 1.0;
  if (settings_.max_gradient_norm > 0) {
    double squared_norm = 0;
    for (ParameterBlock<Scalar>& block : blocks) squared_norm += static_cast<double>(block.used_gradient().squaredNorm());
    const double norm = std::sqrt(squared_norm);
    if (norm > settings_.max_gradient_norm) scale = settings_.max_gradient_norm / norm;
  }

  ++steps_;
  const double beta1 = settings_.beta1;
  const double beta2 = settings_.beta2;
  const double correction1 = 1.0 - std::pow(beta1, static_cast<double>(steps_));
  const double correction2 = 1.0 - std::pow(beta2, static_cast<double>(steps_));
  // value -= lr * m / (1 - beta1^t) / (sqrt(v / (1 - beta2^t)) + eps)
  const Scalar step_size = static_cast<Scalar>(settings_.learning_rate / correction1);
  const Scalar root_correction2 = static_cast<Scalar>(std::sqrt(correction2));
  const Scalar epsilon = static_cast<Scalar>(settings_.epsilon);

  for (std::size_t b = 0; b < blocks.size(); ++b) {
    ParameterBlock<Scalar>& block = blocks[b];
    Moments& moments = moments_[b];
    const Eigen::Index rows = block.value.rows();
    const Eigen::Index used = block.used_columns;
    if (moments.first.rows() != rows || moments.first.cols() < used) {
      // The block grew (an input layer that met new slots): the new columns
      // have had no gradient, so their moments are zero.
      const Eigen::Index old_cols = moments.first.rows() == rows ? moments.first.cols() : 0;
      moments.first.conservativeResize(rows, used);
      moments.second.conservativeResize(rows, used);
      moments.first.rightCols(used - old_cols).setZero();
      moments.second.rightCols(used - old_cols).setZero();
    }
    auto gradient = block.used_gradient().array() * static_cast<Scalar>(scale);
    auto first = moments.first.leftCols(used).array();
    auto second = moments.second.leftCols(used).array();
    first = static_cast<Scalar>(beta1) * first + static_cast<Scalar>(1 - beta1) * gradient;
    second = static_cast<Scalar>(beta2) * second + static_cast<Scalar>(1 - beta2) * gradient.square();
    block.used_value().array() -= step_size * first / (second.sqrt() / root_correction2 + epsilon);
  }
}

template class Adam<float>;
template class Adam<double>;

}  // namespace plots::neural

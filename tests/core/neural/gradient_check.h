// Finite-difference gradient checks for the neural tests. Central
// differences in double with step h have truncation error O(h^2 f''') and
// rounding error O(1e-16 |f| / h); with h = 1e-5 and losses of order 1 both
// are below 1e-8, while a wrong gradient (a missing term, a transposed
// product, a wrong sign) is off by a relative error of order 1. The checks
// therefore allow an error of 1e-6 relative to the larger of the two
// derivatives and 1 (an absolute floor for derivatives near zero).
#pragma once

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "plots/internal/neural/mlp.h"

namespace plots::neural::testing {

inline constexpr double kStep = 1e-5;
inline constexpr double kTolerance = 1e-6;

inline bool close(double analytic, double numeric) {
  return std::abs(analytic - numeric) <= kTolerance * std::max({1.0, std::abs(analytic), std::abs(numeric)});
}

// Central difference of `loss` in entry `entry` of `values`.
inline double numeric_derivative(double& entry, const std::function<double()>& loss) {
  const double saved = entry;
  entry = saved + kStep;
  const double up = loss();
  entry = saved - kStep;
  const double down = loss();
  entry = saved;
  return (up - down) / (2 * kStep);
}

// Checks every used parameter of `mlp` against `loss` (which must run a
// forward pass from the current weights); `analytic` holds the gradient the
// backward pass accumulated. Returns the number of entries checked.
inline int check_parameters(Mlp<double>& mlp, const std::vector<MatrixX<double>>& analytic,
                            const std::function<double()>& loss) {
  int checked = 0;
  for (std::size_t b = 0; b < mlp.blocks().size(); ++b) {
    ParameterBlock<double>& block = mlp.blocks()[b];
    for (Eigen::Index c = 0; c < block.used_columns; ++c) {
      for (Eigen::Index r = 0; r < block.value.rows(); ++r) {
        const double numeric = numeric_derivative(block.value(r, c), loss);
        INFO("block " << b << " entry (" << r << ", " << c << ")");
        CHECK(close(analytic[b](r, c), numeric));
        ++checked;
      }
    }
  }
  return checked;
}

// The accumulated gradients of `mlp`, used columns only.
inline std::vector<MatrixX<double>> gradients_of(Mlp<double>& mlp) {
  std::vector<MatrixX<double>> gradients;
  for (ParameterBlock<double>& block : mlp.blocks()) gradients.push_back(block.used_gradient());
  return gradients;
}

}  // namespace plots::neural::testing

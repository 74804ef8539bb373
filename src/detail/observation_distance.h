// Internal: the l2 distance between two continuous observations, the one
// measure the runner, the verification and the demo's start check compare
// with the tolerance. Eigen's norm() squares the entries and overflows to
// infinity once they pass about 1e154, which turned valid demos into NaN
// objectives for the optimiser; this one cannot overflow.
#pragma once

#include <cmath>
#include <limits>

#include <Eigen/Core>

namespace plots::detail {

// ||a - b||_2 for finite a and b of one size. Where the plain computation
// stays finite its result is returned unchanged (so runs keep their exact
// episode counts); otherwise it is recomputed from halves with Eigen's
// scaled stableNorm(), which cannot overflow. A distance beyond the largest
// double (entries near +-1e308 of opposite sign) is reported as the largest
// double: the result is always finite, never NaN.
inline double observation_distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const double plain = (a - b).norm();
  if (std::isfinite(plain)) return plain;
  const Eigen::VectorXd half_difference = 0.5 * a - 0.5 * b;  // cannot overflow, unlike a - b
  const double half = half_difference.stableNorm();
  constexpr double kLargest = std::numeric_limits<double>::max();
  return half <= kLargest / 2 ? 2.0 * half : kLargest;
}

}  // namespace plots::detail

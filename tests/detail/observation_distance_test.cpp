// The continuous distance never overflows: observations near 1e154 (whose
// squares overflow) and near 1e308 (whose difference overflows) give a
// finite distance, and ordinary ones give exactly Eigen's norm().
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "detail/observation_distance.h"

using plots::detail::observation_distance;

TEST_CASE("The observation distance is Eigen's norm where that is finite") {
  Eigen::VectorXd a(3), b(3);
  a << 0.1, -2.5, 3.0;
  b << 1.0, 0.5, -1.0;
  CHECK(observation_distance(a, b) == (a - b).norm());
}

TEST_CASE("The observation distance does not overflow near 1e154 or 1e308") {
  Eigen::VectorXd a(2), b(2);
  a << 3e154, 4e154;
  b << 0.0, 0.0;
  CHECK(std::isinf((a - b).norm()));  // the naive computation overflows
  CHECK(observation_distance(a, b) == Approx(5e154).epsilon(1e-12));

  a << 1.5e308, 1.5e308;
  b << -1.5e308, -1.5e308;
  CHECK(observation_distance(a, b) == std::numeric_limits<double>::max());

  a << 1e308, 0.0;
  b << -5e307, 0.0;
  CHECK(observation_distance(a, b) == Approx(1.5e308).epsilon(1e-12));
}

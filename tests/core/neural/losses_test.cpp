// The policy, critic and discriminator losses against finite differences
// (tolerance derived in gradient_check.h), the categorical distribution
// against its definition, and the clip against PPO's definition.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "core/neural/gradient_check.h"
#include "plots/internal/neural/losses.h"

using namespace plots;
using namespace plots::neural;

namespace {

MatrixX<double> random_matrix(Eigen::Index rows, Eigen::Index cols, double spread, Rng& rng) {
  MatrixX<double> m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m(i) = spread * (2 * uniform_unit(rng) - 1);
  return m;
}

// Checks d loss / d outputs entry by entry.
void check_output_gradient(MatrixX<double>& outputs, const MatrixX<double>& analytic,
                           const std::function<double()>& loss) {
  for (Eigen::Index c = 0; c < outputs.cols(); ++c) {
    for (Eigen::Index r = 0; r < outputs.rows(); ++r) {
      INFO("output (" << r << ", " << c << ")");
      CHECK(testing::close(analytic(r, c), testing::numeric_derivative(outputs(r, c), loss)));
    }
  }
}

}  // namespace

TEST_CASE("The clipped policy loss has the gradient of its definition, inside and outside the clip, with masks") {
  Rng rng = make_rng(7, 0);
  const Eigen::Index choices = 5;
  const Eigen::Index samples = 12;
  MatrixX<double> logits = random_matrix(choices, samples, 2.0, rng);
  std::vector<int> taken(samples), allowed(samples);
  std::vector<double> old_log_probs(samples), advantages(samples);
  for (Eigen::Index i = 0; i < samples; ++i) {
    allowed[i] = i % 3 == 0 ? 3 : 5;  // every third sample masks its last two choices
    taken[i] = static_cast<int>(uniform_index(rng, static_cast<std::size_t>(allowed[i])));
    std::vector<double> log_probs(5);
    log_softmax(logits.col(i).data(), allowed[i], log_probs.data());
    // Ratios spread over [0.5, 1.5] against a clip of 0.2, so both regimes
    // occur; none sits within 1e-3 of a kink (ratio = 1 +- clip).
    double ratio = 0.5 + static_cast<double>(i) / static_cast<double>(samples - 1);
    if (std::abs(std::abs(ratio - 1) - 0.2) < 1e-3) ratio += 0.01;
    old_log_probs[i] = log_probs[taken[i]] - std::log(ratio);
    advantages[i] = (i % 2 ? 1.0 : -1.0) * (0.3 + uniform_unit(rng));
  }
  const PolicySamples<double> batch{taken.data(), allowed.data(), old_log_probs.data(), advantages.data()};
  const double clip = 0.2;
  const double entropy_bonus = 0.05;
  const double scale = 1.0 / samples;

  MatrixX<double> gradient;
  PolicyLossReport report;
  clipped_policy_loss(logits, batch, clip, entropy_bonus, scale, gradient, &report);
  CHECK(report.clipped_samples >= 2);   // both regimes are exercised
  CHECK(report.clipped_samples <= samples - 2);

  MatrixX<double> scratch;
  check_output_gradient(logits, gradient,
                        [&] { return clipped_policy_loss(logits, batch, clip, entropy_bonus, scale, scratch); });
  for (Eigen::Index i = 0; i < samples; ++i) {
    if (allowed[i] == 3) CHECK(gradient.col(i).tail(2).isZero());
  }
}

TEST_CASE("The clipped policy loss is PPO's objective: its value, and no gradient where the clip binds") {
  // One sample, two choices, logits (0, 0): pi(0) = 1/2, entropy log 2.
  MatrixX<double> logits = MatrixX<double>::Zero(2, 1);
  const int taken = 0;
  const int allowed = 2;
  const double advantage = 2.0;
  MatrixX<double> gradient;
  for (double ratio : {0.7, 1.0, 1.1, 1.5}) {
    const double old_log_prob = std::log(0.5) - std::log(ratio);
    const PolicySamples<double> sample{&taken, &allowed, &old_log_prob, &advantage};
    const double loss = clipped_policy_loss(logits, sample, 0.2, 0.0, 1.0, gradient);
    INFO("ratio " << ratio);
    CHECK(loss == Approx(-std::min(ratio, 1.2) * advantage));
    if (ratio > 1.2) {
      CHECK(gradient.isZero());  // a positive advantage cannot push the ratio further up
    } else {
      // -A r (onehot - p) = -2 r (1/2, -1/2).
      CHECK(gradient(0, 0) == Approx(-advantage * ratio * 0.5));
      CHECK(gradient(1, 0) == Approx(advantage * ratio * 0.5));
    }
  }
  // The entropy bonus alone: loss = -bonus * log 2 at the uniform policy,
  // where the entropy is at its maximum and its gradient vanishes.
  const double zero = 0.0;
  const double old_log_prob = std::log(0.5);
  const PolicySamples<double> sample{&taken, &allowed, &old_log_prob, &zero};
  CHECK(clipped_policy_loss(logits, sample, 0.2, 0.1, 1.0, gradient) == Approx(-0.1 * std::log(2.0)));
  CHECK(gradient.norm() < 1e-12);
}

TEST_CASE("The critic's squared error and the discriminator's logistic loss have the gradients of their definitions") {
  Rng rng = make_rng(8, 0);
  const Eigen::Index samples = 9;
  MatrixX<double> outputs = random_matrix(1, samples, 3.0, rng);
  std::vector<double> targets(samples), labels(samples);
  for (Eigen::Index i = 0; i < samples; ++i) {
    targets[i] = 2 * uniform_unit(rng) - 1;
    labels[i] = static_cast<double>(i % 2);
  }
  MatrixX<double> gradient, scratch;

  const double squared = squared_error_loss(outputs, targets.data(), 0.5, gradient);
  double expected = 0;
  for (Eigen::Index i = 0; i < samples; ++i) expected += 0.25 * std::pow(outputs(0, i) - targets[i], 2);
  CHECK(squared == Approx(expected));
  check_output_gradient(outputs, gradient, [&] { return squared_error_loss(outputs, targets.data(), 0.5, scratch); });

  const double logistic = logistic_loss(outputs, labels.data(), 0.25, gradient);
  expected = 0;
  for (Eigen::Index i = 0; i < samples; ++i) {
    const double p = 1 / (1 + std::exp(-outputs(0, i)));
    expected -= 0.25 * (labels[i] * std::log(p) + (1 - labels[i]) * std::log(1 - p));
  }
  CHECK(logistic == Approx(expected));
  check_output_gradient(outputs, gradient, [&] { return logistic_loss(outputs, labels.data(), 0.25, scratch); });
}

TEST_CASE("softplus is log(1 + e^z) without overflow") {
  for (double z : {-30.0, -2.0, 0.0, 0.5, 3.0}) CHECK(softplus(z) == Approx(std::log1p(std::exp(z))));
  CHECK(softplus(1000.0) == Approx(1000.0));
  CHECK(softplus(-1000.0) >= 0.0);
}

TEST_CASE("sample_choice draws from the softmax of the allowed logits") {
  // Logits (0, log 2, log 3, 5) with 3 allowed: probabilities 1/6, 2/6, 3/6
  // and never the fourth. Over N = 60000 draws a count's standard deviation
  // is sqrt(N p (1 - p)) <= 122; we allow 5 of them.
  const std::vector<double> logits = {0.0, std::log(2.0), std::log(3.0), 5.0};
  Rng rng = make_rng(9, 0);
  std::vector<int> counts(4, 0);
  const int draws = 60000;
  for (int i = 0; i < draws; ++i) {
    double log_prob = 0;
    const int choice = sample_choice(logits.data(), 3, rng, &log_prob);
    ++counts[static_cast<std::size_t>(choice)];
    CHECK(log_prob == Approx(std::log((choice + 1) / 6.0)));
  }
  CHECK(counts[3] == 0);
  for (int j = 0; j < 3; ++j) CHECK(std::abs(counts[j] - draws * (j + 1) / 6.0) < 5 * 122);
  std::vector<double> log_probs(3);
  log_softmax(logits.data(), 3, log_probs.data());
  CHECK(std::exp(log_probs[0]) + std::exp(log_probs[1]) + std::exp(log_probs[2]) == Approx(1.0));
}

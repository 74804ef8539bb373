#include "plots/internal/neural/losses.h"

#include <algorithm>
#include <cmath>

#include "plots/errors.h"

namespace plots::neural {

namespace {

// max and log-sum-exp of logits[0..allowed), in double.
template <typename Scalar>
double log_normaliser(const Scalar* logits, int allowed) {
  double most = static_cast<double>(logits[0]);
  for (int j = 1; j < allowed; ++j) most = std::max(most, static_cast<double>(logits[j]));
  double sum = 0;
  for (int j = 0; j < allowed; ++j) sum += std::exp(static_cast<double>(logits[j]) - most);
  return most + std::log(sum);
}

void check_sample(int choice, int allowed, Eigen::Index choices) {
  if (allowed < 1 || allowed > choices) throw Error("policy loss: a sample allows no choice or more than the policy has");
  if (choice < 0 || choice >= allowed) throw Error("policy loss: a sample's choice is not among its allowed choices");
}

}  // namespace

template <typename Scalar>
void log_softmax(const Scalar* logits, int allowed, Scalar* log_probs) {
  const double normaliser = log_normaliser(logits, allowed);
  for (int j = 0; j < allowed; ++j) log_probs[j] = static_cast<Scalar>(static_cast<double>(logits[j]) - normaliser);
}

template <typename Scalar>
int sample_choice(const Scalar* logits, int allowed, Rng& rng, Scalar* log_prob) {
  const double normaliser = log_normaliser(logits, allowed);
  const double target = uniform_unit(rng);
  double cumulative = 0;
  int choice = allowed - 1;
  for (int j = 0; j < allowed; ++j) {
    cumulative += std::exp(static_cast<double>(logits[j]) - normaliser);
    if (target < cumulative) {
      choice = j;
      break;
    }
  }
  // Rounding can leave the cumulative sum a hair under 1; the fallback is
  // the last choice, which then has (nearly) the leftover mass.
  *log_prob = static_cast<Scalar>(static_cast<double>(logits[choice]) - normaliser);
  return choice;
}

template <typename Scalar>
double clipped_policy_loss(const MatrixX<Scalar>& logits, const PolicySamples<Scalar>& samples, double clip,
                           double entropy_bonus, double scale, MatrixX<Scalar>& gradient, PolicyLossReport* report) {
  const Eigen::Index choices = logits.rows();
  gradient.setZero(choices, logits.cols());
  double loss = 0;
  PolicyLossReport totals;
  for (Eigen::Index i = 0; i < logits.cols(); ++i) {
    const int allowed = samples.allowed[i];
    const int choice = samples.choices[i];
    check_sample(choice, allowed, choices);
    const Scalar* z = logits.col(i).data();
    const double normaliser = log_normaliser(z, allowed);

    double entropy = 0;
    for (int j = 0; j < allowed; ++j) {
      const double log_p = static_cast<double>(z[j]) - normaliser;
      entropy -= std::exp(log_p) * log_p;
    }
    const double advantage = static_cast<double>(samples.advantages[i]);
    const double ratio =
        std::exp(static_cast<double>(z[choice]) - normaliser - static_cast<double>(samples.old_log_probs[i]));
    const double unclipped = ratio * advantage;
    const double clipped = std::clamp(ratio, 1.0 - clip, 1.0 + clip) * advantage;
    // Where the clip binds, the objective is constant in the logits.
    const bool follows_ratio = unclipped <= clipped;
    loss += -std::min(unclipped, clipped) - entropy_bonus * entropy;
    if (!follows_ratio) totals.clipped_samples += 1;
    totals.entropy += entropy;

    // d(-r A)/dz_j = -A r (1[j = a] - p_j); d(-b H)/dz_j = b p_j (log p_j + H).
    for (int j = 0; j < allowed; ++j) {
      const double log_p = static_cast<double>(z[j]) - normaliser;
      const double p = std::exp(log_p);
      double d = entropy_bonus * p * (log_p + entropy);
      if (follows_ratio) d += -advantage * ratio * ((j == choice ? 1.0 : 0.0) - p);
      gradient(j, i) = static_cast<Scalar>(scale * d);
    }
  }
  if (report) *report = totals;
  return scale * loss;
}

template <typename Scalar>
double squared_error_loss(const MatrixX<Scalar>& values, const Scalar* targets, double scale,
                          MatrixX<Scalar>& gradient) {
  if (values.rows() != 1) throw Error("squared_error_loss: expects one value per sample");
  gradient.resize(1, values.cols());
  double loss = 0;
  for (Eigen::Index i = 0; i < values.cols(); ++i) {
    const double error = static_cast<double>(values(0, i)) - static_cast<double>(targets[i]);
    loss += 0.5 * error * error;
    gradient(0, i) = static_cast<Scalar>(scale * error);
  }
  return scale * loss;
}

template <typename Scalar>
double logistic_loss(const MatrixX<Scalar>& logits, const Scalar* labels, double scale, MatrixX<Scalar>& gradient) {
  if (logits.rows() != 1) throw Error("logistic_loss: expects one logit per sample");
  gradient.resize(1, logits.cols());
  double loss = 0;
  for (Eigen::Index i = 0; i < logits.cols(); ++i) {
    const double z = static_cast<double>(logits(0, i));
    const double y = static_cast<double>(labels[i]);
    // -y log s(z) - (1 - y) log(1 - s(z)) = softplus(z) - y z; its derivative is s(z) - y.
    loss += softplus(z) - y * z;
    gradient(0, i) = static_cast<Scalar>(scale * (1.0 / (1.0 + std::exp(-z)) - y));
  }
  return scale * loss;
}

#define PLOTS_NEURAL_INSTANTIATE_LOSSES(Scalar)                                                              \
  template void log_softmax<Scalar>(const Scalar*, int, Scalar*);                                          \
  template int sample_choice<Scalar>(const Scalar*, int, Rng&, Scalar*);                                   \
  template double clipped_policy_loss<Scalar>(const MatrixX<Scalar>&, const PolicySamples<Scalar>&, double, \
                                              double, double, MatrixX<Scalar>&, PolicyLossReport*);         \
  template double squared_error_loss<Scalar>(const MatrixX<Scalar>&, const Scalar*, double, MatrixX<Scalar>&); \
  template double logistic_loss<Scalar>(const MatrixX<Scalar>&, const Scalar*, double, MatrixX<Scalar>&);

PLOTS_NEURAL_INSTANTIATE_LOSSES(float)
PLOTS_NEURAL_INSTANTIATE_LOSSES(double)
#undef PLOTS_NEURAL_INSTANTIATE_LOSSES

}  // namespace plots::neural

// Internal (docs/developer-guide.md, "Public and internal"): machinery of the
// library, not exported and not a stable API. plots/internal/ is installed
// because public classes hold some of it as members.
// The losses the neural learners minimise, each with its gradient with
// respect to the network outputs (which Mlp::backward_batch carries back to
// the weights), and the categorical distribution a policy's logits define.
//
// A sample is one column of an outputs matrix. Every loss is a weighted sum
// over samples, `scale` times the sum of the per-sample terms, so a
// minibatch split over several networks (one per module) still gets the
// gradient of one mean. A policy may be denied its last choices at a sample
// (Modular's stop action before a module has acted): `allowed[i]` says how
// many of the leading choices are open, and the others get probability 0
// and gradient 0.
#pragma once

#include <cmath>
#include <cstddef>

#include "plots/internal/neural/mlp.h"
#include "plots/rng.h"

namespace plots::neural {

// log(1 + e^z) without overflow.
inline double softplus(double z) { return z > 0 ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z)); }

// log softmax of logits[0..allowed) into log_probs[0..allowed).
template <typename Scalar>
void log_softmax(const Scalar* logits, int allowed, Scalar* log_probs);

// Draws a choice in [0, allowed) with probability softmax(logits[0..allowed))
// from one uniform draw of `rng`, and writes its log-probability.
template <typename Scalar>
int sample_choice(const Scalar* logits, int allowed, Rng& rng, Scalar* log_prob);

// What a policy loss reports besides its value.
struct PolicyLossReport {
  double entropy = 0;           // sum over samples of the policy's entropy
  double clipped_samples = 0;   // samples whose ratio left [1 - clip, 1 + clip] on the side the clip binds
};

// The samples of a policy loss: the choice taken, the choices open, its
// log-probability under the policy that took it, and its advantage.
template <typename Scalar>
struct PolicySamples {
  const int* choices = nullptr;
  const int* allowed = nullptr;
  const Scalar* old_log_probs = nullptr;
  const Scalar* advantages = nullptr;
};

// PPO's clipped surrogate objective (Schulman et al., 2017) with an entropy
// bonus, negated to be minimised:
//   loss = scale * sum_i [ -min(r_i A_i, clamp(r_i, 1 - clip, 1 + clip) A_i) - entropy_bonus * H_i ],
// where r_i = pi(a_i | x_i) / pi_old(a_i | x_i) and H_i is the entropy of
// pi( . | x_i). At r_i = 1 (a policy's first step on fresh samples) its
// gradient is the plain advantage-weighted policy gradient. Writes
// d loss / d logits to `gradient` (resized to the shape of `logits`).
template <typename Scalar>
double clipped_policy_loss(const MatrixX<Scalar>& logits, const PolicySamples<Scalar>& samples, double clip,
                           double entropy_bonus, double scale, MatrixX<Scalar>& gradient,
                           PolicyLossReport* report = nullptr);

// A critic's regression loss: loss = scale * sum_i (v_i - t_i)^2 / 2 for the
// values in the one row of `values`.
template <typename Scalar>
double squared_error_loss(const MatrixX<Scalar>& values, const Scalar* targets, double scale,
                          MatrixX<Scalar>& gradient);

// A discriminator's logistic loss for labels y_i in {0, 1}:
//   loss = scale * sum_i [ -y_i log sigma(z_i) - (1 - y_i) log(1 - sigma(z_i)) ]
// for the logits z in the one row of `logits`.
template <typename Scalar>
double logistic_loss(const MatrixX<Scalar>& logits, const Scalar* labels, double scale, MatrixX<Scalar>& gradient);

}  // namespace plots::neural

// Adam against its update rule, the one-hot encoder, GAE against hand
// computation, and the actor-critic learner and the discriminator against
// problems whose answer is known.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "plots/errors.h"
#include "plots/internal/neural/actor_critic.h"
#include "plots/internal/neural/adam.h"
#include "plots/internal/neural/discriminator.h"
#include "plots/internal/neural/one_hot.h"

using namespace plots;
using namespace plots::neural;

namespace {

std::vector<ParameterBlock<double>> scalar_block(double value) {
  ParameterBlock<double> block;
  block.value = MatrixX<double>::Constant(1, 1, value);
  block.gradient = MatrixX<double>::Zero(1, 1);
  block.used_columns = 1;
  return {block};
}

}  // namespace

TEST_CASE("Adam follows its update rule, with bias correction and global-norm clipping") {
  AdamSettings settings;
  settings.learning_rate = 0.1;
  settings.max_gradient_norm = 1.0;
  Adam<double> adam(settings);
  auto blocks = scalar_block(0.0);
  // The rule, written out: g clipped to norm 1, m and v exponential averages
  // of g and g^2, x -= lr * m / (1 - b1^t) / (sqrt(v / (1 - b2^t)) + eps).
  double x = 0, m = 0, v = 0;
  const std::vector<double> gradients = {5.0, -0.5, 0.25};
  for (std::size_t t = 1; t <= gradients.size(); ++t) {
    const double g = std::clamp(gradients[t - 1], -1.0, 1.0);
    m = 0.9 * m + 0.1 * g;
    v = 0.999 * v + 0.001 * g * g;
    x -= 0.1 * (m / (1 - std::pow(0.9, t))) / (std::sqrt(v / (1 - std::pow(0.999, t))) + 1e-8);
    blocks[0].gradient(0, 0) = gradients[t - 1];
    adam.step(blocks);
    CHECK(blocks[0].value(0, 0) == Approx(x).epsilon(1e-12));
  }
  // The first step of Adam moves by the learning rate whatever the
  // gradient's size: 0 - 0.1.
  Adam<double> fresh(settings);
  auto other = scalar_block(0.0);
  other[0].gradient(0, 0) = 1e-3;
  fresh.step(other);
  CHECK(other[0].value(0, 0) == Approx(-0.1).epsilon(1e-4));
}

TEST_CASE("Adam gives columns added to a growing block zero moments") {
  AdamSettings settings;
  settings.learning_rate = 0.01;
  Adam<double> adam(settings);
  ParameterBlock<double> block;
  block.value = MatrixX<double>::Zero(1, 4);
  block.gradient = MatrixX<double>::Constant(1, 4, 1.0);
  block.used_columns = 1;
  std::vector<ParameterBlock<double>> blocks = {block};
  adam.step(blocks);
  adam.step(blocks);
  blocks[0].used_columns = 2;  // a new slot, step 3
  adam.step(blocks);
  // Column 1 saw one gradient of 1 at t = 3: m = 0.1, v = 0.001.
  const double expected = -0.01 * (0.1 / (1 - std::pow(0.9, 3))) / (std::sqrt(0.001 / (1 - std::pow(0.999, 3))) + 1e-8);
  CHECK(blocks[0].value(0, 1) == Approx(expected).epsilon(1e-12));
  CHECK(blocks[0].value(0, 2) == 0.0);  // unused columns never move
}

TEST_CASE("The one-hot encoder gives each (feature, value) pair off the first input its own slot") {
  OneHotEncoder encoder(2);
  std::vector<Slot> slots(2);
  const std::int32_t a[] = {7, 7};
  encoder.encode(a, slots.data());
  CHECK(slots == std::vector<Slot>{kNoSlot, kNoSlot});  // the reference input switches nothing on
  const std::int32_t b[] = {-3, 7};
  encoder.encode(b, slots.data());
  CHECK(slots == std::vector<Slot>{0, kNoSlot});
  const std::int32_t c[] = {100, -3};
  encoder.encode(c, slots.data());
  CHECK(slots == std::vector<Slot>{1, 2});
  const std::int32_t d[] = {7, 100};
  encoder.encode(d, slots.data());
  CHECK(slots == std::vector<Slot>{kNoSlot, 3});  // the same value in two features: two slots
  encoder.encode(a, slots.data());
  CHECK(slots == std::vector<Slot>{kNoSlot, kNoSlot});
  encoder.encode(c, slots.data());
  CHECK(slots == std::vector<Slot>{1, 2});
  const std::int32_t e[] = {100, 7};
  encoder.encode(e, slots.data());
  CHECK(slots == std::vector<Slot>{1, kNoSlot});
  CHECK(encoder.slots() == 4);
}

TEST_CASE("GAE matches the hand computation and stops at episode ends") {
  // Episode 1: rewards (1, 1, 0), values (0.5, 0.4, 0.2); episode 2: reward
  // 1, value 0.3. gamma 0.9, lambda 0.8.
  //   delta = (1 + 0.9 * 0.4 - 0.5, 1 + 0.9 * 0.2 - 0.4, 0 - 0.2) = (0.86, 0.78, -0.2)
  //   A_2 = -0.2, A_1 = 0.78 + 0.72 * -0.2 = 0.636, A_0 = 0.86 + 0.72 * 0.636 = 1.31792
  //   episode 2: A = 1 - 0.3 = 0.7
  const std::vector<Real> rewards = {1, 1, 0, 1};
  const std::vector<Real> values = {0.5f, 0.4f, 0.2f, 0.3f};
  std::vector<Real> advantages, returns;
  generalised_advantages(rewards, values, {3, 4}, 0.9, 0.8, advantages, returns);
  CHECK(advantages[0] == Approx(1.31792).epsilon(1e-6));
  CHECK(advantages[1] == Approx(0.636).epsilon(1e-6));
  CHECK(advantages[2] == Approx(-0.2).epsilon(1e-6));
  CHECK(advantages[3] == Approx(0.7).epsilon(1e-6));
  CHECK(returns[0] == Approx(1.81792).epsilon(1e-6));
  // lambda = 1: the critic's target is the discounted return, whatever the values.
  generalised_advantages(rewards, values, {3, 4}, 0.9, 1.0, advantages, returns);
  CHECK(returns[0] == Approx(1.9).epsilon(1e-6));
  CHECK(returns[1] == Approx(1.0).epsilon(1e-6));
  CHECK(returns[2] == Approx(0.0).margin(1e-7));
  CHECK(returns[3] == Approx(1.0).epsilon(1e-6));
}

TEST_CASE("The actor-critic learner solves a contextual bandit, and never takes a masked choice") {
  // Three contexts, four choices; context c pays 1 for choice (c + 1) % 4.
  // One decision per episode. Chance is 1/4; after 150 updates of 8 episodes
  // the greedy choice must be right in every context with probability > 0.9.
  for (const auto& [epochs, minibatch_size] : {std::pair<int, int>{4, 4}, {1, 0}}) {
    ActorCriticSettings settings;
    settings.choices = 4;
    settings.features = 1;
    settings.hidden = {16};
    settings.optimiser.learning_rate = 1e-2;
    settings.epochs = epochs;
    settings.minibatch_size = minibatch_size;
    Rng rng = make_rng(10, 0);
    ActorCritic learner(settings, rng);
    int masked_violations = 0;
    for (int update = 0; update < 150; ++update) {
      for (int e = 0; e < 8; ++e) {
        const std::int32_t context = e % 3;
        const int choice = learner.decide(0, &context, 4, rng);
        learner.reward(choice == (context + 1) % 4 ? 1.0 : 0.0);
        learner.end_episode();
      }
      learner.update(rng);
      const std::int32_t context = 0;
      if (learner.decide(0, &context, 2, rng) >= 2) ++masked_violations;
      learner.reward(0);
      learner.end_episode();
    }
    CHECK(masked_violations == 0);
    CHECK(learner.updates() == 150);
    // Measure without training.
    for (std::int32_t context = 0; context < 3; ++context) {
      int right = 0;
      for (int i = 0; i < 200; ++i) {
        if (learner.decide(0, &context, 4, rng) == (context + 1) % 4) ++right;
        learner.end_episode();
      }
      INFO("epochs " << epochs << " context " << context);
      CHECK(right > 180);
    }
  }
}

TEST_CASE("The learner refuses an update in the middle of an episode") {
  ActorCriticSettings settings;
  settings.choices = 2;
  Rng rng = make_rng(11, 0);
  ActorCritic learner(settings, rng);
  const std::int32_t input = 0;
  learner.decide(0, &input, 2, rng);
  CHECK_THROWS_AS(learner.update(rng), Error);
  learner.end_episode();
  CHECK_NOTHROW(learner.update(rng));
  CHECK(learner.decisions() == 0);
}

TEST_CASE("The discriminator learns to tell demonstrated transitions from the policy's, and rewards them") {
  // Demonstrated: (t, t + 1) for t = 0..5, each with probability 1/6. The
  // policy's: each of those with probability 1/18 and (t, -1), off the
  // demonstration, with 2/18. The optimal discriminator is
  // D = p_demo / (p_demo + p_policy): 3/4 for a demonstrated pair (reward
  // -log(1 - D) = log 4) and 0 for the others (reward 0). So the rewards
  // must end up above log 2 and near 0.
  DiscriminatorSettings settings;
  settings.features = 2;
  settings.hidden = {16};
  settings.optimiser.learning_rate = 3e-3;
  settings.epochs = 2;
  settings.minibatch_size = 9;
  Rng rng = make_rng(12, 0);
  Discriminator discriminator(settings, rng);
  for (std::int32_t t = 0; t < 6; ++t) {
    const std::int32_t pair[] = {t, t + 1};
    discriminator.add_expert_pair(pair);
  }
  CHECK(discriminator.expert_pairs() == 6);
  const auto add_policy_batch = [&] {
    for (std::int32_t t = 0; t < 6; ++t) {
      const std::int32_t right[] = {t, t + 1};
      const std::int32_t wrong[] = {t, -1};
      discriminator.add_policy_pair(right);
      discriminator.add_policy_pair(wrong);
      discriminator.add_policy_pair(wrong);
    }
  };
  double first_loss = 0;
  for (int round = 0; round < 300; ++round) {
    add_policy_batch();
    discriminator.train(rng);
    if (round == 0) first_loss = discriminator.last_loss();
    discriminator.clear_policy_pairs();
  }
  CHECK(discriminator.last_loss() < first_loss);
  add_policy_batch();
  std::vector<Real> rewards(discriminator.policy_pairs());
  discriminator.policy_rewards(rewards.data(), rng);
  for (std::size_t i = 0; i < rewards.size(); ++i) {
    INFO("pair " << i);
    if (i % 3 == 0) {
      CHECK(rewards[i] > std::log(2.0));
    } else {
      CHECK(rewards[i] < 0.05);
    }
  }
}

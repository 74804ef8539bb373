// The conformance suite: every registered environment gets the same hard
// checks, so a new domain is checked the moment it registers.
#include <catch2/catch.hpp>

#include "support/test_support.h"

using namespace plots;

namespace {

std::vector<Action> random_plan(int num_actions, std::size_t length, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Action> plan;
  for (std::size_t t = 0; t < length; ++t) plan.push_back(static_cast<Action>(uniform_index(rng, static_cast<std::size_t>(num_actions))));
  return plan;
}

}  // namespace

TEST_CASE("Every registered environment conforms") {
  const Registry& registry = Registry::builtin();
  REQUIRE(!registry.environment_names().empty());
  for (const std::string& name : registry.environment_names()) {
    SECTION(name) {
      const EnvironmentEntry& entry = registry.environment(name);
      auto environment = entry.make();
      const Demonstration demo = registry.default_demo(name);

      // reset gives the demonstration's first observation, every time
      CHECK(environment->reset() == demo.observations.front());
      CHECK(environment->reset() == demo.observations.front());
      check_fits(demo, *environment);

      // every action has a name
      REQUIRE(environment->num_actions() > 0);
      for (Action a = 0; a < environment->num_actions(); ++a) CHECK(!environment->action_name(a).empty());

      // replaying the same plan twice (and on a second instance) gives the same observations
      for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        const auto plan = random_plan(environment->num_actions(), demo.horizon(), seed);
        const auto first = rollout(*environment, plan);
        CHECK(rollout(*environment, plan) == first);
        auto other = entry.make();
        CHECK(rollout(*other, plan) == first);
        for (const Observation& observation : first) CHECK(observation.size() == environment->observation_size());
      }

      // out-of-range actions are refused
      environment->reset();
      CHECK_THROWS_AS(environment->step(-1), ActionOutOfRange);
      CHECK_THROWS_AS(environment->step(environment->num_actions()), ActionOutOfRange);

      // the committed demo is what the expert plan regenerates
      if (entry.record_demo) CHECK(demonstration_to_json(entry.record_demo()) == read_text_file(demo.source));

      // every domain draws its state (the base class only apologises)
      CHECK(environment->render() != Environment::kNoRendering);
    }
  }
}

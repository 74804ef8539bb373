// The conformance suite: every registered environment, of either kind, gets
// the same hard checks (plots/conformance.h), so a new domain is checked the
// moment it registers; and the checks themselves catch each way a user's
// environment can break the contract.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "plots/continuous/continuous.h"
#include "support/test_support.h"

using namespace plots;
using Catch::Contains;

TEST_CASE("Every registered environment conforms") {
  const Registry& registry = builtin_with_continuous();
  REQUIRE(!registry.environment_names().empty());
  for (const std::string& name : registry.environment_names()) {
    SECTION(name) {
      const EnvironmentEntry& entry = registry.environment(name);
      const Demonstration demo = registry.default_demo(name);
      const ConformanceReport report = check_environment(entry.make, &demo);
      INFO(report.text());
      CHECK(report.passed());
      // Every check in its place; every built-in domain offers snapshots.
      std::vector<std::string> names;
      for (const ConformanceCheck& check : report.checks) names.push_back(check.name);
      CHECK(names == conformance_check_names(true, entry.make()->supports_snapshots()));
      CHECK(entry.make()->supports_snapshots());
      // the committed demo is what the expert plan regenerates
      if (entry.record_demo) CHECK(demonstration_to_json(entry.record_demo()) == read_text_file(demo.source));
    }
  }
}

TEST_CASE("Every registered continuous environment conforms") {
  const ContinuousSection& section = continuous_section(builtin_with_continuous());
  REQUIRE(!section.environment_names().empty());
  for (const std::string& name : section.environment_names()) {
    SECTION(name) {
      const ContinuousEnvironmentEntry& entry = section.environment(name);
      const ContinuousDemonstration demo = section.default_demo(name);
      const ConformanceReport report = check_continuous_environment(entry.make, &demo);
      INFO(report.text());
      CHECK(report.passed());
      if (entry.record_demo) {
        CHECK(continuous_demonstration_to_json(entry.record_demo()) == read_text_file(demo.source));
      }

      // step() refuses an action just outside the box, before touching the
      // state: the next valid action continues as if it had never been tried
      auto environment = entry.make();
      const ActionBounds bounds = environment->action_bounds();
      environment->reset();
      ContinuousAction above = bounds.upper;
      above[0] = std::nextafter(bounds.upper[0], std::numeric_limits<double>::infinity());
      CHECK_THROWS_AS(environment->step(above), ActionOutOfRange);
      ContinuousAction below = bounds.lower;
      below[below.size() - 1] -= 1e-9;
      CHECK_THROWS_AS(environment->step(below), ActionOutOfRange);
      auto untouched = entry.make();
      untouched->reset();
      CHECK(environment->step(bounds.upper) == untouched->step(bounds.upper));
    }
  }
}

namespace {

// A user's environment that can break the contract in one chosen way.
class Faulty final : public Environment {
 public:
  enum class Fault {
    none, instance_dependent, leaky_reset, wrong_length, no_rendering, unnamed_action, throws,
    snapshots, forgetful_snapshots  // offers snapshots: sound ones, or ones that forget offset_
  };
  explicit Faulty(Fault fault, int* instances = nullptr) : fault_(fault) {
    if (instances) serial_ = ++*instances;
  }

  int num_actions() const override { return 3; }
  std::string action_name(Action action) const override {
    if (fault_ == Fault::unnamed_action && action == 2) return "";
    return "a" + std::to_string(action);
  }
  std::size_t observation_size() const override { return 1; }
  Observation reset() override {
    if (fault_ != Fault::leaky_reset) offset_ = 0;
    position_ = 0;
    return {position_};
  }
  std::string render() const override {
    return fault_ == Fault::no_rendering ? kNoRendering : "at " + std::to_string(position_) + "\n";
  }
  bool supports_snapshots() const override {
    return fault_ == Fault::snapshots || fault_ == Fault::forgetful_snapshots;
  }
  void save_state(std::vector<std::int64_t>& words) const override {
    words.push_back(position_);
    words.push_back(offset_);
  }
  void restore_state(const std::int64_t* words, std::size_t count) override {
    if (count != 2) throw std::runtime_error("a snapshot of the wrong size");
    position_ = static_cast<std::int32_t>(words[0]);
    if (fault_ != Fault::forgetful_snapshots) offset_ = static_cast<std::int32_t>(words[1]);
  }

 protected:
  Observation apply(Action action) override {
    if (fault_ == Fault::throws) throw std::runtime_error("the simulator crashed");
    // A leaky reset keeps `offset_` from the previous episode.
    if (action == 2) ++offset_;
    position_ += action + offset_;
    if (fault_ == Fault::instance_dependent) position_ += serial_ % 2;
    if (fault_ == Fault::wrong_length && position_ > 3) return {position_, 0};
    return {position_};
  }

 private:
  Fault fault_;
  int serial_ = 0;
  std::int32_t position_ = 0;
  std::int32_t offset_ = 0;
};

ConformanceReport check(Faulty::Fault fault) {
  auto instances = std::make_shared<int>(0);
  return check_environment([fault, instances] { return std::make_unique<Faulty>(fault, instances.get()); });
}

std::string failed_check(const ConformanceReport& report) {
  const ConformanceCheck* failure = report.first_failure();
  return failure ? failure->name + ": " + failure->problem : "";
}

}  // namespace

TEST_CASE("The conformance checks pass a sound environment and name the check a broken one fails") {
  const ConformanceReport sound = check(Faulty::Fault::none);
  INFO(sound.text());
  CHECK(sound.passed());
  CHECK(sound.first_failure() == nullptr);
  CHECK_THAT(sound.text(), Contains("ok    deterministic") && Contains("ok    renders"));

  // Odd and even instances differ, each agreeing with itself: not a
  // nondeterministic step, not a reset leak.
  CHECK_THAT(failed_check(check(Faulty::Fault::instance_dependent)),
             Contains("instances agree") && Contains("fresh instance 2 differs from the first") &&
                 Contains("depends on the instance"));
  CHECK_THAT(failed_check(check(Faulty::Fault::leaky_reset)),
             Contains("reset restores the initial state") && Contains("reset() leaves state behind"));
  CHECK_THAT(failed_check(check(Faulty::Fault::wrong_length)),
             Contains("observation length") && Contains("returned 2 values but observation_size() is 1"));
  CHECK_THAT(failed_check(check(Faulty::Fault::no_rendering)), Contains("renders") && Contains("placeholder"));
  CHECK_THAT(failed_check(check(Faulty::Fault::unnamed_action)), Contains("actions have names") && Contains("action 2"));
  CHECK_THAT(failed_check(check(Faulty::Fault::throws)), Contains("observation length") && Contains("the simulator crashed"));
  std::vector<std::string> names;
  for (const ConformanceCheck& check : sound.checks) names.push_back(check.name);
  CHECK(names == conformance_check_names(false, false));  // no demo, no snapshots offered
  const ConformanceReport with_snapshots = check(Faulty::Fault::snapshots);
  CHECK(with_snapshots.passed());
  CHECK_THAT(with_snapshots.text(), Contains("ok    snapshots restore"));
  CHECK_THAT(failed_check(check(Faulty::Fault::forgetful_snapshots)),
             Contains("snapshots restore") && Contains("gives another observation than it did after the save"));
  CHECK_THAT(failed_check(check_environment(nullptr)), Contains("builds"));
  CHECK_THAT(failed_check(check_environment([] { return std::unique_ptr<Environment>(); })), Contains("builds"));

  // With a demo, one that does not start where reset() does is caught.
  Faulty expert(Faulty::Fault::none);
  Demonstration demo = record_demonstration("faulty", expert, std::vector<Action>{1, 1, 0}, {});
  demo.observations[0] = {7};
  const ConformanceReport with_demo =
      check_environment([] { return std::make_unique<Faulty>(Faulty::Fault::none); }, &demo);
  CHECK_THAT(failed_check(with_demo), Contains("demonstration fits") && Contains("not the initial observation"));
}

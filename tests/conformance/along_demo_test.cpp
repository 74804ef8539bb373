// --check finds what learning would hit: faults that lie only on the
// demonstration's path (tests/support/misbehaving_environments.h, the
// kitchen behind a combination lock) are each caught by the check that
// names them, and by no other; in-process, isolated and through plots-run.
#include <catch2/catch.hpp>

#include <set>

#include "plots/conformance.h"
#include "support/misbehaving_environments.h"
#include "support/test_support.h"

using namespace plots;
using Catch::Contains;

namespace {

std::set<std::string> failed_names(const ConformanceReport& report) {
  std::set<std::string> names;
  for (const ConformanceCheck& check : report.checks) {
    if (!check.passed) names.insert(check.name);
  }
  return names;
}

const ConformanceCheck& check_named(const ConformanceReport& report, const std::string& name) {
  for (const ConformanceCheck& check : report.checks) {
    if (check.name == name) return check;
  }
  FAIL("no check named " << name);
  return report.checks.front();
}

ConformanceReport check_kitchen(testing::KitchenFault fault) {
  const Demonstration demo = testing::kitchen_demo("kitchen");
  return check_environment(testing::kitchen_factory(fault), &demo);
}

const std::string kPlugin = std::string(PLOTS_TEST_PLUGIN_DIR) + "/libcrashing_plugin.so";

}  // namespace

TEST_CASE("A sound kitchen conforms, its whole demonstration followed") {
  const ConformanceReport report = check_kitchen(testing::KitchenFault::none);
  INFO(report.text());
  CHECK(report.passed());
  CHECK_THAT(check_named(report, "steps along the demonstration").note, Contains("followed 8 of 8 steps, 32 one-action tries"));
  CHECK_THAT(check_named(report, "deterministic").note,
             Contains("60 times on one instance") && Contains("95% for p >= 4.9%"));
  std::vector<std::string> names;
  for (const ConformanceCheck& check : report.checks) names.push_back(check.name);
  CHECK(names == conformance_check_names(true, false));
}

TEST_CASE("Each fault that lies on the demonstration's path is caught with its name, and by no other check") {
  SECTION("a step that fails one time in ten is not deterministic") {
    const ConformanceReport report = check_kitchen(testing::KitchenFault::flaky);
    INFO(report.text());
    CHECK(failed_names(report) == std::set<std::string>{"deterministic"});
    CHECK_THAT(check_named(report, "deterministic").problem,
               Contains("the demonstration's path (8 steps)") && Contains("on one instance rollout"));
  }
  SECTION("a kettle that stays hot after reset(), seen three steps later, is a reset leak") {
    const ConformanceReport report = check_kitchen(testing::KitchenFault::kettle_stays_hot);
    INFO(report.text());
    CHECK(failed_names(report) == std::set<std::string>{"reset restores the initial state"});
    CHECK_THAT(check_named(report, "reset restores the initial state").problem,
               Contains("rollout 2 differs from the first at the observation after step 4") &&
                   Contains("fresh instances all agree: reset() leaves state behind"));
  }
  SECTION("an exception on a state only the demonstration reaches is named with the path to it") {
    const ConformanceReport report = check_kitchen(testing::KitchenFault::cold_water);
    INFO(report.text());
    CHECK(failed_names(report) == std::set<std::string>{"steps along the demonstration"});
    CHECK_THAT(check_named(report, "steps along the demonstration").problem,
               Contains("step 6 of the demonstration's path, after the actions [1 0 3 2 1 0], taking action 3") &&
                   Contains("cold water poured into a hot kettle"));
  }
  SECTION("an environment whose first instance differs depends on the instance") {
    const ConformanceReport report = check_kitchen(testing::KitchenFault::first_instance_differs);
    INFO(report.text());
    CHECK(failed_names(report) == std::set<std::string>{"instances agree"});
    CHECK_THAT(check_named(report, "instances agree").problem,
               Contains("the first instance built differs from every later one") && Contains("depends on the instance"));
  }
}

TEST_CASE("The isolated check names the same faults") {
  const Demonstration demo = testing::kitchen_demo("kitchen");
  const ConformanceReport flaky = check_environment_isolated(testing::kitchen_factory(testing::KitchenFault::flaky), &demo);
  CHECK(failed_names(flaky) == std::set<std::string>{"deterministic"});
  const ConformanceReport kettle =
      check_environment_isolated(testing::kitchen_factory(testing::KitchenFault::kettle_stays_hot), &demo);
  CHECK(failed_names(kettle) == std::set<std::string>{"reset restores the initial state"});
  CHECK_THAT(check_named(kettle, "steps along the demonstration").note, Contains("followed 8 of 8 steps"));
}

TEST_CASE("plots-run --check names each kitchen's fault") {
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"kitchen-flaky", "check 'deterministic' failed"},
      {"kitchen-kettle-stays-hot", "check 'reset restores the initial state' failed"},
      {"kitchen-cold-water", "check 'steps along the demonstration' failed"},
      {"kitchen-first-instance-differs", "check 'instances agree' failed"}};
  for (const auto& [environment, message] : expected) {
    INFO(environment);
    const auto result = testing::run_command(std::string(PLOTS_RUN_PATH) + " --check --plugin " + kPlugin + " --env " +
                                             environment);
    CHECK(result.exit_code == 3);
    CHECK_THAT(result.output, Contains(message));
  }
  const auto sound =
      testing::run_command(std::string(PLOTS_RUN_PATH) + " --check --plugin " + kPlugin + " --env kitchen-sound");
  CHECK(sound.exit_code == 0);
}

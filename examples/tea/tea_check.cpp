// The checks plots holds its own domains to, on tea, as a user runs them on
// their own simulator: the environment contract, the agent contract of every
// plan-search agent, and a learning target.
//   tea_check PATH/libtea.so      exit 0 when every check passes
#include <cstdlib>
#include <iostream>

#include "plots/conformance.h"
#include "plots/plugin.h"
#include "plots/testing.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: tea_check PATH/libtea.so\n";
    return 2;
  }
  try {
    plots::Registry registry = plots::Registry::builtin();
    plots::load_plugin(registry, argv[1]);
    const plots::EnvironmentEntry& tea = registry.environment("tea");
    const plots::Demonstration demo = registry.default_demo("tea");
    bool passed = true;

    const plots::ConformanceReport environment = plots::check_environment(tea.make, &demo);
    std::cout << "environment contract\n" << environment.text();
    passed = passed && environment.passed();

    for (const std::string& name : {"bps", "sketch", "nosketch", "oracle"}) {
      const plots::ConformanceReport agent = plots::testing::check_agent(registry.agent(name), tea.make, demo);
      std::cout << "agent contract: " << name << "\n" << agent.text();
      passed = passed && agent.passed();
    }

    // Tea aliases (45 of its 83 steps leave the observation unchanged), so
    // BPS backtracks and 1 + H(k-1) = 831 is no bound. BPS, the slowest,
    // needs 1398.8 +- 411.0 episodes over 100 seeds (docs/plugins.md):
    // 10,000 is over 20 standard deviations above that.
    plots::testing::LearningTarget target;
    target.environment = "tea";
    target.families = {plots::AgentFamily::plan_search};
    target.budget = 10000;
    for (const plots::testing::LearningVerdict& verdict : plots::testing::learns_within(target, registry)) {
      std::cout << (verdict.passed ? "ok    " : "FAIL  ") << verdict.describe() << "\n";
      passed = passed && verdict.passed;
    }
    std::cout << (passed ? "tea passes every check\n" : "tea FAILED a check\n");
    return passed ? 0 : 1;
  } catch (const std::exception& error) {
    std::cerr << "tea_check: " << error.what() << "\n";
    return 2;
  }
}

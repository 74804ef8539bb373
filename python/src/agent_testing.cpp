// plots.testing from Python: the library's agent contract checks and
// learning targets (plots/testing.h), so that an agent written in Python
// (registered or not) is held to the same checks as the built-in ones.
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bindings.h"
#include "python_agent.h"
#include "plots/testing.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace plots::python {

namespace {

// `agent`: a registered agent spec, or an agent written in Python given as
// a class or factory (each check's run needs a fresh agent, so an instance
// is refused); `needs_sketch`, `needs_alignment`: what an unregistered one
// needs of the demonstration (a registered one's entry says).
ConformanceReport check_agent(const nb::handle& agent, const nb::handle& environment, const nb::handle& demo,
                              bool needs_sketch, bool needs_alignment, std::uint64_t seed,
                              std::uint64_t max_episodes) {
  const ForgettingKeptPythonError forgetting;  // an exception is the failed check
  const ResolvedEnvironment resolved = resolve_environment(environment);
  const Demonstration chosen = resolve_demo(resolved, demo);
  testing::AgentContractOptions options;
  options.seed = seed;
  options.max_episodes = max_episodes;
  if (nb::isinstance<nb::str>(agent)) {
    const AgentChoice choice = module_registry().choose_agent(nb::cast<std::string>(agent));
    nb::gil_scoped_release release;
    return testing::check_agent([&choice] { return choice.make(); }, resolved.make, chosen, choice.needs, options);
  }
  if (!PyCallable_Check(agent.ptr()) || (!PyType_Check(agent.ptr()) && nb::hasattr(agent, "propose"))) {
    throw InputError("agent: " + nb::cast<std::string>(nb::repr(agent)) +
                     " is an agent instance; give its class or a factory (each check runs a fresh agent) or a "
                     "registered agent's name");
  }
  nb::object maker = nb::borrow<nb::object>(agent);
  const testing::AgentMaker make_agent = [&maker]() -> std::unique_ptr<Agent> {
    nb::gil_scoped_acquire gil;
    return keeping_python_error([&] { return std::make_unique<PythonAgent>(maker); });
  };
  AgentNeeds needs;
  needs.sketch = needs_sketch || needs_alignment;
  needs.alignment = needs_alignment;
  nb::gil_scoped_release release;
  return testing::check_agent(make_agent, resolved.make, chosen, needs, options);
}

nb::list learns_within(const std::string& environment, const std::vector<std::string>& families,
                       std::uint64_t budget, const std::vector<std::uint64_t>& seeds,
                       const std::vector<std::string>& except) {
  const ForgettingKeptPythonError forgetting;  // an exception is the failed run's problem
  testing::LearningTarget target;
  target.environment = environment;
  for (const std::string& family : families) target.families.push_back(agent_family_of(family, "families"));
  target.budget = budget;
  target.seeds = seeds;
  target.except = except;
  std::vector<testing::LearningVerdict> verdicts;
  {
    nb::gil_scoped_release release;
    verdicts = testing::learns_within(target, module_registry());
  }
  nb::list list;
  for (testing::LearningVerdict& verdict : verdicts) {
    nb::dict entry;
    entry["environment"] = verdict.environment;
    entry["agent"] = verdict.agent;
    entry["seed"] = verdict.seed;
    entry["passed"] = verdict.passed;
    entry["problem"] = verdict.problem;
    entry["description"] = verdict.describe();
    entry["result"] = nb::cast(std::move(verdict.result));
    list.append(entry);
  }
  return list;
}

}  // namespace

void init_agent_testing(nb::module_& m) {
  m.def("agent_contract_check_names", &testing::agent_contract_check_names,
        "The names of the agent contract checks, in the order check_agent reports them.");
  m.def("check_agent", &check_agent, "agent"_a, "environment"_a, "demo"_a.none(), "needs_sketch"_a,
        "needs_alignment"_a, "seed"_a, "max_episodes"_a,
        "The agent contract checks (plots/testing.h) of an agent on an environment: the engine under "
        "plots.testing.check_agent.");
  m.def("learns_within", &learns_within, "environment"_a, "families"_a, "budget"_a, "seeds"_a, "except_agents"_a,
        "Runs every registered agent of the families on the environment over the seeds; one verdict each: the "
        "engine under plots.testing.learns_within.");
}

}  // namespace plots::python

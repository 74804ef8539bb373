// The environment contract from Python: plots.check (plots-run --check) on
// a registered environment or one written in Python, its report, and the
// check learn() runs on a Python environment before learning.
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <string>

#include "bindings.h"
#include "plots/conformance.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace plots::python {

void check_python_environment(const ResolvedEnvironment& environment, const Demonstration& demo) {
  ConformanceOptions options;
  options.require_rendering = false;
  const ConformanceReport report = check_environment(environment.make, &demo, options);
  if (const ConformanceCheck* failure = report.first_failure()) {
    throw EnvironmentContractError("python environment " + environment.python_source->label() + " fails the check '" +
                                   failure->name + "': " + failure->problem);
  }
}

namespace {

ConformanceReport check(const nb::handle& environment, const nb::handle& demo, std::size_t random_plans,
                        std::uint64_t seed) {
  const ResolvedEnvironment resolved = resolve_environment(environment);
  ConformanceOptions options;
  options.random_plans = random_plans;
  options.seed = seed;
  options.require_rendering = resolved.registered.has_value();
  if (demo.is_none() && !resolved.registered) return check_environment(resolved.make, nullptr, options);
  const Demonstration chosen = resolve_demo(resolved, demo);
  return check_environment(resolved.make, &chosen, options);
}

}  // namespace

void init_conformance(nb::module_& m) {
  nb::class_<ConformanceCheck>(m, "ConformanceCheck", "One check of the environment contract and its outcome.")
      .def_ro("name", &ConformanceCheck::name, "What is checked, e.g. 'deterministic'.")
      .def_ro("passed", &ConformanceCheck::passed)
      .def_ro("problem", &ConformanceCheck::problem, "Why it failed (empty when it passed).");
  nb::class_<ConformanceReport>(m, "ConformanceReport", "The environment contract's checks and their outcomes.")
      .def_ro("checks", &ConformanceReport::checks)
      .def_prop_ro("passed", &ConformanceReport::passed)
      .def("text", &ConformanceReport::text)
      .def("__bool__", &ConformanceReport::passed);
  m.def("check", &check, "environment"_a, "demo"_a = nb::none(), "random_plans"_a = 5, "seed"_a = 1,
        "Runs the environment contract's checks (plots-run --check) on a registered environment or one written "
        "in Python; with a demo (a registered environment's own by default), also that it fits.");
}

}  // namespace plots::python

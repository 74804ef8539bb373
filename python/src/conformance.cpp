// The environment contract from Python: plots.check (plots-run --check) on
// a registered environment or one written in Python, its report, and the
// check learn() runs on a Python environment before learning.
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <algorithm>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "bindings.h"
#include "plots/conformance.h"
#include "plots/rng.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace plots::python {

namespace {

std::string values(const Observation& observation) {
  std::string text = "[";
  for (std::size_t i = 0; i < observation.size(); ++i) text += (i ? ", " : "") + std::to_string(observation[i]);
  return text + "]";
}

std::string actions_text(const std::vector<Action>& plan, std::size_t count) {
  std::string text = "[";
  for (std::size_t i = 0; i < count; ++i) text += (i ? ", " : "") + std::to_string(plan[i]);
  return text + "]";
}

// Replays random plans as long as the demo on two fresh instances (on a
// shared instance: twice in a row) and raises ContractError at the first
// observation that differs, naming the step. Unlike the library's checks,
// which replay on one instance first and so see a nondeterministic step as
// "reset() leaves state behind", fresh instances agree unless the
// environment really is nondeterministic.
void check_deterministic(const ResolvedEnvironment& environment, std::size_t horizon, std::size_t plans,
                         std::uint64_t seed) {
  const bool shared = environment.python_source->shares_instance();
  auto first = environment.make();
  auto second = shared ? nullptr : environment.make();
  Rng rng = make_rng(seed, 0x64657465726dull);  // "determ"
  const auto actions = static_cast<std::size_t>(first->num_actions());
  for (std::size_t p = 0; p < plans; ++p) {
    std::vector<Action> plan(std::max<std::size_t>(horizon, 1));
    for (Action& action : plan) action = static_cast<Action>(uniform_index(rng, actions));
    const std::vector<Observation> once = rollout(*first, plan);
    const std::vector<Observation> again = rollout(shared ? *first : *second, plan);
    for (std::size_t t = 0; t < once.size(); ++t) {
      if (once[t] == again[t]) continue;
      const std::string where =
          t == 0 ? "reset()" : "step " + std::to_string(t - 1) + " (the actions " + actions_text(plan, t) + " from reset())";
      throw EnvironmentContractError(
          "python environment " + environment.python_source->label() + " is not deterministic: " + where + " gave " +
          values(once[t]) + (shared ? " one time and " : " on one fresh instance and ") + values(again[t]) +
          (shared ? " the next time (or reset() does not restore all of its state)" : " on another"));
    }
  }
}

}  // namespace

void check_python_environment(const ResolvedEnvironment& environment, const Demonstration& demo) {
  ConformanceOptions options;
  options.require_rendering = false;
  check_deterministic(environment, demo.horizon(), options.random_plans, options.seed);
  take_raised_python_error();  // nothing from an earlier call may be mistaken for this one's
  const ConformanceReport report = check_environment(environment.make, &demo, options);
  if (const ConformanceCheck* failure = report.first_failure()) {
    // The check failed because the Python code raised: the caller gets
    // their own exception, the check as a note on it.
    if (std::optional<nb::python_error> own = take_raised_python_error()) {
      nb::handle exception = own->value();
      if (nb::hasattr(exception, "add_note")) {
        exception.attr("add_note")("plots: raised during the environment contract's check '" + failure->name + "'");
      }
      throw *own;
    }
    throw EnvironmentContractError("python environment " + environment.python_source->label() + " fails the check '" +
                                   failure->name + "': " + failure->problem);
  }
}

namespace {

// An environment written in Python is checked in a child process unless
// `isolate` says otherwise (a registered one in this process unless it says
// so): its segfault (a C extension's), abort or hang is then the failure of
// the check that was running, naming the signal, the call and the actions,
// and this interpreter goes on. The child is a fork of this one, so it
// runs the same Python objects; it holds the GIL the caller holds.
ConformanceReport check(const nb::handle& environment, const nb::handle& demo, std::size_t random_plans,
                        std::uint64_t seed, const std::optional<std::string>& environment_name,
                        std::optional<bool> isolate, double step_timeout) {
  if (!(step_timeout >= 0.0)) throw InputError("step_timeout must be a number of seconds >= 0 (0: no limit)");
  const ForgettingKeptPythonError forgetting;  // an exception the Python code raises is the failed check
  const ResolvedEnvironment resolved = resolve_environment(environment, environment_name);
  ConformanceOptions options;
  options.random_plans = random_plans;
  options.seed = seed;
  // Built-in and plugin environments draw their state; one written in
  // Python may (render()), registered by name or not.
  options.require_rendering = resolved.registered.has_value() && !registered_from_python(resolved.registered->name);
  IsolationOptions isolation;
  isolation.step_timeout_seconds = step_timeout;
  const bool in_child = isolate.value_or(!resolved.registered.has_value());
  const auto run = [&](const Demonstration* chosen) {
    return in_child ? check_environment_isolated(resolved.make, chosen, options, isolation)
                    : check_environment(resolved.make, chosen, options);
  };
  if (demo.is_none() && !resolved.registered) return run(nullptr);
  const Demonstration chosen = resolve_demo(resolved, demo);
  return run(&chosen);
}

}  // namespace

void init_conformance(nb::module_& m) {
  nb::class_<ConformanceCheck>(m, "ConformanceCheck", "One check of the environment contract and its outcome.")
      .def_ro("name", &ConformanceCheck::name, "What is checked, e.g. 'deterministic'.")
      .def_ro("passed", &ConformanceCheck::passed)
      .def_ro("problem", &ConformanceCheck::problem, "Why it failed (empty when it passed).")
      .def_ro("note", &ConformanceCheck::note,
              "What the check covered, when that needs saying (how far it followed the demonstration).")
      .def("__getstate__",
           [](const ConformanceCheck& c) { return std::make_tuple(c.name, c.passed, c.problem, c.note); })
      .def("__setstate__",
           [](ConformanceCheck& c, const std::tuple<std::string, bool, std::string, std::string>& state) {
             new (&c) ConformanceCheck{std::get<0>(state), std::get<1>(state), std::get<2>(state), std::get<3>(state)};
           })
      .def("__repr__", [](const ConformanceCheck& c) {
        return "<plots.ConformanceCheck '" + c.name + "': " + (c.passed ? "passed" : "failed: " + c.problem) + ">";
      });
  nb::class_<ConformanceReport>(m, "ConformanceReport", "The environment contract's checks and their outcomes.")
      .def_ro("checks", &ConformanceReport::checks)
      .def_prop_ro("passed", &ConformanceReport::passed)
      .def("text", &ConformanceReport::text)
      .def("__bool__", &ConformanceReport::passed)
      .def("__getstate__", [](const ConformanceReport& r) { return std::make_tuple(r.checks); })
      .def("__setstate__", [](ConformanceReport& r, const std::tuple<std::vector<ConformanceCheck>>& state) {
        new (&r) ConformanceReport{std::get<0>(state)};
      });
  m.def("check", &check, "environment"_a, "demo"_a = nb::none(), "random_plans"_a = 5, "seed"_a = 1,
        "environment_name"_a = nb::none(), "isolate"_a = nb::none(),
        "step_timeout"_a = kDefaultStepTimeoutSeconds,
        "Runs the environment contract's checks (plots-run --check) on a registered environment or one written "
        "in Python; with a demo (a registered environment's own by default), also that it fits. An environment "
        "written in Python is checked in a child process (isolate=None or True; False: in this one), so that its "
        "crash or hang (one call longer than step_timeout seconds; 0: no limit) is a failed check, not the end "
        "of this interpreter.");
}

}  // namespace plots::python

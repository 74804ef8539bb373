// Learning from Python: plots.learn on a registered environment (either
// kind) or one written in Python, run with the GIL released under the C++
// EpisodeRunner, which counts the episodes and steps; plots.StopToken; the
// results (plots.LearnResult, plots.ContinuousLearnResult).
#include <nanobind/stl/map.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <chrono>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

#include "bindings.h"
#include "plots/continuous/runner.h"
#include "plots/episode_runner.h"
#include "plots/run_report.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace plots::python {

namespace {

// Runs `learn` with the GIL released. The runner's progress callback (on
// the learning thread, every 100 ms) takes the GIL to call the user's
// `progress` with the counts so far and to look for a pending signal: Ctrl-C
// (or an exception `progress` raises) sets the stop token, and once the
// runner has returned the call raises KeyboardInterrupt (or that exception).
template <class Learn>
auto run_without_gil(RunnerOptions& options, StopToken* user_stop, const nb::object& progress, Learn&& learn) {
  StopToken own_stop;
  StopToken* stop = user_stop ? user_stop : &own_stop;
  options.stop = stop;
  std::optional<nb::python_error> raised;
  options.progress_interval = std::chrono::milliseconds(100);
  options.on_progress = [stop, &progress, &raised](const LearnProgress& at) {
    nb::gil_scoped_acquire gil;
    if (raised) return;
    try {
      if (!progress.is_none()) {
        nb::dict counts;
        counts["episodes"] = at.episodes;
        counts["steps"] = at.steps;
        counts["longest_matched"] = at.longest_matched;
        counts["horizon"] = at.horizon;
        counts["wall_seconds"] = at.wall_seconds;
        progress(counts);
      }
      if (PyErr_CheckSignals() != 0) throw nb::python_error();
    } catch (nb::python_error& error) {
      raised.emplace(std::move(error));
      stop->request_stop();
    }
  };
  take_raised_python_error();  // nothing from an earlier call may be mistaken for this one's
  try {
    auto result = [&] {
      nb::gil_scoped_release release;
      return learn(options);
    }();
    if (raised) throw std::move(*raised);
    return result;
  } catch (const EnvironmentContractError& error) {
    // A Python environment raised: the caller gets their own exception, the
    // runner's context (episode, step, actions) as a note on it.
    std::optional<nb::python_error> own = take_raised_python_error();
    if (!own) throw;
    nb::handle exception = own->value();
    // The runner's message ends with the exception's own text (here the
    // whole traceback): the note keeps the context before it.
    std::string context = error.what();
    if (const auto threw = context.find(" threw: "); threw != std::string::npos) {
      context = context.substr(0, threw) + " raised this exception";
    }
    if (nb::hasattr(exception, "add_note")) exception.attr("add_note")("plots: " + context);
    throw *own;
  }
}

RunnerOptions runner_options(std::uint64_t seed, std::uint64_t max_episodes, bool record_curve) {
  RunnerOptions options;
  options.seed = seed;
  options.max_episodes = max_episodes;
  options.record_curve = record_curve;
  return options;
}

ContinuousLearnResult learn_continuous(const std::string& spec, const std::string& agent_spec, const nb::handle& demo,
                                       std::optional<double> tolerance, std::uint64_t seed,
                                       std::uint64_t max_episodes, bool record_curve, StopToken* stop,
                                       const nb::object& progress) {
  const ContinuousSection& section = continuous_section(module_registry());
  const ContinuousEnvironmentEntry& entry = continuous_entry(spec);
  const ContinuousAgentChoice agent = section.choose_agent(agent_spec);
  ContinuousDemonstration chosen;
  if (demo.is_none()) {
    chosen = section.default_demo(entry.name);
  } else if (nb::isinstance<ContinuousDemonstration>(demo)) {
    chosen = nb::cast<ContinuousDemonstration>(demo);
  } else {
    chosen = load_continuous_demonstration(nb::cast<std::string>(nb::str(demo)));
  }
  if (chosen.environment != entry.name) {
    throw InputError(chosen.source + ": field 'environment' is '" + chosen.environment + "' but the environment is '" +
                     entry.name + "'");
  }
  if (tolerance) {
    check_tolerance(*tolerance, "tolerance");
    chosen.tolerance = *tolerance;
  }
  RunnerOptions options = runner_options(seed, max_episodes, record_curve);
  auto learner = agent.make();
  ContinuousLearnResult result = run_without_gil(options, stop, progress, [&](RunnerOptions& with_progress) {
    ContinuousEpisodeRunner runner(entry.make, std::move(chosen), with_progress);
    return runner.learn(*learner, agent.name);
  });
  result.agent_parameters = agent.parameters;
  return result;
}

nb::object learn(const nb::handle& environment, const std::string& agent_spec, const nb::handle& demo,
                 std::uint64_t seed, std::uint64_t max_episodes, bool check, bool record_curve,
                 std::optional<double> tolerance, StopToken* stop, const nb::object& progress) {
  if (auto spec = spec_of(environment); spec && is_continuous_environment(*spec)) {
    const std::string agent = agent_spec.empty() ? "cobyla-sketch" : agent_spec;
    return nb::cast(learn_continuous(*spec, agent, demo, tolerance, seed, max_episodes, record_curve, stop, progress));
  }
  if (tolerance) throw InputError("tolerance: only continuous environments match within a tolerance");
  const ResolvedEnvironment resolved = resolve_environment(environment);
  const AgentChoice agent = module_registry().choose_agent(agent_spec.empty() ? "sketch" : agent_spec);
  Demonstration chosen = resolve_demo(resolved, demo);
  if (resolved.python_source && check) check_python_environment(resolved, chosen);
  RunnerOptions options = runner_options(seed, max_episodes, record_curve);
  auto learner = agent.make();
  LearnResult result = run_without_gil(options, stop, progress, [&](RunnerOptions& with_progress) {
    EpisodeRunner runner(resolved.make, std::move(chosen), with_progress);
    return runner.learn(*learner, agent.name);
  });
  if (resolved.registered) result.environment_parameters = resolved.registered->parameters;
  result.agent_parameters = agent.parameters;
  return nb::cast(std::move(result));
}

}  // namespace

void init_learning(nb::module_& m) {
  nb::class_<StopToken>(m, "StopToken",
                        "Asks a running learn() to end after the current episode (outcome 'stopped'); safe to set "
                        "from another thread.")
      .def(nb::init<>())
      .def("request_stop", &StopToken::request_stop)
      .def_prop_ro("stop_requested", &StopToken::stop_requested);

  auto bind_report = [](auto& cls) {
    using Result = typename std::remove_reference_t<decltype(cls)>::Type;
    cls.def_prop_ro("outcome", [](const Result& r) { return outcome_id(r.outcome); },
                    "'learned', 'budget_exhausted', 'no_plan_exists', 'gave_up' or 'stopped'.")
        .def_prop_ro("learned", &Result::learned)
        .def_prop_ro("environment", [](const Result& r) { return r.environment; })
        .def_prop_ro("agent", [](const Result& r) { return r.agent; })
        .def_prop_ro("seed", [](const Result& r) { return r.seed; })
        .def_prop_ro("max_episodes", [](const Result& r) { return r.max_episodes; })
        .def_prop_ro("horizon", [](const Result& r) { return r.horizon; })
        .def_prop_ro("episodes", [](const Result& r) { return r.episodes; }, "Episodes (resets) the runner counted.")
        .def_prop_ro("steps", [](const Result& r) { return r.steps; }, "Environment steps, the final replay included.")
        .def_prop_ro("backtracks", [](const Result& r) { return r.backtracks; })
        .def_prop_ro("agent_stats", [](const Result& r) { return r.agent_stats; })
        .def_prop_ro("wall_seconds", [](const Result& r) { return r.wall_seconds; })
        .def_prop_ro("matched_per_episode", [](const Result& r) { return r.matched_per_episode; })
        .def_prop_ro("demo_source", [](const Result& r) { return r.demo_source; })
        .def_prop_ro("demo_sha256", [](const Result& r) { return r.demo_sha256; })
        .def_prop_ro("environment_parameters", [](const Result& r) { return parameters_to_python(r.environment_parameters); })
        .def_prop_ro("agent_parameters", [](const Result& r) { return parameters_to_python(r.agent_parameters); })
        .def("to_json", [](const Result& r, bool with_curve) { return to_json(r, JsonOptions{with_curve, false}); },
             "with_curve"_a = false, "The result as plots-run --json writes it.");
  };
  nb::class_<LearnResult> learn_result(m, "LearnResult", "What a discrete learning run gave.");
  bind_report(learn_result);
  learn_result.def_ro("plan", &LearnResult::plan, "The verified plan when learned, else the longest matched prefix.")
      .def_ro("plan_names", &LearnResult::plan_names)
      .def_ro("action_names", &LearnResult::action_names)
      .def("__repr__", [](const LearnResult& r) {
        return "<plots.LearnResult " + r.environment + " / " + r.agent + ": " + outcome_id(r.outcome) + " in " +
               std::to_string(r.episodes) + " episodes>";
      });
  nb::class_<ContinuousLearnResult> continuous_result(m, "ContinuousLearnResult",
                                                      "What a continuous learning run gave.");
  bind_report(continuous_result);
  continuous_result.def_ro("tolerance", &ContinuousLearnResult::tolerance)
      .def_ro("action_names", &ContinuousLearnResult::action_names)
      .def_prop_ro("plan", [](const ContinuousLearnResult& r) { return to_rows(r.plan); })
      .def_prop_ro("observations", [](const ContinuousLearnResult& r) { return to_rows(r.observations); })
      .def_ro("distances", &ContinuousLearnResult::distances)
      .def_ro("episodes_per_step", &ContinuousLearnResult::episodes_per_step);

  m.def("learn", &learn, "environment"_a, "agent"_a = "", "demo"_a = nb::none(), "seed"_a = 1,
        "max_episodes"_a = 100000, "check"_a = true, "record_curve"_a = false, "tolerance"_a = nb::none(),
        "stop"_a = nb::none(), "progress"_a = nb::none(),
        "Learns a plan that reproduces the demonstration and returns the run's result.\n\n"
        "environment: a registered spec ('island', 'chain(horizon=9,actions=3)'), a plots.Environment, a plots "
        "Gymnasium environment (its spec is used), or an environment written in Python: a class (called for "
        "each fresh instance) or an instance with num_actions, reset() and step(action) returning a sequence of "
        "integers, optionally observation_size, action_names and render(). agent: a registered agent spec "
        "('sketch' by default; 'cobyla-sketch' for a continuous environment). demo: a Demonstration or a file; "
        "by default the registered environment's. check: run the environment contract's checks on a Python "
        "environment first (ContractError naming the failed one). tolerance: a continuous demo's, overridden. "
        "stop: a StopToken another thread may set. progress: called about every 100 ms with a dict of "
        "episodes, steps, longest_matched, horizon, wall_seconds. Learning runs with the GIL released; Ctrl-C "
        "stops it and raises KeyboardInterrupt.");
}

}  // namespace plots::python

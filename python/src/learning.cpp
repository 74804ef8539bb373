// Learning from Python: plots.learn on a registered environment (either
// kind) or one written in Python, run with the GIL released under the C++
// EpisodeRunner, which counts the episodes and steps; plots.StopToken; the
// results (plots.LearnResult, plots.ContinuousLearnResult).
#include <nanobind/stl/map.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

#include "bindings.h"
#include "python_agent.h"
#include "python_continuous_environment.h"
#include "plots/continuous/runner.h"
#include "plots/episode_runner.h"
#include "plots/learn.h"
#include "plots/continuous/learn.h"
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
  } catch (nb::python_error&) {
    // The Python exception reached here as itself (a runner that does not
    // wrap it): the copy kept for take_raised_python_error() would keep its
    // traceback, and every object its frames hold, alive until exit.
    take_raised_python_error();
    throw;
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

// A demo argument plots::learn takes as it is: none (the environment's own)
// or a file's path.
std::optional<std::string> demo_file_of(const nb::handle& demo) {
  if (demo.is_none()) return std::string();
  if (nb::isinstance<nb::str>(demo) || nb::hasattr(demo, "__fspath__")) return nb::cast<std::string>(nb::str(demo));
  return std::nullopt;
}

// A registered environment spec with a registered agent (or none) and a
// demo file (or none) is plots-run's case: plots::learn runs it, as for
// plots-run and plots-bench. Returns nullopt for anything else (a Python
// environment or agent, a demonstration object, a name given in place of
// the environment's), which the callers run themselves.
template <class Run>
std::optional<Run> learn_registered(const std::optional<std::string>& spec, const nb::handle& agent,
                                    const nb::handle& demo, std::optional<double> tolerance, std::uint64_t seed,
                                    std::uint64_t max_episodes, bool record_curve, StopToken* stop,
                                    const nb::object& progress, const std::optional<std::string>& environment_name) {
  const std::optional<std::string> demo_file = demo_file_of(demo);
  if (!spec || environment_name || !demo_file || !(agent.is_none() || nb::isinstance<nb::str>(agent))) return std::nullopt;
  LearnRequest request;
  request.environment = *spec;
  if (!agent.is_none()) request.agent = nb::cast<std::string>(agent);
  request.demo_file = *demo_file;
  request.tolerance = tolerance;
  request.environment_role = "the environment";
  RunnerOptions options = runner_options(seed, max_episodes, record_curve);
  std::unique_ptr<LearnedRun> run = run_without_gil(options, stop, progress, [&](RunnerOptions& with_progress) {
    request.runner = with_progress;
    return learn(module_registry(), request);
  });
  return std::move(dynamic_cast<Run&>(*run));
}

// `environment`: a registered continuous spec, or a continuous environment
// written in Python (python_continuous_environment.h), which the same
// ContinuousEpisodeRunner drives and counts.
ContinuousLearnResult learn_continuous(const nb::handle& environment, const std::string& agent_spec,
                                       const nb::handle& demo, std::optional<double> tolerance, std::uint64_t seed,
                                       std::uint64_t max_episodes, bool record_curve, StopToken* stop,
                                       const nb::object& progress, const std::optional<std::string>& environment_name) {
  if (tolerance) check_tolerance(*tolerance, "tolerance");
  const std::optional<std::string> spec =
      nb::isinstance<nb::str>(environment) ? std::optional<std::string>(nb::cast<std::string>(environment)) : std::nullopt;
  const nb::object named = agent_spec.empty() ? nb::object(nb::none()) : nb::object(nb::str(agent_spec.c_str()));
  if (auto run = learn_registered<ContinuousRun>(spec, named, demo, tolerance, seed, max_episodes, record_curve, stop,
                                                 progress, environment_name)) {
    return std::move(run->result);
  }
  const ContinuousSection& section = continuous_section(module_registry());
  const ResolvedContinuousEnvironment resolved = resolve_continuous_environment(environment, environment_name);
  // An empty spec is the default for what the demo carries
  // (plots::default_agent_for), as plots-run chooses it; a named agent is
  // checked before the demo is read.
  std::optional<ContinuousAgentChoice> named_agent;
  if (!agent_spec.empty()) named_agent = section.choose_agent(agent_spec);
  ContinuousDemonstration chosen = resolve_continuous_demo(resolved, demo);
  const ContinuousAgentChoice agent = named_agent ? *named_agent : section.choose_agent(default_agent_for(chosen));
  if (tolerance) {
    check_tolerance(*tolerance, "tolerance");
    chosen.tolerance = *tolerance;
  }
  RunnerOptions options = runner_options(seed, max_episodes, record_curve);
  auto learner = agent.make();
  ContinuousLearnResult result = run_without_gil(options, stop, progress, [&](RunnerOptions& with_progress) {
    ContinuousEpisodeRunner runner(resolved.make, std::move(chosen), with_progress);
    return runner.learn(*learner, agent.name);
  });
  if (resolved.registered) result.environment_parameters = resolved.registered->parameters;
  result.agent_parameters = agent.parameters;
  return result;
}

// `agent`: a registered agent spec (str), an agent written in Python
// (python_agent.h), which the same EpisodeRunner drives, or None: the
// default for the demonstration, chosen as plots-run chooses it
// (plots::default_agent_for), once the demo is read. A named agent is
// chosen first, so that a typo fails before the demo is read.
LearnResult learn(const nb::handle& environment, const nb::handle& agent, const nb::handle& demo,
                  std::uint64_t seed, std::uint64_t max_episodes, bool check, bool record_curve, StopToken* stop,
                  const nb::object& progress, const std::optional<std::string>& environment_name) {
  if (auto run = learn_registered<DiscreteRun>(spec_of(environment), agent, demo, std::nullopt, seed, max_episodes,
                                               record_curve, stop, progress, environment_name)) {
    return std::move(run->result);
  }
  const ResolvedEnvironment resolved = resolve_environment(environment, environment_name);
  std::optional<AgentChoice> registered;
  std::unique_ptr<Agent> learner;
  std::string agent_name;
  if (nb::isinstance<nb::str>(agent)) {
    registered = module_registry().choose_agent(nb::cast<std::string>(agent));
  } else if (!agent.is_none()) {
    auto python_agent = std::make_unique<PythonAgent>(nb::borrow<nb::object>(agent));
    agent_name = python_agent->name();
    learner = std::move(python_agent);
  }
  Demonstration chosen = resolve_demo(resolved, demo);
  if (agent.is_none()) registered = module_registry().choose_agent(default_agent_for(chosen));
  if (registered) {
    learner = registered->make();
    agent_name = registered->name;
  }
  if (resolved.python_source && check) check_python_environment(resolved, chosen);
  RunnerOptions options = runner_options(seed, max_episodes, record_curve);
  LearnResult result = run_without_gil(options, stop, progress, [&](RunnerOptions& with_progress) {
    EpisodeRunner runner(resolved.make, std::move(chosen), with_progress);
    return runner.learn(*learner, agent_name);
  });
  if (resolved.registered) result.environment_parameters = resolved.registered->parameters;
  if (registered) result.agent_parameters = registered->parameters;
  return result;
}

// --- pickling: a result is its fields, as a tuple ---

// Parameters as (name, type, value, given) tuples: the type is the variant's
// alternative, which a Python int alone does not tell (int64 or uint64);
// `given` keeps the spec the result reports (NAME(key=value) of the given
// ones).
nb::list parameters_state(const Parameters& parameters) {
  nb::list state;
  for (const auto& [name, value] : parameters.values()) {
    state.append(nb::make_tuple(name, value.index(), std::visit([](const auto& held) { return nb::cast(held); }, value),
                                parameters.given(name)));
  }
  return state;
}

// Parameters are built only from specs: each value becomes the default of
// a spec of its own type, and a given one is given again as its text
// (format_value reads back to the same value).
Parameters parameters_from_state(const nb::handle& state) {
  ParameterSpecs specs;
  std::vector<std::pair<std::string, std::string>> given;
  for (nb::handle item : state) {
    const auto fields = nb::cast<nb::tuple>(item);
    ParameterSpec spec;
    spec.name = nb::cast<std::string>(fields[0]);
    const auto type = nb::cast<std::size_t>(fields[1]);
    spec.type = static_cast<ParameterType>(type);
    switch (type) {
      case 0: spec.default_value = nb::cast<std::int64_t>(fields[2]); break;
      case 1: spec.default_value = nb::cast<std::uint64_t>(fields[2]); break;
      case 2: spec.default_value = nb::cast<double>(fields[2]); break;
      case 3: spec.default_value = nb::cast<bool>(fields[2]); break;
      case 4: spec.default_value = nb::cast<std::string>(fields[2]); break;
      default: throw InputError("a pickled result has a parameter of unknown type " + std::to_string(type));
    }
    if (fields.size() > 3 && nb::cast<bool>(fields[3])) given.emplace_back(spec.name, format_value(spec.default_value));
    specs.push_back(std::move(spec));
  }
  return resolve_parameters(specs, given, "a pickled result");
}

nb::tuple report_state(const RunReport& r) {
  return nb::make_tuple(static_cast<int>(r.outcome), r.environment, r.agent, r.seed, r.max_episodes, r.horizon,
                        r.episodes, r.steps, r.simulator_steps, r.backtracks, r.agent_stats, r.wall_seconds,
                        r.matched_per_episode, r.demo_source, r.demo_sha256, parameters_state(r.environment_parameters),
                        parameters_state(r.agent_parameters));
}

constexpr std::size_t kReportStateSize = 17;

void restore_report(RunReport& r, const nb::tuple& state) {
  if (state.size() < kReportStateSize) throw InputError("a pickled result holds too few fields");
  r.outcome = static_cast<Outcome>(nb::cast<int>(state[0]));
  r.environment = nb::cast<std::string>(state[1]);
  r.agent = nb::cast<std::string>(state[2]);
  r.seed = nb::cast<std::uint64_t>(state[3]);
  r.max_episodes = nb::cast<std::uint64_t>(state[4]);
  r.horizon = nb::cast<std::size_t>(state[5]);
  r.episodes = nb::cast<std::uint64_t>(state[6]);
  r.steps = nb::cast<std::uint64_t>(state[7]);
  r.simulator_steps = nb::cast<std::uint64_t>(state[8]);
  r.backtracks = nb::cast<long long>(state[9]);
  r.agent_stats = nb::cast<AgentStats>(state[10]);
  r.wall_seconds = nb::cast<double>(state[11]);
  r.matched_per_episode = nb::cast<std::vector<std::uint32_t>>(state[12]);
  r.demo_source = nb::cast<std::string>(state[13]);
  r.demo_sha256 = nb::cast<std::string>(state[14]);
  r.environment_parameters = parameters_from_state(state[15]);
  r.agent_parameters = parameters_from_state(state[16]);
}

std::vector<std::vector<double>> rows_state(const std::vector<Eigen::VectorXd>& vectors) { return to_rows(vectors); }

std::vector<Eigen::VectorXd> rows_from_state(const nb::handle& rows) {
  std::vector<Eigen::VectorXd> vectors;
  for (const auto& row : nb::cast<std::vector<std::vector<double>>>(rows)) vectors.push_back(to_eigen(row));
  return vectors;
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
        .def_prop_ro("simulator_steps", [](const Result& r) { return r.simulator_steps; },
                     "Steps the simulator really executed (prefixes restored from a snapshot are not executed): "
                     "compute, beside the paper's count `steps`.")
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
      .def("__getstate__", [](const LearnResult& r) {
        return nb::make_tuple(report_state(r), r.action_names, r.plan, r.plan_names);
      })
      .def("__setstate__", [](LearnResult& r, const nb::tuple& state) {
        new (&r) LearnResult();
        restore_report(r, nb::cast<nb::tuple>(state[0]));
        r.action_names = nb::cast<std::vector<std::string>>(state[1]);
        r.plan = nb::cast<std::vector<Action>>(state[2]);
        r.plan_names = nb::cast<std::vector<std::string>>(state[3]);
      })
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
      .def_ro("episodes_per_step", &ContinuousLearnResult::episodes_per_step)
      .def("__getstate__", [](const ContinuousLearnResult& r) {
        return nb::make_tuple(report_state(r), r.tolerance, r.action_names, rows_state(r.plan),
                              rows_state(r.observations), r.distances, r.episodes_per_step);
      })
      .def("__setstate__", [](ContinuousLearnResult& r, const nb::tuple& state) {
        new (&r) ContinuousLearnResult();
        restore_report(r, nb::cast<nb::tuple>(state[0]));
        r.tolerance = nb::cast<double>(state[1]);
        r.action_names = nb::cast<std::vector<std::string>>(state[2]);
        r.plan = rows_from_state(state[3]);
        r.observations = rows_from_state(state[4]);
        r.distances = nb::cast<std::vector<double>>(state[5]);
        r.episodes_per_step = nb::cast<std::vector<std::uint64_t>>(state[6]);
      })
      .def("__repr__", [](const ContinuousLearnResult& r) {
        return "<plots.ContinuousLearnResult " + r.environment + " / " + r.agent + ": " + outcome_id(r.outcome) +
               " in " + std::to_string(r.episodes) + " episodes>";
      });

  // The engines under plots.learn (python/plots/_api.py), which checks the
  // arguments, chooses the kind and adapts Gymnasium environments.
  m.def("learn", &learn, "environment"_a, "agent"_a.none(), "demo"_a.none(), "seed"_a, "max_episodes"_a, "check"_a,
        "record_curve"_a, "stop"_a.none(), "progress"_a.none(), "environment_name"_a.none(),
        "plots.learn on a discrete environment: a registered spec, a plots.Environment, an object with plots_spec, "
        "or an environment written in Python (with check, the contract's checks run on it first).");
  m.def("learn_continuous", &learn_continuous, "environment"_a, "agent"_a, "demo"_a.none(), "tolerance"_a.none(),
        "seed"_a, "max_episodes"_a, "record_curve"_a, "stop"_a.none(), "progress"_a.none(),
        "environment_name"_a.none(),
        "plots.learn on a continuous environment: a registered spec or one written in Python.");
}

}  // namespace plots::python

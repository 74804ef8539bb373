// plots._core: the C++ library bound to Python with nanobind. The Python
// package (python/plots/__init__.py) re-exports it and adds what is Python's
// own (the Gymnasium environments, sweeps over a concurrent.futures
// executor). Conventions kept from the library: errors arrive as the
// library's exception types (plots.InputError is also a ValueError,
// plots.ContractError a RuntimeError, plots.ActionOutOfRange an IndexError);
// learning runs with the GIL released, so Python threads can run learners in
// parallel; episodes and steps are counted by the C++ EpisodeRunner alone,
// also for an environment written in Python.
#include <nanobind/nanobind.h>
#include <nanobind/stl/map.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/shared_ptr.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "plots/benchmark.h"
#include "plots/conformance.h"
#include "plots/continuous/registry.h"
#include "plots/continuous/runner.h"
#include "plots/episode_runner.h"
#include "plots/plugin.h"
#include "plots/registry.h"
#include "plots/version.h"
#include "python_environment.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace plots::python {

namespace {

// --- the registry ----------------------------------------------------------

// The module's registry: the built-in entries of both libraries, plus every
// plugin load_plugin() added. Plugins are loaded under the GIL; runs read it.
Registry& module_registry() {
  static Registry registry = builtin_with_continuous();
  return registry;
}

std::vector<std::string>& loaded_plugins() {
  static std::vector<std::string> paths;
  return paths;
}

nb::object parameter_to_python(const ParameterValue& value) {
  return std::visit([](const auto& held) -> nb::object { return nb::cast(held); }, value);
}

nb::dict parameters_to_python(const Parameters& parameters) {
  nb::dict values;
  for (const auto& [name, value] : parameters.values()) values[name.c_str()] = parameter_to_python(value);
  return values;
}

nb::list parameter_specs_to_python(const ParameterSpecs& specs) {
  nb::list list;
  for (const ParameterSpec& spec : specs) {
    nb::dict entry;
    entry["name"] = spec.name;
    entry["type"] = type_name(spec.type);
    entry["default"] = parameter_to_python(spec.default_value);
    entry["description"] = spec.description;
    list.append(entry);
  }
  return list;
}

// What tools list about an environment, for the Gymnasium registration and
// for people.
nb::dict environment_info(const std::string& name) {
  const Registry& registry = module_registry();
  const auto kind = registry.environment_kind(name);
  nb::dict info;
  info["name"] = name;
  if (kind && *kind == ContinuousSection::kKind) {
    const ContinuousEnvironmentEntry& entry = continuous_section(registry).environment(name);
    info["kind"] = ContinuousSection::kKind;
    info["description"] = entry.description;
    info["parameters"] = nb::list();
    info["is_fixture"] = false;
    return info;
  }
  const EnvironmentEntry& entry = registry.environment(name);
  info["kind"] = Registry::kDiscrete;
  info["description"] = entry.description;
  info["parameters"] = parameter_specs_to_python(entry.parameters);
  info["is_fixture"] = entry.is_fixture;
  return info;
}

nb::dict agent_info(const std::string& name) {
  const Registry& registry = module_registry();
  const auto kind = registry.agent_kind(name);
  const bool continuous = kind && *kind == ContinuousSection::kKind;
  const AgentNeeds needs = continuous ? continuous_section(registry).agent(name).needs : registry.agent(name).needs;
  nb::dict info;
  info["name"] = name;
  info["kind"] = continuous ? ContinuousSection::kKind : Registry::kDiscrete;
  info["description"] = continuous ? continuous_section(registry).agent(name).description : registry.agent(name).description;
  info["parameters"] = parameter_specs_to_python(continuous ? continuous_section(registry).agent(name).parameters
                                                            : registry.agent(name).parameters);
  info["needs_sketch"] = needs.sketch;
  info["needs_alignment"] = needs.alignment;
  return info;
}

bool is_continuous_environment(const std::string& spec) {
  const auto kind = module_registry().environment_kind(parse_spec(spec, "environment").name);
  return kind && *kind == ContinuousSection::kKind;
}

// --- environments from the registry ---------------------------------------

// A registered discrete environment, for Python to step (the Gymnasium
// environments wrap it). Steps here are the user's, not a learning run's.
class RegisteredEnvironment {
 public:
  explicit RegisteredEnvironment(const std::string& spec)
      : choice_(module_registry().choose_environment(spec)), environment_(choice_.make()) {}

  const std::string& name() const { return choice_.name; }
  std::string spec() const { return choice_.spec(); }
  int num_actions() const { return environment_->num_actions(); }
  std::size_t observation_size() const { return environment_->observation_size(); }
  std::vector<std::string> action_names() const {
    std::vector<std::string> names;
    for (Action a = 0; a < environment_->num_actions(); ++a) names.push_back(environment_->action_name(a));
    return names;
  }
  Observation reset() { return environment_->reset(); }
  Observation step(Action action) { return environment_->step(action); }
  std::string render() const { return environment_->render(); }
  Demonstration demonstration() const { return choice_.demo(); }
  const EnvironmentChoice& choice() const { return choice_; }

 private:
  EnvironmentChoice choice_;
  std::unique_ptr<Environment> environment_;
};

std::vector<double> to_vector(const Eigen::VectorXd& values) { return {values.data(), values.data() + values.size()}; }

// A list of real vectors (a continuous demo's observations, a plan) as rows.
template <class Vectors>
std::vector<std::vector<double>> to_rows(const Vectors& vectors) {
  std::vector<std::vector<double>> rows;
  for (const auto& vector : vectors) rows.push_back(to_vector(vector));
  return rows;
}

Eigen::VectorXd to_eigen(const std::vector<double>& values) {
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

const ContinuousEnvironmentEntry& continuous_entry(const std::string& spec) {
  const ParsedSpec parsed = parse_spec(spec, "environment");
  if (!parsed.arguments.empty()) throw InputError("environment '" + parsed.name + "' takes no parameters");
  return continuous_section(module_registry()).environment(parsed.name);
}

class RegisteredContinuousEnvironment {
 public:
  explicit RegisteredContinuousEnvironment(const std::string& spec)
      : entry_(continuous_entry(spec)), environment_(entry_.make()) {}

  const std::string& name() const { return entry_.name; }
  std::vector<double> action_lower() const { return to_vector(environment_->action_bounds().lower); }
  std::vector<double> action_upper() const { return to_vector(environment_->action_bounds().upper); }
  std::vector<std::string> action_names() const {
    std::vector<std::string> names;
    for (std::size_t i = 0; i < environment_->action_dimension(); ++i) names.push_back(environment_->action_component_name(i));
    return names;
  }
  std::size_t observation_dimension() const { return environment_->observation_dimension(); }
  std::vector<double> reset() { return to_vector(environment_->reset()); }
  std::vector<double> step(const std::vector<double>& action) { return to_vector(environment_->step(to_eigen(action))); }
  std::string render() const { return environment_->render(); }
  ContinuousDemonstration demonstration() const { return continuous_section(module_registry()).default_demo(entry_.name); }

 private:
  const ContinuousEnvironmentEntry& entry_;
  std::unique_ptr<ContinuousEnvironment> environment_;
};

// --- choosing what a learning run uses --------------------------------------

// The environment a Python argument names: a spec string, a
// RegisteredEnvironment, an object carrying `plots_spec` (the Gymnasium
// environments), or an environment written in Python.
struct ResolvedEnvironment {
  std::optional<EnvironmentChoice> registered;  // empty for a Python environment
  std::shared_ptr<PythonEnvironmentSource> python_source;
  EnvironmentFactory make;
};

std::optional<std::string> spec_of(const nb::handle& environment) {
  if (nb::isinstance<nb::str>(environment)) return nb::cast<std::string>(environment);
  if (nb::isinstance<RegisteredEnvironment>(environment)) return nb::cast<RegisteredEnvironment&>(environment).spec();
  if (nb::hasattr(environment, "plots_spec")) return nb::cast<std::string>(environment.attr("plots_spec"));
  return std::nullopt;
}

std::string python_label(const nb::handle& environment) {
  nb::handle type = PyType_Check(environment.ptr()) ? environment : nb::handle(environment.type());
  if (nb::hasattr(type, "__name__")) return "'" + nb::cast<std::string>(type.attr("__name__")) + "'";
  return "'" + nb::cast<std::string>(nb::repr(environment)) + "'";
}

ResolvedEnvironment resolve_environment(const nb::handle& environment) {
  ResolvedEnvironment resolved;
  if (auto spec = spec_of(environment)) {
    resolved.registered = module_registry().choose_environment(*spec);
    resolved.make = resolved.registered->make;
    return resolved;
  }
  resolved.python_source =
      std::make_shared<PythonEnvironmentSource>(nb::borrow<nb::object>(environment), python_label(environment));
  resolved.make = PythonEnvironmentSource::factory(resolved.python_source);
  return resolved;
}

// The demonstration a run uses: `demo` (a Demonstration, or a file path), or
// the registered environment's own. A registered environment's run refuses
// a demo recorded in another environment, as plots-run does.
Demonstration resolve_demo(const ResolvedEnvironment& environment, const nb::handle& demo) {
  Demonstration chosen;
  if (demo.is_none()) {
    if (!environment.registered) {
      throw InputError("demo: an environment written in Python has no registered demonstration; pass demo= (a "
                       "plots.Demonstration or a file)");
    }
    chosen = environment.registered->demo();
  } else if (nb::isinstance<Demonstration>(demo)) {
    chosen = nb::cast<Demonstration>(demo);
  } else if (nb::isinstance<nb::str>(demo) || nb::hasattr(demo, "__fspath__")) {
    chosen = load_demonstration(nb::cast<std::string>(nb::str(demo)));
  } else {
    throw InputError("demo: expected a plots.Demonstration or a file path, got " +
                     nb::cast<std::string>(nb::repr(demo)));
  }
  if (environment.registered && chosen.environment != environment.registered->name) {
    throw InputError(chosen.source + ": field 'environment' is '" + chosen.environment + "' but the environment is '" +
                     environment.registered->name + "'");
  }
  return chosen;
}

// Raises ContractError naming the failed check when a Python environment
// breaks the contract the runner relies on (determinism, a reset that
// restores the state, observation lengths).
void check_python_environment(const ResolvedEnvironment& environment, const Demonstration& demo) {
  ConformanceOptions options;
  options.require_rendering = false;
  const ConformanceReport report = check_environment(environment.make, &demo, options);
  if (const ConformanceCheck* failure = report.first_failure()) {
    throw EnvironmentContractError("python environment " + environment.python_source->label() + " fails the check '" +
                                   failure->name + "': " + failure->problem);
  }
}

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

// Records a demonstration by running `plan` (or labelled `blocks`, which
// give the sketch and the alignment) on the environment.
Demonstration record(const nb::handle& environment, std::optional<std::vector<Action>> plan,
                     std::optional<std::vector<std::pair<std::string, std::vector<Action>>>> blocks,
                     std::optional<std::string> name, std::optional<std::vector<std::string>> sketch,
                     std::optional<std::vector<std::size_t>> alignment) {
  if (plan.has_value() == blocks.has_value()) throw InputError("record_demonstration: give exactly one of plan= and blocks=");
  const ResolvedEnvironment resolved = resolve_environment(environment);
  std::string environment_name;
  if (name) {
    environment_name = *name;
  } else if (resolved.registered) {
    environment_name = resolved.registered->name;
  } else {
    throw InputError("record_demonstration: name the environment (environment_name=) of a Python environment");
  }
  auto instance = resolved.make();
  if (blocks) {
    if (sketch || alignment) throw InputError("record_demonstration: blocks= give the sketch and alignment themselves");
    std::vector<ExpertBlock> expert;
    for (auto& [label, actions] : *blocks) expert.push_back({label, actions});
    return record_demonstration(environment_name, *instance, expert);
  }
  SketchAnnotation structure;
  structure.sketch = sketch;
  structure.alignment = alignment;
  return record_demonstration(environment_name, *instance, *plan, structure);
}

// A demonstration built from Python values, checked as a file would be.
Demonstration make_demonstration(const std::string& environment, const std::vector<std::vector<std::int32_t>>& observations,
                                 std::optional<std::vector<std::string>> sketch,
                                 std::optional<std::vector<std::size_t>> alignment, const std::string& source) {
  Demonstration demo;
  demo.environment = environment;
  for (const auto& observation : observations) demo.observations.push_back(observation);
  demo.structure.sketch = std::move(sketch);
  demo.structure.alignment = std::move(alignment);
  // Through the stored format, so the checks are the file reader's.
  Demonstration checked = parse_demonstration(demonstration_to_json(demo), source);
  checked.content_sha256.clear();
  checked.source = source;
  return checked;
}

// --- benchmarks ---------------------------------------------------------------

std::string record_line(const RunRecord& record, std::uint64_t max_episodes) {
  return run_record_json_line(record, max_episodes);
}

// The records' JSON lines (or, for a run that did not happen, nullopt and
// the reason), in job order.
using RecordOutcome = std::pair<std::optional<std::string>, std::optional<std::string>>;

RecordOutcome record_outcome(const RunRecord& record, std::uint64_t max_episodes) {
  if (!record.ran) return {std::nullopt, record.not_applicable.value_or("not run")};
  return {record_line(record, max_episodes), std::nullopt};
}

RecordOutcome bench_job(const std::string& environment, const std::string& agent, std::uint64_t seed,
                        std::uint64_t max_episodes) {
  BenchmarkOptions options;
  options.max_episodes = max_episodes;
  const BenchmarkJob job{environment, agent, seed};
  RunRecord record = [&] {
    nb::gil_scoped_release release;
    return run_benchmark_job(module_registry(), job, options);
  }();
  return record_outcome(record, max_episodes);
}

std::vector<RecordOutcome> bench_jobs(const std::vector<std::tuple<std::string, std::string, std::uint64_t>>& jobs,
                                      std::uint64_t max_episodes, unsigned threads) {
  BenchmarkOptions options;
  options.max_episodes = max_episodes;
  std::vector<BenchmarkJob> list;
  for (const auto& [environment, agent, seed] : jobs) list.push_back({environment, agent, seed});
  std::vector<RunRecord> records;
  {
    nb::gil_scoped_release release;
    records = run_benchmark(module_registry(), list, options, threads);
  }
  std::vector<RecordOutcome> outcomes;
  for (const RunRecord& record : records) outcomes.push_back(record_outcome(record, max_episodes));
  return outcomes;
}

// Exception types, made once at import: each is a plots.Error and the
// Python built-in its kind of failure is.
PyObject* g_error = nullptr;
PyObject* g_input_error = nullptr;
PyObject* g_contract_error = nullptr;
PyObject* g_action_out_of_range = nullptr;

PyObject* new_exception(nb::module_& module, const char* name, std::vector<PyObject*> bases, const char* doc) {
  nb::list base_list;
  for (PyObject* base : bases) base_list.append(nb::handle(base));
  const std::string qualified = std::string("plots.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, nb::tuple(base_list).ptr(), nullptr);
  if (!type) throw nb::python_error();
  module.attr(name) = nb::handle(type);
  return type;
}

}  // namespace

}  // namespace plots::python

NB_MODULE(_core, m) {
  using namespace plots;
  using namespace plots::python;
  m.doc() = "The plots C++ library (procedure learning from observation) bound with nanobind.";

  g_error = new_exception(m, "Error", {PyExc_RuntimeError}, "Base of every plots exception.");
  g_input_error = new_exception(m, "InputError", {g_error, PyExc_ValueError},
                                "Bad input: a malformed file, a demonstration that does not fit, an unknown name.");
  g_contract_error = new_exception(m, "ContractError", {g_error},
                                   "An environment broke its contract (not deterministic, a reset that leaks state, "
                                   "an observation of the wrong length).");
  g_action_out_of_range = new_exception(m, "ActionOutOfRange", {g_error, PyExc_IndexError},
                                        "An action outside the environment's range.");
  nb::register_exception_translator([](const std::exception_ptr& exception, void*) {
    try {
      std::rethrow_exception(exception);
    } catch (const InputError& error) {
      PyErr_SetString(g_input_error, error.what());
    } catch (const EnvironmentContractError& error) {
      PyErr_SetString(g_contract_error, error.what());
    } catch (const ActionOutOfRange& error) {
      PyErr_SetString(g_action_out_of_range, error.what());
    } catch (const Error& error) {
      PyErr_SetString(g_error, error.what());
    }
  });

  m.attr("__version__") = version();
  m.attr("git_commit") = git_commit();

  // --- the registry ---
  m.def("environments", [] { return module_registry().environment_names_of_kind(Registry::kDiscrete); },
        "Registered discrete environments (plugins included), sorted.");
  m.def("continuous_environments",
        [] { return module_registry().environment_names_of_kind(ContinuousSection::kKind); },
        "Registered continuous environments, sorted.");
  m.def("agents", [] { return module_registry().agent_names_of_kind(Registry::kDiscrete); },
        "Registered discrete agents, sorted.");
  m.def("continuous_agents", [] { return module_registry().agent_names_of_kind(ContinuousSection::kKind); },
        "Registered continuous agents, sorted.");
  m.def("environment_info", &environment_info, "name"_a,
        "A registered environment's kind, description, parameters (name, type, default, description) and whether "
        "it is a test fixture.");
  m.def("agent_info", &agent_info, "name"_a, "A registered agent's kind, description, parameters and needs.");
  m.def(
      "load_plugin",
      [](const std::string& path) {
        const PluginContext context = load_plugin(module_registry(), path);
        loaded_plugins().push_back(context.path);
        return context.path;
      },
      "path"_a,
      "Loads a plots plugin (a shared library built with PLOTS_PLUGIN) and adds its entries; returns the path "
      "loaded. Raises InputError for a file that is not a plugin of this ABI or a name already taken.");
  m.def("loaded_plugins", [] { return loaded_plugins(); }, "Paths of the plugins loaded so far, in order.");

  // --- demonstrations ---
  nb::class_<Demonstration>(m, "Demonstration",
                            "A demonstrated observation sequence (no actions), with an optional sketch and "
                            "alignment; stored as JSON (docs/demo-format.md).")
      .def(nb::new_(&make_demonstration), "environment"_a, "observations"_a, "sketch"_a = nb::none(),
           "alignment"_a = nb::none(), "source"_a = "<python>",
           "A demonstration from its observations (the initial one first), checked as a file would be.")
      .def_ro("environment", &Demonstration::environment)
      .def_prop_ro("observations", [](const Demonstration& demo) { return demo.observations; })
      .def_prop_ro("sketch", [](const Demonstration& demo) { return demo.structure.sketch; })
      .def_prop_ro("alignment", [](const Demonstration& demo) { return demo.structure.alignment; })
      .def_ro("source", &Demonstration::source)
      .def_prop_ro("horizon", &Demonstration::horizon, "Number of actions in the procedure.")
      .def_prop_ro("sha256", [](const Demonstration& demo) { return demonstration_sha256(demo); },
                   "The content hash results record (of the file read, or of the stored JSON).")
      .def("to_json", [](const Demonstration& demo) { return demonstration_to_json(demo); })
      .def("save", [](const Demonstration& demo, const std::string& path) { save_demonstration(demo, path); }, "path"_a,
           "Writes the stored JSON format, atomically.")
      .def_static("load", &load_demonstration, "path"_a, "Reads and checks a demonstration file.")
      .def_static("from_json", &parse_demonstration, "text"_a, "source"_a = "<python>")
      .def("__len__", [](const Demonstration& demo) { return demo.observations.size(); })
      .def("__repr__", [](const Demonstration& demo) {
        return "<plots.Demonstration of '" + demo.environment + "', H = " + std::to_string(demo.horizon()) + ", from " +
               demo.source + ">";
      });
  m.def("load_demonstration", &load_demonstration, "path"_a, "Reads and checks a demonstration file.");
  m.def("save_demonstration", &save_demonstration, "demo"_a, "path"_a, "Writes a demonstration file atomically.");
  m.def("record_demonstration", &record, "environment"_a, "plan"_a = nb::none(), "blocks"_a = nb::none(),
        "environment_name"_a = nb::none(), "sketch"_a = nb::none(), "alignment"_a = nb::none(),
        "Records a demonstration by running an expert plan (or labelled blocks of one, which give the sketch and "
        "the alignment) on an environment: a registered spec or one written in Python. Only the observations are "
        "kept.");
  m.def(
      "demonstration",
      [](const std::string& spec) { return module_registry().choose_environment(spec).demo(); }, "spec"_a,
      "The demonstration a registered environment's runs use: the committed one, or for parameters the one "
      "recorded from the domain's expert plan.");

  nb::class_<ContinuousDemonstration>(m, "ContinuousDemonstration",
                                      "A demonstrated sequence of real observations with the tolerance within which "
                                      "a step counts as reproduced (l2 distance).")
      .def_ro("environment", &ContinuousDemonstration::environment)
      .def_prop_ro("observations", [](const ContinuousDemonstration& demo) { return to_rows(demo.observations); })
      .def_rw("tolerance", &ContinuousDemonstration::tolerance)
      .def_prop_ro("sketch", [](const ContinuousDemonstration& demo) { return demo.structure.sketch; })
      .def_prop_ro("alignment", [](const ContinuousDemonstration& demo) { return demo.structure.alignment; })
      .def_ro("source", &ContinuousDemonstration::source)
      .def_prop_ro("horizon", &ContinuousDemonstration::horizon)
      .def("to_json", [](const ContinuousDemonstration& demo) { return continuous_demonstration_to_json(demo); })
      .def("save", [](const ContinuousDemonstration& demo, const std::string& path) {
        save_continuous_demonstration(demo, path);
      }, "path"_a)
      .def_static("load", &load_continuous_demonstration, "path"_a);

  // --- environments ---
  nb::class_<RegisteredEnvironment>(m, "Environment",
                                    "A registered discrete environment, chosen by a spec NAME or "
                                    "NAME(key=value,...). Stepping it is not a learning run.")
      .def(nb::init<const std::string&>(), "spec"_a)
      .def_prop_ro("name", &RegisteredEnvironment::name)
      .def_prop_ro("spec", &RegisteredEnvironment::spec, "The canonical spec.")
      .def_prop_ro("num_actions", &RegisteredEnvironment::num_actions)
      .def_prop_ro("observation_size", &RegisteredEnvironment::observation_size)
      .def_prop_ro("action_names", &RegisteredEnvironment::action_names)
      .def("reset", &RegisteredEnvironment::reset, "Restores the initial state; returns the initial observation.")
      .def("step", &RegisteredEnvironment::step, "action"_a,
           "Applies one action; returns the next observation. Raises ActionOutOfRange outside 0..num_actions-1.")
      .def("render", &RegisteredEnvironment::render, "A text picture of the current state.")
      .def("demonstration", &RegisteredEnvironment::demonstration, "The demonstration runs on this spec use.");

  nb::class_<RegisteredContinuousEnvironment>(m, "ContinuousEnvironment",
                                              "A registered continuous environment (real actions in a box).")
      .def(nb::init<const std::string&>(), "name"_a)
      .def_prop_ro("name", &RegisteredContinuousEnvironment::name)
      .def_prop_ro("action_lower", &RegisteredContinuousEnvironment::action_lower)
      .def_prop_ro("action_upper", &RegisteredContinuousEnvironment::action_upper)
      .def_prop_ro("action_names", &RegisteredContinuousEnvironment::action_names)
      .def_prop_ro("observation_dimension", &RegisteredContinuousEnvironment::observation_dimension)
      .def("reset", &RegisteredContinuousEnvironment::reset)
      .def("step", &RegisteredContinuousEnvironment::step, "action"_a,
           "Applies one action (a point of the box); raises ActionOutOfRange outside it.")
      .def("render", &RegisteredContinuousEnvironment::render)
      .def("demonstration", &RegisteredContinuousEnvironment::demonstration);

  // --- learning ---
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

  // --- benchmarks (the Python package's plots.bench builds on these) ---
  m.def(
      "benchmark_jobs",
      [](const std::vector<std::string>& environments, const std::vector<std::string>& agents,
         std::uint64_t first_seed, std::uint64_t seeds) {
        std::vector<std::tuple<std::string, std::string, std::uint64_t>> jobs;
        for (const BenchmarkJob& job : benchmark_jobs(environments, agents, first_seed, seeds)) {
          jobs.emplace_back(job.environment, job.agent, job.seed);
        }
        return jobs;
      },
      "environments"_a, "agents"_a, "first_seed"_a, "seeds"_a,
      "The (environment, agent, seed) jobs of a benchmark, environment-major, as plots-bench orders them.");
  m.def("bench_job", &bench_job, "environment"_a, "agent"_a, "seed"_a, "max_episodes"_a,
        "Runs one benchmark job; returns (JSON line as plots-bench --jsonl writes it, None) or (None, why it did "
        "not run).");
  m.def("bench_jobs", &bench_jobs, "jobs"_a, "max_episodes"_a, "threads"_a,
        "Runs benchmark jobs on the library's thread pool, GIL released; results in job order.");
  m.def("paper_environments", [] { return paper_environments(module_registry()); },
        "Environments with a row in the paper's Table 1, in row order.");
  m.def("benchmark_agents", [] { return benchmark_agents(module_registry()); },
        "Every discrete agent, the paper's columns first.");
  m.def("split_specs", &split_specs, "text"_a, "what"_a = "specs");
}

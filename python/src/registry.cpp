// The registry from Python: what is registered (both kinds, plugins
// included), each entry's description and parameters, and loading plugins.
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <algorithm>
#include <cctype>
#include <memory>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "bindings.h"
#include "plots/plugin.h"
#include "python_agent.h"
#include "python_continuous_environment.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace plots::python {

Registry& module_registry() {
  // Never destroyed: entries registered from Python hold Python objects,
  // which must not be released after the interpreter has finalized.
  static Registry& registry = *new Registry(builtin_with_continuous());
  return registry;
}

namespace {

std::vector<std::string>& loaded_plugins() {
  static std::vector<std::string> paths;
  return paths;
}

nb::object parameter_to_python(const ParameterValue& value) {
  return std::visit([](const auto& held) -> nb::object { return nb::cast(held); }, value);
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
    info["parameters"] = parameter_specs_to_python(entry.parameters);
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

const char* family_name(AgentFamily family) {
  switch (family) {
    case AgentFamily::plan_search: return "plan_search";
    case AgentFamily::model_based: return "model_based";
    case AgentFamily::policy_gradient: return "policy_gradient";
    case AgentFamily::other: return "other";
  }
  return "other";
}

// The information levels by the names Python gives them.
const char* reads_name(DemonstrationUse reads) {
  switch (reads) {
    case DemonstrationUse::observations: return "observations";
    case DemonstrationUse::sketch: return "sketch";
    case DemonstrationUse::alignment: return "alignment";
  }
  return "observations";
}

DemonstrationUse reads_of(const std::string& text, const std::string& what) {
  for (DemonstrationUse reads : {DemonstrationUse::observations, DemonstrationUse::sketch, DemonstrationUse::alignment}) {
    if (text == reads_name(reads)) return reads;
  }
  throw InputError(what + ": '" + text + "' is not one of 'observations', 'sketch', 'alignment'");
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
  if (!continuous) info["family"] = family_name(registry.agent(name).family);
  info["reads"] = reads_name(continuous ? continuous_section(registry).agent(name).reads : registry.agent(name).reads);
  return info;
}

// --- components written in Python, registered by name ---

// The Python objects the registry's entries from Python hold. The registry
// outlives the interpreter (it is never destroyed), so they are released
// at interpreter exit (release_python_entries, which plots.registration
// hands to atexit), while the GIL and the objects' modules still exist;
// an entry used after that says so.
std::vector<std::shared_ptr<nb::object>>& python_entry_objects() {
  static auto* objects = new std::vector<std::shared_ptr<nb::object>>();
  return *objects;
}

std::vector<std::shared_ptr<PythonEnvironmentSource>>& python_entry_sources() {
  static auto* sources = new std::vector<std::shared_ptr<PythonEnvironmentSource>>();
  return *sources;
}

std::vector<std::shared_ptr<PythonContinuousSource>>& python_entry_continuous_sources() {
  static auto* sources = new std::vector<std::shared_ptr<PythonContinuousSource>>();
  return *sources;
}

std::set<std::string>& python_environment_names() {
  static auto* names = new std::set<std::string>();
  return *names;
}

std::shared_ptr<nb::object> kept(nb::handle object) {
  python_entry_objects().push_back(std::make_shared<nb::object>(nb::borrow(object)));
  return python_entry_objects().back();
}

void release_python_entries() {
  for (auto& object : python_entry_objects()) object->reset();
  for (auto& source : python_entry_sources()) source->release();
  for (auto& source : python_entry_continuous_sources()) source->release();
}

// A name a spec can hold, not taken by any entry of either kind.
void check_new_name(const std::string& name, const char* what, bool taken) {
  const bool valid = !name.empty() && std::all_of(name.begin(), name.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '_' || c == '-' || c == '.';
  });
  if (!valid) {
    throw InputError(std::string(what) + " name '" + name +
                     "': a name is letters, digits, '_', '-' and '.', as a spec NAME(key=value,...) holds it");
  }
  if (taken) throw InputError(std::string(what) + " name '" + name + "' is already registered; choose another");
}

void register_agent(const std::string& name, const nb::handle& factory, const std::string& reads,
                    const std::string& family, const std::string& description) {
  check_new_name(name, "agent", module_registry().agent_kind(name).has_value());
  if (!PyCallable_Check(factory.ptr())) {
    throw InputError("agent '" + name + "': the factory " + nb::cast<std::string>(nb::repr(factory)) +
                     " is not callable (give a class or a function that makes an agent)");
  }
  AgentEntry entry;
  entry.name = name;
  entry.description = description.empty() ? "an agent written in Python" : description;
  entry.reads = reads_of(reads, "reads");
  entry.family = agent_family_of(family, "family");
  // What it reads it needs: a benchmark reports a demo without it as not
  // applicable instead of running it.
  entry.needs.sketch = entry.reads != DemonstrationUse::observations;
  entry.needs.alignment = entry.reads == DemonstrationUse::alignment;
  std::shared_ptr<nb::object> made_by = kept(factory);
  entry.make = [made_by, name](const Parameters&) -> std::unique_ptr<Agent> {
    nb::gil_scoped_acquire gil;
    if (!made_by->is_valid()) throw Error("agent '" + name + "' was released at interpreter exit");
    return keeping_python_error([&] { return std::make_unique<PythonAgent>(*made_by); });
  };
  module_registry().add(std::move(entry));
}

// A name an environment may be registered under, with a demonstration
// recorded for that name (a demo of another environment learned here would
// fail at its first step, or worse, not).
void check_new_environment(const std::string& name, const std::string& demo_environment,
                           const std::string& demo_source) {
  check_new_name(name, "environment", module_registry().environment_kind(name).has_value());
  if (demo_environment != name) {
    throw InputError(demo_source + ": field 'environment' is '" + demo_environment + "' but the environment is '" +
                     name + "' (record it with environment_name='" + name + "')");
  }
}

void register_environment(const std::string& name, const nb::handle& factory, const Demonstration& demo,
                          const std::string& description) {
  check_new_environment(name, demo.environment, demo.source);
  auto source = std::make_shared<PythonEnvironmentSource>(nb::borrow<nb::object>(factory), "'" + name + "'");
  source->set_name(name);
  python_entry_sources().push_back(source);
  python_environment_names().insert(name);
  EnvironmentEntry entry;
  entry.name = name;
  entry.description = description.empty() ? "an environment written in Python" : description;
  entry.make = PythonEnvironmentSource::factory(source);
  entry.record_demo = [demo] { return demo; };
  {
    // The environment must fit its demonstration now, not in a benchmark's
    // worker.
    auto instance = entry.make();
    check_fits(demo, *instance);
  }
  module_registry().add(std::move(entry));
}

// The continuous counterpart: the entry's demonstration is `demo` (what
// ContinuousSection::default_demo gives for an entry without a file), and the
// environment must fit it now.
void register_continuous_environment(const std::string& name, const nb::handle& factory,
                                     const ContinuousDemonstration& demo, const std::string& description) {
  check_new_environment(name, demo.environment, demo.source);
  auto source = std::make_shared<PythonContinuousSource>(nb::borrow<nb::object>(factory));
  source->set_name(name);
  python_entry_continuous_sources().push_back(source);
  python_environment_names().insert(name);
  ContinuousEnvironmentEntry entry;
  entry.name = name;
  entry.description = description.empty() ? "a continuous environment written in Python" : description;
  entry.make = PythonContinuousSource::factory(source);
  entry.record_demo = [demo] { return demo; };
  {
    auto instance = entry.make();
    check_fits(demo, *instance);
  }
  continuous_section(module_registry()).add(std::move(entry));
}

}  // namespace

bool registered_from_python(const std::string& environment) {
  return python_environment_names().count(environment) != 0;
}

AgentFamily agent_family_of(const std::string& text, const std::string& what) {
  for (AgentFamily family : {AgentFamily::plan_search, AgentFamily::model_based, AgentFamily::policy_gradient,
                             AgentFamily::other}) {
    if (text == family_name(family)) return family;
  }
  throw InputError(what + ": '" + text + "' is not one of 'plan_search', 'model_based', 'policy_gradient', 'other'");
}

nb::dict parameters_to_python(const Parameters& parameters) {
  nb::dict values;
  for (const auto& [name, value] : parameters.values()) values[name.c_str()] = parameter_to_python(value);
  return values;
}

bool is_continuous_environment(const std::string& spec) {
  const auto kind = module_registry().environment_kind(parse_spec(spec, "environment").name);
  return kind && *kind == ContinuousSection::kKind;
}

void init_registry(nb::module_& m) {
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
  m.def("is_continuous_environment", &is_continuous_environment, "spec"_a,
        "Whether the spec names a registered continuous environment.");
  m.def(
      "default_agent", [](const Demonstration& demo) { return default_agent_for(demo); }, "demo"_a,
      "The agent plots.learn and plots-run use when none is named, by what the demonstration carries: 'sketch' "
      "when it has a sketch, 'nosketch' when it has observations only (a discrete demonstration; a continuous "
      "environment's default is 'cobyla-sketch').");
  m.def(
      "agent_spec_reads", [](const std::string& spec) { return reads_name(module_registry().choose_agent(spec).reads); },
      "spec"_a, "What the agent a spec chooses reads of the demonstration: 'observations', 'sketch' or 'alignment'.");
  m.def("register_agent", &register_agent, "name"_a, "factory"_a, "reads"_a, "family"_a, "description"_a,
        "Registers an agent written in Python by name (the engine under plots.register_agent).");
  m.def("release_python_entries", &release_python_entries,
        "Releases the Python objects of the entries registered from Python (at interpreter exit).");
  m.def("register_environment", &register_environment, "name"_a, "factory"_a, "demo"_a, "description"_a,
        "Registers an environment written in Python by name, with its demonstration (the engine under "
        "plots.register_environment).");
  m.def("register_continuous_environment", &register_continuous_environment, "name"_a, "factory"_a, "demo"_a,
        "description"_a,
        "Registers a continuous environment written in Python by name, with its demonstration (the engine under "
        "plots.register_environment for real actions).");
  m.def("loaded_plugins", [] { return loaded_plugins(); }, "Paths of the plugins loaded so far, in order.");
}

}  // namespace plots::python

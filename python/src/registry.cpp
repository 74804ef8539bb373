// The registry from Python: what is registered (both kinds, plugins
// included), each entry's description and parameters, and loading plugins.
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <string>
#include <variant>
#include <vector>

#include "bindings.h"
#include "plots/plugin.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace plots::python {

Registry& module_registry() {
  static Registry registry = builtin_with_continuous();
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

}  // namespace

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
  m.def("loaded_plugins", [] { return loaded_plugins(); }, "Paths of the plugins loaded so far, in order.");
}

}  // namespace plots::python

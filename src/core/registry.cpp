#include "plots/registry.h"

#include "plots/data_files.h"

namespace plots {

namespace {

template <class Map>
std::vector<std::string> sorted_names(const Map& entries) {
  std::vector<std::string> names;
  for (const auto& [name, entry] : entries) names.push_back(name);
  return names;  // std::map keeps them sorted
}

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

}  // namespace

void Registry::add(EnvironmentEntry entry) {
  if (!entry.make) throw Error("registry: environment '" + entry.name + "' has no factory");
  const std::string name = entry.name;
  if (!environments_.emplace(name, std::move(entry)).second) {
    throw Error("registry: environment '" + name + "' is registered twice");
  }
}

void Registry::add(AgentEntry entry) {
  if (!entry.make) throw Error("registry: agent '" + entry.name + "' has no factory");
  const std::string name = entry.name;
  if (!agents_.emplace(name, std::move(entry)).second) throw Error("registry: agent '" + name + "' is registered twice");
}

const EnvironmentEntry& Registry::environment(const std::string& name) const {
  auto it = environments_.find(name);
  if (it == environments_.end()) {
    throw InputError("unknown environment '" + name + "'; registered environments: " + joined(environment_names()));
  }
  return it->second;
}

const AgentEntry& Registry::agent(const std::string& name) const {
  auto it = agents_.find(name);
  if (it == agents_.end()) throw InputError("unknown agent '" + name + "'; registered agents: " + joined(agent_names()));
  return it->second;
}

std::vector<std::string> Registry::environment_names() const { return sorted_names(environments_); }
std::vector<std::string> Registry::agent_names() const { return sorted_names(agents_); }

Demonstration Registry::default_demo(const std::string& environment_name) const {
  const EnvironmentEntry& entry = environment(environment_name);
  if (entry.demo_file.empty()) throw InputError("environment '" + environment_name + "' has no committed demonstration");
  Demonstration demo = load_demonstration(data_path("demos/" + entry.demo_file));
  if (demo.environment != environment_name) {
    throw InputError(demo.source + ": field 'environment' is '" + demo.environment + "' but the demo is registered for '" +
                     environment_name + "'");
  }
  return demo;
}

}  // namespace plots

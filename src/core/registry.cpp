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
  if (continuous_environments_.count(entry.name)) {
    throw Error("registry: environment '" + entry.name + "' is already registered as a continuous environment");
  }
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

// --- continuous environments and learners ---

void Registry::add(ContinuousEnvironmentEntry entry) {
  if (!entry.make) throw Error("registry: continuous environment '" + entry.name + "' has no factory");
  const std::string name = entry.name;
  if (environments_.count(name)) {
    throw Error("registry: continuous environment '" + name + "' is already registered as a discrete environment");
  }
  if (!continuous_environments_.emplace(name, std::move(entry)).second) {
    throw Error("registry: continuous environment '" + name + "' is registered twice");
  }
}

void Registry::add(ContinuousLearnerEntry entry) {
  if (!entry.make) throw Error("registry: continuous learner '" + entry.name + "' has no factory");
  const std::string name = entry.name;
  if (!continuous_learners_.emplace(name, std::move(entry)).second) {
    throw Error("registry: continuous learner '" + name + "' is registered twice");
  }
}

bool Registry::has_continuous_environment(const std::string& name) const {
  return continuous_environments_.count(name) != 0;
}

const ContinuousEnvironmentEntry& Registry::continuous_environment(const std::string& name) const {
  auto it = continuous_environments_.find(name);
  if (it == continuous_environments_.end()) {
    throw InputError("unknown continuous environment '" + name + "'; registered continuous environments: " +
                     joined(continuous_environment_names()));
  }
  return it->second;
}

const ContinuousLearnerEntry& Registry::continuous_learner(const std::string& name) const {
  auto it = continuous_learners_.find(name);
  if (it == continuous_learners_.end()) {
    throw InputError("unknown continuous learner '" + name + "'; registered continuous learners: " +
                     joined(continuous_learner_names()));
  }
  return it->second;
}

std::vector<std::string> Registry::continuous_environment_names() const { return sorted_names(continuous_environments_); }
std::vector<std::string> Registry::continuous_learner_names() const { return sorted_names(continuous_learners_); }

ContinuousDemonstration Registry::default_continuous_demo(const std::string& environment_name) const {
  const ContinuousEnvironmentEntry& entry = continuous_environment(environment_name);
  if (entry.demo_file.empty()) {
    throw InputError("continuous environment '" + environment_name + "' has no committed demonstration");
  }
  ContinuousDemonstration demo = load_continuous_demonstration(data_path("demos/" + entry.demo_file));
  if (demo.environment != environment_name) {
    throw InputError(demo.source + ": field 'environment' is '" + demo.environment + "' but the demo is registered for '" +
                     environment_name + "'");
  }
  return demo;
}

}  // namespace plots

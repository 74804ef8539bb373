// Environments and agents by name. Every tool (plots-run, plots-bench, the
// conformance tests) reads the registry, so adding a domain or an agent
// never means editing a central switch: a component registers itself (see
// plots_add_registrar in the top-level CMakeLists.txt), and users can add
// their own entries to a Registry of their own.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "plots/agent.h"
#include "plots/demonstration.h"
#include "plots/environment.h"

namespace plots {

struct EnvironmentEntry {
  std::string name;
  std::string description;
  EnvironmentFactory make;
  // The committed demonstration, relative to the data directory's demos/
  // folder (e.g. "island.json").
  std::string demo_file;
  // Regenerates that demonstration from the domain's expert plan. The expert
  // plan never leaves the domain: only observations come out.
  std::function<Demonstration()> record_demo;
};

using AgentFactory = std::function<std::unique_ptr<Agent>(const AgentConfig&)>;

struct AgentEntry {
  std::string name;
  std::string description;
  AgentFactory make;
};

class Registry {
 public:
  // Everything shipped with plots.
  static const Registry& builtin();

  // Throws Error on a duplicate name.
  void add(EnvironmentEntry entry);
  void add(AgentEntry entry);

  // Throw InputError listing the valid names when `name` is unknown.
  const EnvironmentEntry& environment(const std::string& name) const;
  const AgentEntry& agent(const std::string& name) const;

  std::vector<std::string> environment_names() const;  // sorted
  std::vector<std::string> agent_names() const;        // sorted

  // The committed demo of a registered environment, loaded and checked.
  Demonstration default_demo(const std::string& environment_name) const;

 private:
  std::map<std::string, EnvironmentEntry> environments_;
  std::map<std::string, AgentEntry> agents_;
};

}  // namespace plots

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
#include "plots/continuous/demonstration.h"
#include "plots/continuous/environment.h"
#include "plots/continuous/learner.h"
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
  // A policy-gradient learner (gail, pg, modular): it needs thousands of
  // episodes where the others need hundreds, and it may repeat an action
  // that failed, so no 1 + H(k-1) bound holds. Tools that run every agent by
  // default leave these out unless they are named.
  bool policy_gradient = false;
};

// Continuous environments and learners (src/continuous/) have entries of
// their own, listed by their own names, so that tools and the discrete
// conformance suite iterating environment_names() see only discrete ones.
// An environment name is unique across both kinds.
struct ContinuousEnvironmentEntry {
  std::string name;
  std::string description;
  ContinuousEnvironmentFactory make;
  std::string demo_file;  // relative to the data directory's demos/ folder
  std::function<ContinuousDemonstration()> record_demo;
};

using ContinuousLearnerFactory = std::function<std::unique_ptr<ContinuousLearner>(const ContinuousLearnerConfig&)>;

struct ContinuousLearnerEntry {
  std::string name;
  std::string description;
  ContinuousLearnerFactory make;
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

  // --- continuous environments and learners ---
  // Throws Error on a duplicate name (an environment name may not be taken
  // by a discrete environment either).
  void add(ContinuousEnvironmentEntry entry);
  void add(ContinuousLearnerEntry entry);

  bool has_continuous_environment(const std::string& name) const;

  // Throw InputError listing the valid names when `name` is unknown.
  const ContinuousEnvironmentEntry& continuous_environment(const std::string& name) const;
  const ContinuousLearnerEntry& continuous_learner(const std::string& name) const;

  std::vector<std::string> continuous_environment_names() const;  // sorted
  std::vector<std::string> continuous_learner_names() const;      // sorted

  // The committed demo of a registered continuous environment, loaded and checked.
  ContinuousDemonstration default_continuous_demo(const std::string& environment_name) const;

 private:
  std::map<std::string, EnvironmentEntry> environments_;
  std::map<std::string, AgentEntry> agents_;
  std::map<std::string, ContinuousEnvironmentEntry> continuous_environments_;
  std::map<std::string, ContinuousLearnerEntry> continuous_learners_;
};

}  // namespace plots

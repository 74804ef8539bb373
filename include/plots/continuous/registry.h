// The continuous module's section of a plots::Registry: continuous
// environments and agents by name, with the same metadata and parameters as
// discrete entries. The core registry knows of this section only its kind
// ("continuous"); names stay unique across kinds, so `--env arm` means one
// thing. The continuous library's own entries (the arm, the COBYLA agents)
// are added by add_continuous_builtin_entries.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "plots/continuous/agent.h"
#include "plots/continuous/demonstration.h"
#include "plots/continuous/environment.h"
#include "plots/export.h"
#include "plots/registry.h"

namespace plots {

// What a parameterised continuous environment builds for one choice of its
// parameters, and the environment a spec chooses: a discrete one's
// (plots/registry.h) with the continuous factory and demonstration.
using ContinuousConfiguredEnvironment = BasicConfiguredEnvironment<ContinuousEnvironmentFactory, ContinuousDemonstration>;
using ContinuousEnvironmentChoice = BasicEnvironmentChoice<ContinuousEnvironmentFactory, ContinuousDemonstration>;

struct PLOTS_API ContinuousEnvironmentEntry {
  std::string name;
  std::string description;
  // Builds the environment with its parameters' defaults; may be left empty
  // for an entry with `configure` (filled from the defaults), as for a
  // discrete entry.
  ContinuousEnvironmentFactory make;
  // The committed demonstration for the defaults: absolute, or relative to
  // <data>/demos/.
  std::string demo_file;
  std::function<ContinuousDemonstration()> record_demo;  // from the expert plan; may be empty

  // Parameters NAME(key=value,...) may set, and what they configure, with
  // the meaning of EnvironmentEntry's: required together; `configure` may
  // throw InputError for values it refuses.
  ParameterSpecs parameters;
  std::function<ContinuousConfiguredEnvironment(const Parameters&)> configure;
};

// The entry and the choice of a continuous agent are those of a discrete one
// (plots/registry.h) with ContinuousAgent for Agent.
using ContinuousAgentEntry = BasicAgentEntry<ContinuousAgent>;
using ContinuousAgentFactory = ContinuousAgentEntry::Factory;
using ContinuousAgentChoice = BasicAgentChoice<ContinuousAgent>;

class PLOTS_API ContinuousSection final : public RegistrySection {
 public:
  static constexpr const char* kKind = "continuous";

  std::string kind() const override { return kKind; }
  std::unique_ptr<RegistrySection> clone() const override { return std::make_unique<ContinuousSection>(*this); }
  const EnvironmentKind* learning_kind() const override;  // plots/continuous/learn.h

  // Throw Error on a missing factory, an entry with parameters but no
  // `configure`, or a name taken by an entry of any kind; the factories are
  // kept wrapped as Registry::add wraps a discrete entry's.
  void add(ContinuousEnvironmentEntry entry);
  void add(ContinuousAgentEntry entry);

  // Throw InputError listing the registered names when `name` is unknown.
  const ContinuousEnvironmentEntry& environment(const std::string& name) const;
  const ContinuousAgentEntry& agent(const std::string& name) const;

  std::vector<std::string> environment_names() const;  // sorted
  std::vector<std::string> agent_names() const;        // sorted
  bool has_environment(const std::string& name) const { return environments_.count(name) != 0; }

  // The committed demo of a registered continuous environment, loaded and
  // checked; for an entry without a file (one registered from Python), what
  // its record_demo gives.
  ContinuousDemonstration default_demo(const std::string& environment_name) const;

  // The environment a spec NAME or NAME(key=value,...) chooses, as
  // Registry::choose_environment: the committed demo for the defaults, the
  // one recorded from the expert plan for other values.
  ContinuousEnvironmentChoice choose_environment(const std::string& spec) const;

  // The agent a spec NAME or NAME(key=value,...) chooses (with `extra`
  // arguments from flags), as Registry::choose_agent.
  ContinuousAgentChoice choose_agent(const std::string& spec,
                                     const std::vector<std::pair<std::string, std::string>>& extra = {}) const;

 private:
  std::map<std::string, ContinuousEnvironmentEntry> environments_;
  std::map<std::string, ContinuousAgentEntry> agents_;
};

// The continuous section of `registry`, added empty on first use.
PLOTS_API ContinuousSection& continuous_section(Registry& registry);

// The continuous section of `registry`, or an empty one if it has none.
PLOTS_API const ContinuousSection& continuous_section(const Registry& registry);

// The agent plots-run and plots.learn use on a continuous environment when
// none is named, chosen by what the demonstration carries as
// plots::default_agent_for chooses for a discrete one: cobyla-sketch when it
// has a sketch with its alignment (which cobyla-sketch needs), cobyla
// otherwise.
PLOTS_API std::string default_agent_for(const ContinuousDemonstration& demo);

// Adds the continuous library's entries (the generated list of
// plots_add_continuous_registrar calls) to `registry`'s continuous section.
PLOTS_API void add_continuous_builtin_entries(Registry& registry);

// Registry::builtin() with the continuous library's entries, built once.
PLOTS_API const Registry& builtin_with_continuous();

}  // namespace plots

// The front door: one call that learns a registered environment's
// demonstration with a registered agent, whatever the environment's kind,
// and the kind interface it is built on.
//
// plots::learn(registry, request) takes specs (an environment, an agent, or
// none for the demo's default agent), the agent's arguments from flags, an
// optional demo file, the runner's options and, for a kind that matches
// within a tolerance, a tolerance; it returns the run as a LearnedRun: the
// RunReport every kind gives, its JSON document, the text plots-run prints
// and what the kind adds (DiscreteRun here, ContinuousRun in
// plots/continuous/learn.h). plots-run, plots-bench's jobs and Python's
// plots.learn all go through it.
//
// Under it, each kind of environment is an EnvironmentKind: it lists its
// entries, describes its agents (AgentProfile), and prepares an environment
// spec (the environment chosen, its demo read and checked: a
// PreparedEnvironment), which then learns with an agent spec or checks the
// environment's contract. The registry's own entries are the discrete kind
// (discrete_kind()); a RegistrySection of another kind provides its kind
// through RegistrySection::learning_kind(), so the core never links the
// module that defines it. A third kind is a section with an EnvironmentKind
// (docs/developer-guide.md, "A new kind of environment").
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "plots/conformance.h"
#include "plots/demonstration.h"
#include "plots/episode_runner.h"
#include "plots/errors.h"
#include "plots/export.h"
#include "plots/isolation.h"
#include "plots/parameters.h"
#include "plots/registry.h"
#include "plots/run_report.h"

namespace plots {

// Agent arguments given apart from the spec (a flag such as --hypotheses).
using AgentArguments = std::vector<std::pair<std::string, std::string>>;

struct PLOTS_API LearnRequest {
  std::string environment;  // a spec, NAME or NAME(key=value,...)
  std::string agent;        // a spec; empty: the default agent for the demo (default_agent_for)
  AgentArguments agent_arguments;
  std::string demo_file;    // empty: the environment's own demonstration
  RunnerOptions runner;
  // Overrides the demo's tolerance; only for a kind that matches within one
  // (the continuous kind); another kind refuses it.
  std::optional<double> tolerance;
  // How a message names where the environment was given: "--env" for
  // plots-run ("x.json: field 'environment' is 'a' but --env is 'b'").
  std::string environment_role = "--env";
};

// What a kind's agent entry tells about it, whatever the kind: what the
// benchmark's records, tables and headline read.
struct PLOTS_API AgentProfile {
  std::string kind;
  std::string name;
  Parameters parameters;  // every value, for the spec chosen
  AgentNeeds needs;
  DemonstrationUse reads = DemonstrationUse::observations;
  std::string paper_column;  // never empty
  AgentFamily family = AgentFamily::other;

  std::string spec() const { return parameters.spec(name); }
};

// The profile of an agent a kind's entries chose; `family` is its entry's.
// One function for every kind's agent type.
template <class AgentType>
AgentProfile profile_of(const BasicAgentChoice<AgentType>& choice, const std::string& kind, AgentFamily family) {
  AgentProfile profile;
  profile.kind = kind;
  profile.name = choice.name;
  profile.parameters = choice.parameters;
  profile.needs = choice.needs;
  profile.reads = choice.reads;
  profile.paper_column = choice.paper_column;
  profile.family = family;
  return profile;
}

// One learning run, whatever its kind. The kind's own type (DiscreteRun,
// ContinuousRun) extends it with its typed result, for callers that know
// the kind (plots-run's --save-plan, --plot; Python's result objects).
class PLOTS_API LearnedRun {
 public:
  virtual ~LearnedRun() = default;
  virtual std::string kind() const = 0;
  virtual const RunReport& report() const = 0;
  // Actions in the plan (learned) or the longest matched prefix.
  virtual std::size_t plan_length() const = 0;
  // Episodes whose action sequence ended at each step, for a kind whose
  // runner counts them (ContinuousLearnResult::episodes_per_step); empty
  // for the others.
  virtual std::vector<std::uint64_t> episodes_per_step() const { return {}; }
  // The result as plots-run --json (--jsonl) writes it.
  virtual std::string to_json(JsonOptions options = {}) const = 0;
  // The text plots-run prints: the environment, report_lines(), the plan.
  virtual std::string summary() const = 0;
  // The initial state and the state the plan reaches, drawn on a fresh
  // environment of its own (never the runner's): plots-run --render.
  virtual std::string render() const = 0;
};

// An environment spec resolved by its kind: the environment chosen and its
// demonstration read and checked, so that many runs share one reading (the
// benchmark's jobs).
class PLOTS_API PreparedEnvironment {
 public:
  virtual ~PreparedEnvironment() = default;

  std::string kind;
  std::string name;
  Parameters parameters;
  std::size_t horizon = 0;
  std::string demo_source;
  std::string demo_sha256;
  SketchAnnotation structure;  // what the demo carries, for AgentNeeds
  DemoOrigin demo_origin = DemoOrigin::committed;
  std::optional<PaperTableRow> table1;  // the environment's row of the paper's Table 1, if any

  std::string spec() const { return parameters.spec(name); }

  // The number of actions, for a kind whose actions are a finite set (what
  // the information bound of plots/benchmark.h needs); nullopt otherwise.
  // May build an environment to ask it.
  virtual std::optional<int> action_count() const = 0;

  // Learns the demo with the agent `agent_spec` chooses (empty: the default
  // for the demo). A named agent of another kind is an InputError. `watch`
  // (may be null) is told where the run is, for an isolated run; a kind
  // that cannot report it ignores it.
  virtual std::unique_ptr<LearnedRun> learn(const std::string& agent_spec, const AgentArguments& agent_arguments,
                                            const RunnerOptions& options, EnvironmentWatch* watch = nullptr) const = 0;

  // Checks the environment's contract (and that the demo fits it); with
  // `isolation`, in a child process where the kind can.
  virtual ConformanceReport check(const std::optional<IsolationOptions>& isolation) const = 0;
};

// One entry of a listing (plots-run --list).
struct PLOTS_API ListedEntry {
  std::string name;
  std::string description;
  ParameterSpecs parameters;
  // Agents: what they read of the demo, and whether their parameters can
  // change it (AgentEntry::reads_with).
  std::optional<DemonstrationUse> reads;
  bool reads_depends_on_parameters = false;
};

class PLOTS_API EnvironmentKind {
 public:
  virtual ~EnvironmentKind() = default;

  // The kind's name as the registry knows it: "discrete", "continuous".
  virtual std::string name() const = 0;

  // The kind's entries in `registry`, sorted by name.
  virtual std::vector<ListedEntry> environments(const Registry& registry) const = 0;
  virtual std::vector<ListedEntry> agents(const Registry& registry) const = 0;

  // The agent a spec chooses (with `extra` arguments); throws InputError as
  // the kind's registry lookups do.
  virtual AgentProfile agent(const Registry& registry, const std::string& spec,
                             const AgentArguments& extra = {}) const = 0;

  // The environment a spec chooses, with the demo from `demo_file` (empty:
  // the environment's own), which must be recorded in that environment
  // (`environment_role` names where the environment was given in the
  // message). `tolerance` overrides a demo's tolerance; a kind without one
  // throws InputError when it is given.
  virtual std::unique_ptr<PreparedEnvironment> prepare(const Registry& registry, const std::string& spec,
                                                       const std::string& demo_file, std::optional<double> tolerance,
                                                       const std::string& environment_role = "--env") const = 0;
};

// The kind of the registry's own (discrete) entries.
PLOTS_API const EnvironmentKind& discrete_kind();

// The kinds `registry` can learn: the discrete kind, then each section's
// that provides one, by name.
PLOTS_API std::vector<const EnvironmentKind*> learning_kinds(const Registry& registry);

// The kind of the environment a spec names. Throws InputError for an
// unknown name (listing every kind's) or a kind nothing here can learn.
PLOTS_API const EnvironmentKind& kind_of_environment(const Registry& registry, const std::string& spec);

// The profile of the agent a spec names, of whatever kind it is registered
// as. Throws InputError as Registry::choose_agent for an unknown name.
PLOTS_API AgentProfile agent_profile(const Registry& registry, const std::string& spec);

// The front door: prepares the environment by its kind, checks a named
// agent before the demo is read (a typo fails at once), then learns.
PLOTS_API std::unique_ptr<LearnedRun> learn(const Registry& registry, const LearnRequest& request);

// The report lines every kind's summary prints: agent, result, episodes,
// steps, simulated steps, backtracks, wall time.
PLOTS_API std::string report_lines(const RunReport& report);

// What a discrete run adds: the typed result, where its demo came from
// (for plan files) and the environment's factory.
class PLOTS_API DiscreteRun final : public LearnedRun {
 public:
  LearnResult result;
  DemoOrigin demo_origin = DemoOrigin::committed;
  EnvironmentFactory make;

  std::string kind() const override { return Registry::kDiscrete; }
  const RunReport& report() const override { return result; }
  std::size_t plan_length() const override { return result.plan.size(); }
  std::string to_json(JsonOptions options = {}) const override { return plots::to_json(result, options); }
  std::string summary() const override;
  std::string render() const override;
};

}  // namespace plots

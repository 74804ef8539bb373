// Environments and agents by name. Every tool (plots-run, plots-bench,
// plots-demos, the conformance tests) reads a Registry, so adding a domain or
// an agent never means editing a central switch: a component registers
// itself (plots_add_registrar in the top-level CMakeLists.txt), a plugin
// registers its own entries (plots/plugin.h), and a user can fill a Registry
// of their own.
//
// Entries describe themselves with metadata instead of being recognised by
// name: an environment says whether it is a test fixture, where the paper's
// Table 1 has a row for it, which parameters it takes; an agent says what it
// needs from a demonstration (a sketch, an alignment), what it reads of it,
// and which parameters it takes. A user chooses an entry by a spec string, `NAME` or
// `NAME(key=value,...)` (plots/parameters.h).
//
// The registry itself holds the discrete environments and agents. Other
// kinds of entries live in sections that their own module adds (the
// continuous module's is plots/continuous/registry.h); the core knows of a
// section only its kind, and keeps environment and agent names unique across
// every kind.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "plots/agent.h"
#include "plots/demonstration.h"
#include "plots/environment.h"
#include "plots/export.h"
#include "plots/parameters.h"

namespace plots {

// One cell of the paper's Table 1 (Mu, Goel, Brunskill, AAMAS 2019): average
// episodes until the procedure is learned. `at_least` marks "30,000+": not
// learned within the paper's budget, so the figure is a lower bound.
struct PLOTS_API PaperFigure {
  double episodes = 0;
  bool at_least = false;
};

// An environment's row of Table 1: its position (1 = the first row) and the
// figure for each column, by the name of the registered agent the column is
// for (an agent entry's `paper_column` may point another agent at it).
struct PLOTS_API PaperTableRow {
  int row = 0;
  std::map<std::string, PaperFigure> episodes;
};

// What a parameterised environment builds for one choice of its parameters,
// for an environment of either kind (`Factory` makes its environments,
// `Demo` is its demonstration type).
template <class Factory, class Demo>
struct BasicConfiguredEnvironment {
  Factory make;
  // Records the demonstration from the domain's expert plan for these
  // parameters; empty when the domain has no expert plan.
  std::function<Demo()> record_demo;
};

using ConfiguredEnvironment = BasicConfiguredEnvironment<EnvironmentFactory, Demonstration>;

struct PLOTS_API EnvironmentEntry {
  std::string name;
  std::string description;
  // Builds the environment with its parameters' defaults. May be left empty
  // for an entry with `configure`: Registry::add fills it from the defaults.
  EnvironmentFactory make;
  // The committed demonstration for the defaults: an absolute path, or a
  // path relative to the data directory's demos/ folder ("island.json").
  // Empty when there is none.
  std::string demo_file;
  // Regenerates that demonstration from the domain's expert plan. The expert
  // plan never leaves the domain: only observations come out. Empty when the
  // domain has no expert plan; filled from `configure` like `make`.
  std::function<Demonstration()> record_demo;

  // The data file that defines this environment (a craft task file), or
  // empty for one defined in code. A name it shares with another
  // environment is then reported as that file's error.
  std::string defined_by_file;

  // A synthetic or test environment: left out of default benchmarks.
  bool is_fixture = false;
  // The paper's Table 1 row, for environments the paper reports.
  std::optional<PaperTableRow> table1;

  // Parameters NAME(key=value,...) may set; empty when it takes none.
  ParameterSpecs parameters;
  // Required when `parameters` is not empty: the environment and its expert
  // demonstration for every parameter's value. May throw InputError for a
  // combination of values it refuses.
  std::function<ConfiguredEnvironment(const Parameters&)> configure;
};

// The families of learners the paper compares.
enum class AgentFamily {
  other,
  plan_search,      // PLOTS and its BPS core: sketch, nosketch, bps, oracle
  model_based,      // tabular RMax+ and UCB+
  policy_gradient,  // a stochastic policy trained by policy gradient: gail, pg, modular
};

// Which parts of a demonstration an agent reads, each level adding to the
// one before: the observations (every agent is shown them), the sketch, the
// sketch's alignment. Agents are compared fairly only within one level:
// plots-bench groups its table by it and its headline and "best" lines
// compare agents of one level. An agent may read more than it needs (`auto`
// needs nothing but reads an alignment when the demo has one), so this is
// declared apart from AgentNeeds.
enum class DemonstrationUse { observations, sketch, alignment };

// "observations", "+ sketch", "+ sketch + alignment": how tables and
// listings name a level.
PLOTS_API std::string demonstration_use_label(DemonstrationUse reads);

// The agent plots-run and plots.learn use when none is named, chosen by what
// the demonstration carries: PLOTS-Sketch when it has a sketch, PLOTS-NoSketch
// when it has observations only (the paper's agent for each). Neither reads an
// alignment the demo may also carry: that is the oracle's information, and a
// user who has it names `oracle` or `auto`.
PLOTS_API std::string default_agent_for(const Demonstration& demo);

// An agent of either kind (plots::Agent, or plots::ContinuousAgent in the
// continuous section) as its registry entry describes it.
template <class AgentType>
struct BasicAgentEntry {
  using Factory = std::function<std::unique_ptr<AgentType>(const Parameters& parameters)>;

  std::string name;
  std::string description;
  // Builds the agent; `parameters` holds every parameter the entry declares.
  Factory make;
  ParameterSpecs parameters;
  // What it needs from the demonstration; a benchmark reports the pair "not
  // applicable" when the demo lacks it, without running.
  AgentNeeds needs;
  // The agent's column in the paper's Table 1 (1 = the first), if any: the
  // order benchmarks list agents in.
  std::optional<int> table1_column;
  // Whether a benchmark given no agent list runs it. False for agents that
  // are variants of ours beside the paper's table or too slow for the
  // default run; they run when named.
  bool benchmarked_by_default = true;
  // The kind of learner it is, for reports that compare kinds (plots-bench's
  // headline: the best plan-search agent against the best policy-gradient
  // one) and for tests that hold one kind to its bound.
  AgentFamily family = AgentFamily::other;
  // What it reads of the demonstration; must cover `needs` (Registry::add
  // checks). `reads_with`, when set, gives it for the chosen parameters (an
  // agent whose parameters switch sources on and off).
  DemonstrationUse reads = DemonstrationUse::observations;
  std::function<DemonstrationUse(const Parameters& parameters)> reads_with = nullptr;
  // The key of its figures in each environment's PaperTableRow::episodes;
  // empty: its own name. Two agents may share a column (`sketch-paper`, the
  // paper's algorithm, and `sketch`, which extends it, both show the paper's
  // PLOTS-Sketch figures).
  std::string paper_column = "";

  // The agent with every parameter at its default; the same as `make({})`
  // on an entry the registry holds (an empty Parameters means the defaults).
  std::unique_ptr<AgentType> make_default() const { return make(default_parameters(parameters)); }
};

using AgentEntry = BasicAgentEntry<Agent>;
using AgentFactory = AgentEntry::Factory;

// An environment of either kind chosen by a spec: the entry's name, every
// parameter's value, and what a run needs for them.
template <class Factory, class Demo>
struct BasicEnvironmentChoice {
  std::string name;
  Parameters parameters;
  Factory make;
  // The committed demonstration when no parameter was given (or, for an
  // entry without one, the one recorded from its expert plan); otherwise
  // the one recorded from the expert plan for these parameters.
  std::function<Demo()> demo;
  DemoOrigin demo_origin = DemoOrigin::committed;

  // The canonical spec, NAME(key=value,...) with the given parameters.
  std::string spec() const { return parameters.spec(name); }
};

using EnvironmentChoice = BasicEnvironmentChoice<EnvironmentFactory, Demonstration>;

// An agent chosen by a spec: its name, every parameter's value, and what
// makes it.
template <class AgentType>
struct BasicAgentChoice {
  std::string name;
  Parameters parameters;
  typename BasicAgentEntry<AgentType>::Factory make_with;
  AgentNeeds needs;
  DemonstrationUse reads = DemonstrationUse::observations;  // for these parameters
  std::string paper_column;                                 // never empty

  std::unique_ptr<AgentType> make() const { return make_with(parameters); }
  // The canonical spec, NAME(key=value,...) with the given parameters.
  std::string spec() const { return parameters.spec(name); }

  // `entry` with the arguments of `parsed` and `extra` (from flags); throws
  // InputError naming the agent and its valid parameters for a key it does
  // not take.
  static BasicAgentChoice of(const BasicAgentEntry<AgentType>& entry, const ParsedSpec& parsed,
                             const std::vector<std::pair<std::string, std::string>>& extra) {
    BasicAgentChoice choice;
    choice.name = entry.name;
    choice.parameters = resolve_parameters(entry.parameters, parsed, extra, "agent '" + entry.name + "'");
    choice.make_with = entry.make;
    choice.needs = entry.needs;
    choice.reads = entry.reads_with ? entry.reads_with(choice.parameters) : entry.reads;
    choice.paper_column = entry.paper_column.empty() ? entry.name : entry.paper_column;
    return choice;
  }
};

using AgentChoice = BasicAgentChoice<Agent>;

class Registry;
class EnvironmentKind;  // plots/learn.h

// Entries of another kind than the registry's own (discrete) ones, owned by
// the module that defines that kind. A section claims its names through the
// owning registry, so names stay unique across kinds.
class PLOTS_API RegistrySection {
 public:
  virtual ~RegistrySection() = default;

  // The kind of entries it holds, e.g. "continuous": one section per kind.
  virtual std::string kind() const = 0;

  // A deep copy, so that copying a Registry copies its sections.
  virtual std::unique_ptr<RegistrySection> clone() const = 0;

  // How its environments are listed, checked and learned (plots/learn.h),
  // or null for a section whose entries nothing learns.
  virtual const EnvironmentKind* learning_kind() const { return nullptr; }

 protected:
  // The registry the section belongs to (set when it is added).
  Registry& registry() const;

 private:
  friend class Registry;
  Registry* registry_ = nullptr;
};

class PLOTS_API Registry {
 public:
  // The registry's own entries are of this kind.
  static constexpr const char* kDiscrete = "discrete";

  Registry() = default;
  Registry(const Registry& other);
  Registry(Registry&& other) noexcept;
  Registry& operator=(const Registry& other);
  Registry& operator=(Registry&& other) noexcept;
  ~Registry() = default;

  // Everything the core library ships (its agents and discrete domains),
  // built once on first use.
  static const Registry& builtin();

  // Throw Error on a missing factory, an entry with parameters but no
  // `configure`, or a name already taken by an entry of any kind. The
  // entry's factories are kept wrapped: an environment factory that returns
  // a null pointer or throws something that is not a std::exception throws
  // EnvironmentContractError naming the entry (and the plugin that added
  // it), and `make` or `configure` given an empty Parameters uses the
  // declared defaults.
  void add(EnvironmentEntry entry);
  void add(AgentEntry entry);

  // Throw InputError listing the registered names (of every kind) when
  // `name` is unknown.
  const EnvironmentEntry& environment(const std::string& name) const;
  const AgentEntry& agent(const std::string& name) const;

  std::vector<std::string> environment_names() const;  // sorted
  std::vector<std::string> agent_names() const;        // sorted

  // The committed demo of a registered environment, loaded and checked.
  Demonstration default_demo(const std::string& environment_name) const;

  // The environment a spec NAME or NAME(key=value,...) chooses. Throws
  // InputError for an unknown name, a bad key or value, or parameters given
  // to an environment that takes none.
  EnvironmentChoice choose_environment(const std::string& spec) const;

  // The agent a spec chooses; `extra` adds arguments from elsewhere (a
  // command-line flag such as --hypotheses), which may not repeat the spec's.
  // Throws InputError naming the agent and its valid parameters for a key it
  // does not take.
  AgentChoice choose_agent(const std::string& spec,
                           const std::vector<std::pair<std::string, std::string>>& extra = {}) const;

  // --- names across kinds, and sections ---
  // The kind of the environment or agent registered as `name`, if any.
  std::optional<std::string> environment_kind(const std::string& name) const;
  std::optional<std::string> agent_kind(const std::string& name) const;
  // Registered names of one kind, sorted.
  std::vector<std::string> environment_names_of_kind(const std::string& kind) const;
  std::vector<std::string> agent_names_of_kind(const std::string& kind) const;
  // "registered environments: a, b; continuous environments: c": what an
  // unknown-name error lists.
  std::string list_environments() const;
  std::string list_agents() const;

  // Throws Error if `name` is taken by an environment (agent) of any kind;
  // otherwise records it as one of `kind`. Sections call these from their
  // own add(). When the new environment or the one holding the name was
  // defined by a data file (`defined_by_file`, EnvironmentEntry's), the clash
  // is the user's input: InputError naming that file.
  void claim_environment_name(const std::string& name, const std::string& kind,
                              const std::string& defined_by_file = "");
  void claim_agent_name(const std::string& name, const std::string& kind);

  // The section of `kind`, or null.
  RegistrySection* section(const std::string& kind);
  const RegistrySection* section(const std::string& kind) const;
  // Adds a section; throws Error if one of its kind is already there.
  RegistrySection& add_section(std::unique_ptr<RegistrySection> section);
  // The kinds of the sections, sorted.
  std::vector<std::string> section_kinds() const;

 private:
  void adopt_sections();

  std::map<std::string, EnvironmentEntry> environments_;
  std::map<std::string, AgentEntry> agents_;
  std::map<std::string, std::string> environment_kinds_;  // every name, of every kind
  std::map<std::string, std::string> agent_kinds_;
  std::map<std::string, std::unique_ptr<RegistrySection>> sections_;
};

// Adds the core library's entries to `registry`: the generated list of every
// component's registrar (plots_add_registrar). Registry::builtin() is a
// registry with these.
PLOTS_API void add_builtin_entries(Registry& registry);

// Who is adding entries to a registry now, for the messages about those
// entries: "plugin '/x/libtea.so'" while load_plugin (plots/plugin.h) runs
// a plugin's registration function, empty for the built-in entries. Per
// thread; a registry section of another kind (plots/continuous/registry.h)
// names its entries' origin with it as the core does.
PLOTS_API const std::string& entry_origin();

}  // namespace plots

#include "plots/registry.h"

#include <algorithm>

#include "detail/json_fields.h"
#include "detail/registry_support.h"

namespace plots {

namespace {

using detail::joined;
using detail::sorted_names;

std::vector<std::string> names_of_kind(const std::map<std::string, std::string>& kinds, const std::string& kind) {
  std::vector<std::string> names;
  for (const auto& [name, its_kind] : kinds) {
    if (its_kind == kind) names.push_back(name);
  }
  return names;
}

// "registered environments: a, b; continuous environments: c".
std::string listing(const std::map<std::string, std::string>& kinds, const std::string& noun) {
  std::string text = "registered " + noun + ": " + joined(names_of_kind(kinds, Registry::kDiscrete));
  std::vector<std::string> other_kinds;
  for (const auto& [name, kind] : kinds) {
    if (kind != Registry::kDiscrete && std::find(other_kinds.begin(), other_kinds.end(), kind) == other_kinds.end()) {
      other_kinds.push_back(kind);
    }
  }
  std::sort(other_kinds.begin(), other_kinds.end());
  for (const std::string& kind : other_kinds) text += "; " + kind + " " + noun + ": " + joined(names_of_kind(kinds, kind));
  return text;
}

void claim(std::map<std::string, std::string>& kinds, const std::string& name, const std::string& kind,
           const std::string& noun) {
  auto [it, fresh] = kinds.emplace(name, kind);
  if (fresh) return;
  if (it->second == kind) throw Error("registry: " + kind + " " + noun + " " + detail::quoted(name) + " is registered twice");
  throw Error("registry: " + kind + " " + noun + " " + detail::quoted(name) + " is already registered as a " + it->second + " " +
              noun);
}

std::string& current_entry_origin() {
  thread_local std::string origin;
  return origin;
}

}  // namespace

const std::string& entry_origin() { return current_entry_origin(); }

namespace detail {

EntryOrigin::EntryOrigin(std::string origin) : previous_(std::move(current_entry_origin())) {
  current_entry_origin() = std::move(origin);
}

EntryOrigin::~EntryOrigin() { current_entry_origin() = std::move(previous_); }

}  // namespace detail

// --- sections and copies ---

Registry& RegistrySection::registry() const {
  if (!registry_) throw Error("registry section " + detail::quoted(kind()) + " is not part of a registry");
  return *registry_;
}

Registry::Registry(const Registry& other)
    : environments_(other.environments_),
      agents_(other.agents_),
      environment_kinds_(other.environment_kinds_),
      agent_kinds_(other.agent_kinds_) {
  for (const auto& [kind, section] : other.sections_) sections_.emplace(kind, section->clone());
  adopt_sections();
}

Registry::Registry(Registry&& other) noexcept
    : environments_(std::move(other.environments_)),
      agents_(std::move(other.agents_)),
      environment_kinds_(std::move(other.environment_kinds_)),
      agent_kinds_(std::move(other.agent_kinds_)),
      sections_(std::move(other.sections_)) {
  adopt_sections();
}

Registry& Registry::operator=(const Registry& other) {
  if (this != &other) *this = Registry(other);
  return *this;
}

Registry& Registry::operator=(Registry&& other) noexcept {
  environments_ = std::move(other.environments_);
  agents_ = std::move(other.agents_);
  environment_kinds_ = std::move(other.environment_kinds_);
  agent_kinds_ = std::move(other.agent_kinds_);
  sections_ = std::move(other.sections_);
  adopt_sections();
  return *this;
}

void Registry::adopt_sections() {
  for (auto& [kind, section] : sections_) section->registry_ = this;
}

RegistrySection* Registry::section(const std::string& kind) {
  auto it = sections_.find(kind);
  return it == sections_.end() ? nullptr : it->second.get();
}

const RegistrySection* Registry::section(const std::string& kind) const {
  auto it = sections_.find(kind);
  return it == sections_.end() ? nullptr : it->second.get();
}

std::vector<std::string> Registry::section_kinds() const { return sorted_names(sections_); }

RegistrySection& Registry::add_section(std::unique_ptr<RegistrySection> section) {
  if (!section) throw Error("registry: no section given");
  const std::string kind = section->kind();
  if (kind == kDiscrete) throw Error("registry: the registry's own entries are the discrete ones");
  auto [it, fresh] = sections_.emplace(kind, std::move(section));
  if (!fresh) throw Error("registry: a section of kind " + detail::quoted(kind) + " is already there");
  it->second->registry_ = this;
  return *it->second;
}

void Registry::claim_environment_name(const std::string& name, const std::string& kind,
                                      const std::string& defined_by_file) {
  if (name.empty()) throw Error("registry: a " + kind + " environment has no name");
  if (const auto taken = environment_kind(name)) {
    const auto existing = environments_.find(name);
    const std::string& file =
        !defined_by_file.empty() || existing == environments_.end() ? defined_by_file : existing->second.defined_by_file;
    if (!file.empty()) {
      throw InputError(detail::quoted(file) + " defines environment " + detail::quoted(name) +
                       ", a name another (" + (file == defined_by_file ? *taken : kind) +
                       ") environment also has; rename the file");
    }
  }
  claim(environment_kinds_, name, kind, "environment");
}

void Registry::claim_agent_name(const std::string& name, const std::string& kind) {
  if (name.empty()) throw Error("registry: a " + kind + " agent has no name");
  claim(agent_kinds_, name, kind, "agent");
}

std::optional<std::string> Registry::environment_kind(const std::string& name) const {
  auto it = environment_kinds_.find(name);
  if (it == environment_kinds_.end()) return std::nullopt;
  return it->second;
}

std::optional<std::string> Registry::agent_kind(const std::string& name) const {
  auto it = agent_kinds_.find(name);
  if (it == agent_kinds_.end()) return std::nullopt;
  return it->second;
}

std::vector<std::string> Registry::environment_names_of_kind(const std::string& kind) const {
  return names_of_kind(environment_kinds_, kind);
}

std::vector<std::string> Registry::agent_names_of_kind(const std::string& kind) const {
  return names_of_kind(agent_kinds_, kind);
}

std::string Registry::list_environments() const { return listing(environment_kinds_, "environments"); }
std::string Registry::list_agents() const { return listing(agent_kinds_, "agents"); }

// --- the discrete entries ---

void Registry::add(EnvironmentEntry entry) {
  const std::string label = detail::entry_label("environment", entry.name);
  detail::prepare_parameters(entry, label);
  if (!entry.make) throw Error("registry: environment " + detail::quoted(entry.name) + " has no factory");
  entry.make = detail::checked_factory(std::move(entry.make), label);
  claim_environment_name(entry.name, kDiscrete, entry.defined_by_file);
  const std::string name = entry.name;
  environments_.emplace(name, std::move(entry));
}

std::string default_agent_for(const Demonstration& demo) { return demo.sketch() ? "sketch" : "nosketch"; }

std::string demonstration_use_label(DemonstrationUse reads) {
  switch (reads) {
    case DemonstrationUse::observations: return "observations";
    case DemonstrationUse::sketch: return "+ sketch";
    case DemonstrationUse::alignment: return "+ sketch + alignment";
  }
  return "observations";
}

void Registry::add(AgentEntry entry) {
  if (!entry.make) throw Error("registry: agent " + detail::quoted(entry.name) + " has no factory");
  const DemonstrationUse least = entry.needs.alignment ? DemonstrationUse::alignment
                                 : entry.needs.sketch  ? DemonstrationUse::sketch
                                                       : DemonstrationUse::observations;
  if (entry.reads < least) {
    throw Error("registry: agent " + detail::quoted(entry.name) + " needs the demo's " +
                (entry.needs.alignment ? "alignment" : "sketch") + " but declares that it reads only " +
                demonstration_use_label(entry.reads));
  }
  default_parameters(entry.parameters);  // throws on a malformed declaration
  entry.make = detail::defaults_when_empty(std::move(entry.make), entry.parameters);
  claim_agent_name(entry.name, kDiscrete);
  const std::string name = entry.name;
  agents_.emplace(name, std::move(entry));
}

const EnvironmentEntry& Registry::environment(const std::string& name) const {
  auto it = environments_.find(name);
  if (it != environments_.end()) return it->second;
  if (auto kind = environment_kind(name)) {
    throw InputError(detail::quoted(name) + " is a " + *kind + " environment, not a discrete one");
  }
  throw InputError("unknown environment " + detail::quoted(name) + "; " + list_environments());
}

const AgentEntry& Registry::agent(const std::string& name) const {
  auto it = agents_.find(name);
  if (it != agents_.end()) return it->second;
  if (auto kind = agent_kind(name)) throw InputError(detail::quoted(name) + " is a " + *kind + " agent, not a discrete one");
  throw InputError("unknown agent " + detail::quoted(name) + "; " + list_agents());
}

std::vector<std::string> Registry::environment_names() const { return sorted_names(environments_); }
std::vector<std::string> Registry::agent_names() const { return sorted_names(agents_); }

namespace {

Demonstration load_committed_demo(const std::string& demo_file, const std::string& environment_name) {
  return detail::load_registered_demo(demo_file, environment_name, load_demonstration);
}

}  // namespace

Demonstration Registry::default_demo(const std::string& environment_name) const {
  return load_committed_demo(environment(environment_name).demo_file, environment_name);
}

EnvironmentChoice Registry::choose_environment(const std::string& spec) const {
  const ParsedSpec parsed = parse_spec(spec, "environment");
  return detail::choose_environment<EnvironmentChoice>(environment(parsed.name), parsed, spec, load_committed_demo);
}

AgentChoice Registry::choose_agent(const std::string& spec,
                                   const std::vector<std::pair<std::string, std::string>>& extra) const {
  const ParsedSpec parsed = parse_spec(spec, "agent");
  return AgentChoice::of(agent(parsed.name), parsed, extra);
}

}  // namespace plots

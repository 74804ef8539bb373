#include "plots/continuous/registry.h"

#include "detail/json_fields.h"
#include "detail/registry_support.h"

namespace plots {

using detail::joined;
using detail::sorted_names;

void ContinuousSection::add(ContinuousEnvironmentEntry entry) {
  const std::string label = detail::entry_label("continuous environment", entry.name);
  detail::prepare_parameters(entry, label);
  if (!entry.make) throw Error("registry: continuous environment " + detail::quoted(entry.name) + " has no factory");
  entry.make = detail::checked_factory(std::move(entry.make), label);
  registry().claim_environment_name(entry.name, kKind);
  const std::string name = entry.name;
  environments_.emplace(name, std::move(entry));
}

void ContinuousSection::add(ContinuousAgentEntry entry) {
  if (!entry.make) throw Error("registry: continuous agent " + detail::quoted(entry.name) + " has no factory");
  default_parameters(entry.parameters);  // throws on a malformed declaration
  entry.make = detail::defaults_when_empty(std::move(entry.make), entry.parameters);
  registry().claim_agent_name(entry.name, kKind);
  const std::string name = entry.name;
  agents_.emplace(name, std::move(entry));
}

const ContinuousEnvironmentEntry& ContinuousSection::environment(const std::string& name) const {
  auto it = environments_.find(name);
  if (it != environments_.end()) return it->second;
  if (auto kind = registry().environment_kind(name)) {
    throw InputError(detail::quoted(name) + " is a " + *kind + " environment, not a continuous one");
  }
  throw InputError("unknown environment " + detail::quoted(name) + "; " + registry().list_environments());
}

const ContinuousAgentEntry& ContinuousSection::agent(const std::string& name) const {
  auto it = agents_.find(name);
  if (it != agents_.end()) return it->second;
  const std::string known = "continuous agents: " + joined(agent_names());
  if (auto kind = registry().agent_kind(name)) {
    throw InputError(detail::quoted(name) + " is a " + *kind + " agent, not a continuous one; " + known);
  }
  throw InputError("unknown agent " + detail::quoted(name) + "; " + known);
}

std::vector<std::string> ContinuousSection::environment_names() const { return sorted_names(environments_); }
std::vector<std::string> ContinuousSection::agent_names() const { return sorted_names(agents_); }

namespace {

ContinuousDemonstration load_committed_demo(const std::string& demo_file, const std::string& environment_name) {
  return detail::load_registered_demo(demo_file, environment_name, load_continuous_demonstration);
}

}  // namespace

ContinuousDemonstration ContinuousSection::default_demo(const std::string& environment_name) const {
  // As a discrete entry's: an entry without a committed file (one registered
  // from Python) records or holds its demonstration.
  const ContinuousEnvironmentEntry& entry = environment(environment_name);
  if (entry.demo_file.empty() && entry.record_demo) return entry.record_demo();
  return load_committed_demo(entry.demo_file, environment_name);
}

ContinuousEnvironmentChoice ContinuousSection::choose_environment(const std::string& spec) const {
  const ParsedSpec parsed = parse_spec(spec, "environment");
  return detail::choose_environment<ContinuousEnvironmentChoice>(environment(parsed.name), parsed, spec,
                                                                 load_committed_demo);
}

ContinuousAgentChoice ContinuousSection::choose_agent(const std::string& spec,
                                                      const std::vector<std::pair<std::string, std::string>>& extra) const {
  const ParsedSpec parsed = parse_spec(spec, "agent");
  return ContinuousAgentChoice::of(agent(parsed.name), parsed, extra);
}

std::string default_agent_for(const ContinuousDemonstration& demo) {
  return demo.structure.sketch && demo.structure.alignment ? "cobyla-sketch" : "cobyla";
}

ContinuousSection& continuous_section(Registry& registry) {
  if (RegistrySection* section = registry.section(ContinuousSection::kKind)) {
    return dynamic_cast<ContinuousSection&>(*section);
  }
  return dynamic_cast<ContinuousSection&>(registry.add_section(std::make_unique<ContinuousSection>()));
}

const ContinuousSection& continuous_section(const Registry& registry) {
  if (const RegistrySection* section = registry.section(ContinuousSection::kKind)) {
    return dynamic_cast<const ContinuousSection&>(*section);
  }
  // An empty section belongs to a registry too: its lookups name the registry's entries.
  static const Registry empty_owner = [] {
    Registry owner;
    continuous_section(owner);
    return owner;
  }();
  return dynamic_cast<const ContinuousSection&>(*empty_owner.section(ContinuousSection::kKind));
}

}  // namespace plots

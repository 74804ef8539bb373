// Fuzzes environment and agent spec strings, NAME(key=value,...), through
// parse_spec, resolve_parameters and the registry's choose_environment /
// choose_agent: each must accept a spec or refuse it with InputError. An
// accepted spec must also survive its own canonical form: Parameters::spec
// parsed and resolved again gives the same values (the promise plan files
// and benchmark records rely on), else the harness aborts.
//
// The first byte chooses how the rest is read: even, as a whole spec (the
// name parser is fuzzed too); odd, as the argument list of a registered
// entry, byte / 2 picking it, so that the fuzzer spends its time in real
// parameters. Entries are built (configure) only for values up to 10^5, so
// that every input runs in milliseconds; the bounds on larger ones are
// tested in tests/core/registry_test.cpp.
#include <cstdlib>

#include "fuzz_support.h"
#include "plots/registry.h"

namespace {

bool small_enough_to_build(const plots::Parameters& parameters) {
  for (const auto& [name, value] : parameters.values()) {
    if (const auto* u = std::get_if<std::uint64_t>(&value); u && *u > 100000) return false;
    if (const auto* i = std::get_if<std::int64_t>(&value); i && (*i > 100000 || *i < -100000)) return false;
    if (const auto* s = std::get_if<std::string>(&value); s && s->size() > 1000) return false;
  }
  return true;
}

// Resolving the canonical spec again must give the same values.
void expect_round_trip(const plots::ParameterSpecs& specs, const std::string& name, const plots::Parameters& parameters,
                       const std::string& owner) {
  const std::string canonical = parameters.spec(name);
  const plots::ParsedSpec again = plots::parse_spec(canonical, "canonical spec");
  if (again.name != name || plots::resolve_parameters(specs, again.arguments, owner).values() != parameters.values()) {
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const plots::Registry& registry = plots::Registry::builtin();
  static const std::vector<std::string> environments = registry.environment_names();
  static const std::vector<std::string> agents = registry.agent_names();
  const std::string rest = plots::fuzzing::text_of(data + 1, size - 1);
  std::string spec = rest;
  if (data[0] % 2 == 1) {
    const std::size_t pick = (data[0] / 2) % (environments.size() + agents.size());
    spec = (pick < environments.size() ? environments[pick] : agents[pick - environments.size()]) + "(" + rest + ")";
  }
  plots::fuzzing::expect_accepted_or_refused([&] {
    const plots::ParsedSpec parsed = plots::parse_spec(spec, "--env");
    if (registry.environment_kind(parsed.name) == std::optional<std::string>(plots::Registry::kDiscrete)) {
      const plots::EnvironmentEntry& entry = registry.environment(parsed.name);
      const plots::Parameters parameters = plots::resolve_parameters(entry.parameters, parsed.arguments, "fuzz");
      expect_round_trip(entry.parameters, entry.name, parameters, "fuzz");
      if (small_enough_to_build(parameters)) registry.choose_environment(spec);
    } else if (registry.agent_kind(parsed.name) == std::optional<std::string>(plots::Registry::kDiscrete)) {
      const plots::AgentChoice agent = registry.choose_agent(spec);
      expect_round_trip(registry.agent(agent.name).parameters, agent.name, agent.parameters, "fuzz");
    }
  });
  return 0;
}

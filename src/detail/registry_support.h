// Internal: what the registry and the sections of other kinds share, so
// that entries of every kind are listed, loaded and chosen alike: the names
// of a map of entries, a list of names in a message, an entry's committed
// demonstration with the same checks (the entry has one, the file says it
// is this environment's), and an environment's parameters from its
// declaration to the choice a spec makes.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "detail/json_fields.h"
#include "plots/data_files.h"
#include "plots/errors.h"
#include "plots/parameters.h"
#include "plots/registry.h"

namespace plots::detail {

// The keys of a std::map of entries, which keeps them sorted.
template <class Map>
std::vector<std::string> sorted_names(const Map& entries) {
  std::vector<std::string> names;
  for (const auto& [name, entry] : entries) names.push_back(name);
  return names;
}

// "a, b, c", or "(none)".
inline std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : ", ") + name;
  return text.empty() ? "(none)" : text;
}

// `load(path)` reads the demo at the entry's resolved `demo_file`.
template <class Loader>
auto load_registered_demo(const std::string& demo_file, const std::string& environment_name, const Loader& load) {
  if (demo_file.empty()) throw InputError("environment " + detail::quoted(environment_name) + " has no committed demonstration");
  auto demo = load(demo_path(demo_file));
  if (demo.environment != environment_name) {
    throw InputError(at(demo.source, "environment") + " is " + detail::quoted(demo.environment) +
                     " but the demo is registered for " + detail::quoted(environment_name));
  }
  return demo;
}

// Sets plots::entry_origin() (plots/registry.h) for its lifetime: load_plugin
// holds one while a plugin registers.
class EntryOrigin {
 public:
  explicit EntryOrigin(std::string origin);
  ~EntryOrigin();
  EntryOrigin(const EntryOrigin&) = delete;
  EntryOrigin& operator=(const EntryOrigin&) = delete;

 private:
  std::string previous_;
};

// "plugin '/x/libtea.so': environment 'tea'", or "environment 'tea'".
inline std::string entry_label(const std::string& kind_and_noun, const std::string& name) {
  const std::string& origin = entry_origin();
  return (origin.empty() ? "" : origin + ": ") + kind_and_noun + " " + quoted(name);
}

// `factory` with the one check every caller needs: it built something. A
// user's factory (a plugin's) that returns a null pointer, or throws
// something that is not a std::exception, is an EnvironmentContractError
// naming the entry (`label`), reported here once instead of a crash
// wherever the environment is used first.
template <class Factory>
Factory checked_factory(Factory factory, std::string label) {
  return [factory = std::move(factory), label = std::move(label)] {
    decltype(factory()) made;
    try {
      made = factory();
    } catch (const std::exception&) {
      throw;
    } catch (...) {
      throw EnvironmentContractError(label + ": the factory threw an exception that is not a std::exception");
    }
    if (!made) throw EnvironmentContractError(label + ": the factory returned no environment (a null pointer)");
    return made;
  };
}

// `make` called with an empty Parameters (`entry.make({})`) as with every
// declared parameter at its default, as default_parameters() gives them;
// a complete Parameters (from resolve_parameters) passes as it is.
template <class Factory>
Factory defaults_when_empty(Factory make, const ParameterSpecs& specs) {
  if (specs.empty()) return make;
  return [make = std::move(make), defaults = default_parameters(specs)](const Parameters& parameters) {
    return make(parameters.empty() ? defaults : parameters);
  };
}

// Prepares an environment entry of either kind (EnvironmentEntry,
// ContinuousEnvironmentEntry) for the registry: an entry with parameters
// must have `configure`, which is kept wrapped so that every environment it
// configures goes through checked_factory and an empty Parameters means the
// defaults; `make` and `record_demo`, when left empty, come from the
// defaults. `label` names the entry (entry_label).
template <class Entry>
void prepare_parameters(Entry& entry, const std::string& label) {
  if (entry.parameters.empty()) return;
  if (!entry.configure) throw Error("registry: " + label + " has parameters but no configure");
  entry.configure = [configure = defaults_when_empty(std::move(entry.configure), entry.parameters),
                     label](const Parameters& parameters) {
    auto configured = configure(parameters);
    if (configured.make) configured.make = checked_factory(std::move(configured.make), label);
    return configured;
  };
  const auto defaults = entry.configure(default_parameters(entry.parameters));
  if (!entry.make) entry.make = defaults.make;
  if (!entry.record_demo) entry.record_demo = defaults.record_demo;
}

// The environment `parsed` (the spec `spec`) chooses of `entry`, an entry of
// either kind: with no parameter given, the entry's own factory and its
// committed demonstration (`load_committed(demo_file, name)`), or for an
// entry without one the demonstration its expert plan records; otherwise
// what `configure` builds for the values, with the demonstration recorded
// from the expert plan for them. Throws InputError for parameters given to
// an entry that takes none, a bad key or value, or values the entry has no
// expert plan for.
template <class Choice, class Entry, class LoadCommitted>
Choice choose_environment(const Entry& entry, const ParsedSpec& parsed, const std::string& spec,
                          const LoadCommitted& load_committed) {
  const std::string owner = "environment " + quoted(entry.name);
  if (entry.parameters.empty() && !parsed.arguments.empty()) {
    throw InputError(owner + " takes no parameters (given: " + quoted(spec) + ")");
  }
  Choice choice;
  choice.name = entry.name;
  choice.parameters = resolve_parameters(entry.parameters, parsed.arguments, owner);
  if (!choice.parameters.any_given()) {
    choice.make = entry.make;
    if (entry.demo_file.empty() && entry.record_demo) {
      choice.demo = entry.record_demo;
      choice.demo_origin = DemoOrigin::recorded;
    } else {
      choice.demo = [load_committed, demo_file = entry.demo_file, name = entry.name] {
        return load_committed(demo_file, name);
      };
    }
    return choice;
  }
  auto configured = entry.configure(choice.parameters);
  if (!configured.record_demo) {
    throw InputError(owner + " has no expert plan to record a demonstration for '" + choice.spec() +
                     "'; give one with --demo");
  }
  choice.make = std::move(configured.make);
  choice.demo = std::move(configured.record_demo);
  choice.demo_origin = DemoOrigin::recorded;
  return choice;
}

// The demo a run of `choice` learns and where it came from: `demo_file`
// read by `load` when one is given, else the demo the spec chooses. Refused
// when it was recorded for another environment; `role` names where the
// environment was given ("--env").
template <class Demo>
struct ChosenDemo {
  Demo demo;
  DemoOrigin origin = DemoOrigin::committed;
};

template <class Choice, class Load>
auto choose_demo(const Choice& choice, const std::string& demo_file, const Load& load, const std::string& role) {
  ChosenDemo<decltype(choice.demo())> chosen;
  if (demo_file.empty()) {
    chosen.demo = choice.demo();
    chosen.origin = choice.demo_origin;
  } else {
    chosen.demo = load(demo_file);
    chosen.origin = DemoOrigin::file;
  }
  if (chosen.demo.environment != choice.name) {
    throw InputError(chosen.demo.source + ": field 'environment' is " + plots::quoted(chosen.demo.environment) + " but " +
                     role + " is " + plots::quoted(choice.name));
  }
  return chosen;
}

}  // namespace plots::detail

// Internal: what the registry and the sections of other kinds share, so
// that entries of every kind are listed and loaded alike: the names of a map
// of entries, a list of names in a message, and an entry's committed
// demonstration with the same checks (the entry has one, the file says it
// is this environment's).
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "detail/json_fields.h"
#include "plots/data_files.h"
#include "plots/errors.h"
#include "plots/parameters.h"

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

}  // namespace plots::detail

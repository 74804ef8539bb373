// Internal: what the registry and the sections of other kinds share, so
// that entries of every kind are listed and loaded alike: the names of a map
// of entries, a list of names in a message, and an entry's committed
// demonstration with the same checks (the entry has one, the file says it
// is this environment's).
#pragma once

#include <string>
#include <vector>

#include "detail/json_fields.h"
#include "plots/data_files.h"
#include "plots/errors.h"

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

}  // namespace plots::detail

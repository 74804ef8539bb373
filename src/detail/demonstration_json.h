// Internal: the JSON pieces common to discrete and continuous demonstration
// files, so both formats read, write and check the observation list, the
// sketch and the alignment identically; what differs (integers or reals, a
// tolerance) stays in each format's own code.
#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "detail/json_fields.h"
#include "plots/demonstration.h"

namespace plots::detail {

// Reads the optional "sketch" and "alignment" members of a demo document
// (types only; SketchAnnotation::validate checks their consistency).
SketchAnnotation parse_sketch_annotation(const nlohmann::json& document, const std::string& source);

// The "sketch" and "alignment" lines of a stored demo, each ending in ",\n",
// or nothing when absent.
std::string sketch_annotation_lines(const SketchAnnotation& structure);

// Checks the shape of observations[t] of a demo document: an array, not
// empty, as long as observations[0]. Returns its field name,
// "observations[t]", for the messages about its values.
std::string check_observation_row(const nlohmann::json& observations, std::size_t t, const std::string& source);

// The "observations" member of a stored demo, one observation a line, each
// written by `format`.
template <class Observations, class Format>
std::string observation_lines(const Observations& observations, const Format& format) {
  std::string text = "  \"observations\": [\n";
  for (std::size_t t = 0; t < observations.size(); ++t) {
    text += "    " + format(observations[t]);
    text += (t + 1 < observations.size()) ? ",\n" : "\n";
  }
  return text + "  ]\n";
}

// Throws InputError naming the demo's file unless every observation has
// `size` values, the length environment `environment` observes.
template <class Observations>
void check_observation_sizes(const Observations& observations, std::size_t size, const std::string& source,
                             const std::string& environment) {
  for (std::size_t t = 0; t < observations.size(); ++t) {
    const auto length = static_cast<std::size_t>(observations[t].size());
    if (length != size) {
      throw InputError(at(source, indexed("observations", t)) + " has " + std::to_string(length) +
                       " values but environment " + detail::quoted(environment) + " observes " + std::to_string(size));
    }
  }
}

}  // namespace plots::detail

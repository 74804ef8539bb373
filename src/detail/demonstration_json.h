// Internal: the JSON pieces common to discrete and continuous demonstration
// files, so both formats read and write sketch and alignment identically.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "plots/demonstration.h"

namespace plots::detail {

// Reads the optional "sketch" and "alignment" members of a demo document
// (types only; SketchAnnotation::validate checks their consistency).
SketchAnnotation parse_sketch_annotation(const nlohmann::json& document, const std::string& source);

// The "sketch" and "alignment" lines of a stored demo, each ending in ",\n",
// or nothing when absent.
std::string sketch_annotation_lines(const SketchAnnotation& structure);

}  // namespace plots::detail

#include "detail/demonstration_json.h"

#include <limits>

namespace plots {

namespace detail {

SketchAnnotation parse_sketch_annotation(const nlohmann::json& document, const std::string& source) {
  SketchAnnotation structure;
  if (auto it = document.find("sketch"); it != document.end() && !it->is_null()) {
    expect_array(*it, source, "sketch");
    std::vector<std::string> sketch;
    for (std::size_t j = 0; j < it->size(); ++j) sketch.push_back(expect_string((*it)[j], source, indexed("sketch", j)));
    structure.sketch = std::move(sketch);
  }
  if (auto it = document.find("alignment"); it != document.end() && !it->is_null()) {
    expect_array(*it, source, "alignment");
    std::vector<std::size_t> alignment;
    for (std::size_t j = 0; j < it->size(); ++j) {
      const long long start =
          expect_integer((*it)[j], source, indexed("alignment", j), 0, std::numeric_limits<long long>::max());
      alignment.push_back(static_cast<std::size_t>(start));
    }
    structure.alignment = std::move(alignment);
  }
  return structure;
}

std::string check_observation_row(const nlohmann::json& observations, std::size_t t, const std::string& source) {
  const std::string field = indexed("observations", t);
  const nlohmann::json& row = observations[t];
  expect_array(row, source, field);
  if (row.empty()) throw InputError(at(source, field) + " is an empty observation");
  if (t > 0 && row.size() != observations[0].size()) {
    throw InputError(at(source, field) + " has " + std::to_string(row.size()) + " values but observations[0] has " +
                     std::to_string(observations[0].size()));
  }
  return field;
}

std::string sketch_annotation_lines(const SketchAnnotation& structure) {
  std::string text;
  if (structure.sketch) text += "  \"sketch\": " + nlohmann::json(*structure.sketch).dump() + ",\n";
  if (structure.alignment) text += "  \"alignment\": " + nlohmann::json(*structure.alignment).dump() + ",\n";
  return text;
}

}  // namespace detail
}  // namespace plots

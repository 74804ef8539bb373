#include <algorithm>
#include <map>

#include "plots/benchmark.h"

namespace plots {

std::optional<double> information_bound(const SketchAnnotation& structure, std::size_t horizon, int num_actions) {
  if (!structure.sketch || !structure.alignment || structure.alignment->size() != structure.sketch->size()) {
    return std::nullopt;
  }
  const std::vector<std::string>& sketch = *structure.sketch;
  const std::vector<std::size_t>& starts = *structure.alignment;
  // Steps before the first element belong to no subtask: all new.
  std::size_t unseen = sketch.empty() ? horizon : std::min(starts.front(), horizon);
  std::map<std::string, std::size_t> first_length;  // by label
  for (std::size_t i = 0; i < sketch.size(); ++i) {
    const std::size_t end = i + 1 < sketch.size() ? starts[i + 1] : horizon;
    const std::size_t length = end > starts[i] ? end - starts[i] : 0;
    const auto [it, fresh] = first_length.emplace(sketch[i], length);
    unseen += fresh ? length : (length > it->second ? length - it->second : 0);
  }
  return 1.0 + static_cast<double>(unseen) * (static_cast<double>(num_actions) - 1.0) / 2.0;
}

}  // namespace plots

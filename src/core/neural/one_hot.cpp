#include "plots/internal/neural/one_hot.h"

#include <algorithm>

namespace plots::neural {

OneHotEncoder::OneHotEncoder(std::size_t features) : vocabulary_(features) {}

void OneHotEncoder::encode(const std::int32_t* values, Slot* slots) {
  if (reference_.empty()) reference_.assign(values, values + vocabulary_.size());
  for (std::size_t f = 0; f < vocabulary_.size(); ++f) {
    const std::int32_t value = values[f];
    if (value == reference_[f]) {
      slots[f] = kNoSlot;
      continue;
    }
    auto& known = vocabulary_[f];
    auto it = std::lower_bound(known.begin(), known.end(), value,
                               [](const std::pair<std::int32_t, Slot>& entry, std::int32_t v) { return entry.first < v; });
    if (it == known.end() || it->first != value) it = known.insert(it, {value, next_slot_++});
    slots[f] = it->second;
  }
}

}  // namespace plots::neural

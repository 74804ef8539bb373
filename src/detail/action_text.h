// Internal: action sequences and observations as text for messages, one
// way everywhere (the runner's errors, isolation's reports, --check).
#pragma once

#include <string>
#include <vector>

#include "plots/environment.h"

namespace plots::detail {

// "[3 0 2]" for a short list of values; the first and last ten of a long
// one, with how many were left out.
template <class Value>
std::string describe_values(const std::vector<Value>& values) {
  constexpr std::size_t kShown = 10;
  std::string text = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (values.size() > 2 * kShown && i == kShown) {
      text += " ... (" + std::to_string(values.size() - 2 * kShown) + " more)";
      i = values.size() - kShown;
    }
    text += (i == 0 ? "" : " ") + std::to_string(values[i]);
  }
  return text + "]";
}

inline std::string describe_actions(const std::vector<Action>& actions) { return describe_values(actions); }
inline std::string describe_observation(const Observation& observation) { return describe_values(observation); }

}  // namespace plots::detail

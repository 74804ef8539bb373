// Internal: real numbers as error messages print them, with all 17
// significant digits, so a value refused for being out of bounds never looks
// equal to its bound.
#pragma once

#include <sstream>
#include <string>

namespace plots::detail {

inline std::string message_number(double value) {
  std::ostringstream text;
  text.precision(17);
  text << value;
  return text.str();
}

}  // namespace plots::detail

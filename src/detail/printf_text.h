// Internal: printf into a string, so that text a library builds (the run
// summaries plots-run prints) keeps the printf formats the tools used.
#pragma once

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <string>

namespace plots::detail {

inline std::string printf_text(const char* format, ...) __attribute__((format(printf, 1, 2)));
inline std::string printf_text(const char* format, ...) {
  va_list arguments;
  va_start(arguments, format);
  va_list again;
  va_copy(again, arguments);
  const int size = std::vsnprintf(nullptr, 0, format, arguments);
  va_end(arguments);
  std::string text(static_cast<std::size_t>(std::max(size, 0)) + 1, '\0');
  std::vsnprintf(text.data(), text.size(), format, again);
  va_end(again);
  text.resize(text.size() - 1);
  return text;
}

}  // namespace plots::detail

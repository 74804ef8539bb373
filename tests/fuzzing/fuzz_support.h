// Shared by the libFuzzer harnesses: every parser must either accept an
// input or refuse it with plots::InputError; anything else (a crash, a
// sanitizer report, another exception type, a hang) is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "plots/errors.h"

namespace plots::fuzzing {

// The fuzzer's bytes as the text a loader would have read from a file.
inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs `parse`; InputError is the documented answer to bad input, so it is
// swallowed. Any other exception escapes and libFuzzer reports it.
template <class Parse>
void expect_accepted_or_refused(const Parse& parse) {
  try {
    parse();
  } catch (const InputError&) {
  }
}

}  // namespace plots::fuzzing

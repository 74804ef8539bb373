// Fuzzes the discrete demonstration loader (parse_demonstration).
#include "fuzz_support.h"
#include "plots/demonstration.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  plots::fuzzing::expect_accepted_or_refused(
      [&] { plots::parse_demonstration(plots::fuzzing::text_of(data, size), "fuzz.json"); });
  return 0;
}

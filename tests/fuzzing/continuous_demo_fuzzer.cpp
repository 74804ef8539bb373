// Fuzzes the continuous demonstration loader (parse_continuous_demonstration).
#include "fuzz_support.h"
#include "plots/continuous/demonstration.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  plots::fuzzing::expect_accepted_or_refused(
      [&] { plots::parse_continuous_demonstration(plots::fuzzing::text_of(data, size), "fuzz.json"); });
  return 0;
}

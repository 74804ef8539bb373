// Fuzzes the plan file loader (parse_plan_file).
#include "fuzz_support.h"
#include "plots/plan_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  plots::fuzzing::expect_accepted_or_refused(
      [&] { plots::parse_plan_file(plots::fuzzing::text_of(data, size), "fuzz.plan.json"); });
  return 0;
}

// Fuzzes the Craft recipes loader (parse_craft_cookbook).
#include "fuzz_support.h"
#include "plots/domains/craft.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  plots::fuzzing::expect_accepted_or_refused(
      [&] { plots::parse_craft_cookbook(plots::fuzzing::text_of(data, size), "fuzz_recipes.json"); });
  return 0;
}

// Fuzzes the Craft task loader (parse_craft_task) against the shipped
// recipes file, and builds the world of every task it accepts.
#include <memory>

#include "fuzz_support.h"
#include "plots/data_files.h"
#include "plots/domains/craft.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto cookbook =
      std::make_shared<const plots::CraftCookbook>(plots::load_craft_cookbook(plots::data_path("craft/recipes.json")));
  plots::fuzzing::expect_accepted_or_refused([&] {
    auto task = std::make_shared<const plots::CraftTask>(
        plots::parse_craft_task(plots::fuzzing::text_of(data, size), "fuzz_task.json", "fuzz", cookbook));
    plots::CraftWorld world(task);
    world.reset();
  });
  return 0;
}

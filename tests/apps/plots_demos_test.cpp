// plots-demos as a user runs it: the committed demos are up to date, --write
// regenerates them and warns about steps an observer cannot learn, a
// plugin's demos are checked too.
#include <catch2/catch.hpp>

#include <filesystem>

#include "support/test_support.h"

using Catch::Contains;
using plots::testing::run_command;

namespace {
const std::string kDemos = PLOTS_DEMOS_PATH;
}  // namespace

TEST_CASE("plots-demos finds every committed demo up to date") {
  const auto result = run_command(kDemos);
  CHECK(result.exit_code == 0);
  CHECK_THAT(result.output, Contains("ok     ") && Contains("island.json") && Contains("cpr.json") &&
                                Contains("arm.json") && !Contains("stale"));
}

TEST_CASE("plots-demos --write regenerates a demo and warns about expert steps that change nothing visible") {
  const std::string directory = plots::testing::scratch_path("demos-written");
  std::filesystem::create_directories(directory);
  const auto written = run_command(kDemos + " --write --env piano --env chain --out " + directory);
  CHECK(written.exit_code == 0);
  CHECK(plots::read_text_file(directory + "/piano.json") ==
        plots::read_text_file(std::string(PLOTS_SOURCE_DIR) + "/data/demos/piano.json"));
  // Piano's expert waits (a silent rest move at the start and before every
  // figure) leave what is heard unchanged; no chain step does.
  CHECK_THAT(written.output, Contains("warning: " + directory +
                                      "/piano.json: expert steps 0, 1, 9, 17, 25, 33, 41, 49, 57 leave the observation "
                                      "unchanged"));
  CHECK_THAT(written.output, !Contains("chain.json: expert step"));

  const auto stale = run_command("echo '{}' > " + directory + "/chain.json && " + kDemos + " --env chain --out " +
                                 directory);
  CHECK(stale.exit_code == 1);
  CHECK_THAT(stale.output, Contains("stale  " + directory + "/chain.json"));
  CHECK(run_command(kDemos + " --out /nonexistent/folder").exit_code == 2);
}

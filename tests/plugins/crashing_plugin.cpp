// A plugin of environments that crash, abort, throw 42, hang or are not
// deterministic (tests/support/misbehaving_environments.h): what isolation
// in plots-bench and plots-run --check is tested on.
#include <plots/plots.h>

#include "support/misbehaving_environments.h"

namespace {

void register_crashing(plots::Registry& registry, const plots::PluginContext&) {
  plots::testing::add_misbehaving_environments(registry);
}

}  // namespace

PLOTS_PLUGIN(register_crashing)

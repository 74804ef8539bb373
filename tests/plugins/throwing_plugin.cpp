// A plugin whose register function fails with an input error (say, its data
// file is missing) after adding an entry.
#include <plots/plots.h>

namespace {

void register_throwing(plots::Registry& registry, const plots::PluginContext& context) {
  registry.add(plots::AgentEntry{"throwing-plugin-agent", "added before the failure",
                                 [](const plots::Parameters&) { return std::make_unique<plots::PlanSearchAgent>(); },
                                 {}, {}, std::nullopt});
  throw plots::InputError(context.directory + "/missing.json: cannot open file for reading");
}

}  // namespace

PLOTS_PLUGIN(register_throwing)

// A plugin that registers an environment under a name the built-in registry
// already has ("chain"), after one that is new.
#include <plots/plots.h>

namespace {

void register_duplicate(plots::Registry& registry, const plots::PluginContext&) {
  plots::AgentEntry fresh{"duplicate-plugin-agent", "added before the clash",
                          [](const plots::Parameters&) { return std::make_unique<plots::PlanSearchAgent>(); },
                          {}, {}, std::nullopt};
  registry.add(std::move(fresh));
  plots::AgentEntry clash{"bps", "a second bps",
                          [](const plots::Parameters&) { return std::make_unique<plots::PlanSearchAgent>(); },
                          {}, {}, std::nullopt};
  registry.add(std::move(clash));
}

}  // namespace

PLOTS_PLUGIN(register_duplicate)

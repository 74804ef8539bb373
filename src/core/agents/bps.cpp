// Registers plain Backtracking Procedure Search, the baseline every PLOTS
// agent extends.
#include "plots/plan_search.h"
#include "plots/registry.h"

namespace plots::registrars {

void register_bps_agent(Registry& registry) {
  registry.add(AgentEntry{"bps",
                          "Backtracking Procedure Search: uniform among untried actions, backtracks at dead ends",
                          [](const Parameters&) { return std::make_unique<PlanSearchAgent>(); },
                          /*parameters=*/{}, /*needs=*/{}, /*table1_column=*/3,
                          /*benchmarked_by_default=*/true, AgentFamily::plan_search});
}

}  // namespace plots::registrars

#include "plots/agents/oracle.h"

#include <algorithm>
#include <map>
#include <string>

#include "plots/errors.h"
#include "plots/registry.h"

namespace plots {

void OracleAlignment::start(const Task& task) {
  if (!task.structure.sketch || !task.structure.alignment) {
    throw InputError("agent 'oracle' (BPSOSA) needs the demonstration's sketch and oracle alignment, but " +
                     task.demo_source + " has no field '" + (task.structure.sketch ? "alignment" : "sketch") +
                     "'; use 'sketch', 'nosketch' or 'bps' for it");
  }
  const std::vector<std::string>& sketch = *task.structure.sketch;
  const std::vector<std::size_t>& alignment = *task.structure.alignment;
  if (alignment.size() != sketch.size()) {
    throw InputError(task.demo_source + ": field 'alignment' has " + std::to_string(alignment.size()) +
                     " entries but 'sketch' has " + std::to_string(sketch.size()));
  }
  element_start_ = alignment;
  element_length_.assign(sketch.size(), 0);
  label_of_.assign(sketch.size(), 0);
  ordinal_.assign(sketch.size(), 0);
  instances_.clear();
  std::map<std::string, std::size_t> label_ids;
  for (std::size_t i = 0; i < sketch.size(); ++i) {
    const std::size_t end = i + 1 < sketch.size() ? alignment[i + 1] : task.horizon;
    element_length_[i] = end > alignment[i] ? end - alignment[i] : 0;
    const auto [it, fresh] = label_ids.try_emplace(sketch[i], instances_.size());
    if (fresh) instances_.emplace_back();
    label_of_[i] = it->second;
    ordinal_[i] = instances_[it->second].size();
    instances_[it->second].push_back(i);
  }
}

std::optional<Action> OracleAlignment::suggest(const std::vector<Action>& plan, const std::vector<bool>& failed,
                                               Rng&) {
  const std::size_t step = plan.size();
  if (element_start_.empty() || step < element_start_.front()) return std::nullopt;
  const auto after = std::upper_bound(element_start_.begin(), element_start_.end(), step);
  const auto element = static_cast<std::size_t>(after - element_start_.begin()) - 1;
  const std::size_t offset = step - element_start_[element];
  // Earlier instances end at or before this element's start <= step, so
  // their actions are all in the plan.
  const std::vector<std::size_t>& instances = instances_[label_of_[element]];
  for (std::size_t k = 0; k < ordinal_[element]; ++k) {
    const std::size_t earlier = instances[k];
    if (offset >= element_length_[earlier]) continue;
    const Action action = plan[element_start_[earlier] + offset];
    if (static_cast<std::size_t>(action) < failed.size() && failed[static_cast<std::size_t>(action)]) continue;
    return action;
  }
  return std::nullopt;
}

namespace registrars {

void register_oracle_agent(Registry& registry) {
  AgentEntry entry{"oracle",
                          "BPSOSA: BPS given the oracle sketch alignment; repeats a label's first instance "
                          "(needs sketch and alignment)",
                          [](const Parameters&) {
                            return std::make_unique<PlanSearchAgent>(std::make_unique<OracleAlignment>());
                          },
                          /*parameters=*/{}, AgentNeeds{/*sketch=*/true, /*alignment=*/true}, /*table1_column=*/4,
                          /*benchmarked_by_default=*/true, AgentFamily::plan_search};
  entry.reads = DemonstrationUse::alignment;
  registry.add(std::move(entry));
}

}  // namespace registrars
}  // namespace plots

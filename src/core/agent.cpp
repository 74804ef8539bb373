#include "plots/agent.h"

namespace plots {

std::optional<std::string> AgentNeeds::unmet(const SketchAnnotation& structure, const std::string& demo_source) const {
  if (sketch && !structure.sketch) return demo_source + " has no sketch";
  if (alignment && !structure.alignment) return demo_source + " has no alignment";
  return std::nullopt;
}

}  // namespace plots

#include "plots/environment.h"

namespace plots {

std::vector<Observation> rollout(Environment& environment, const std::vector<Action>& plan) {
  std::vector<Observation> observations;
  observations.reserve(plan.size() + 1);
  observations.push_back(environment.reset());
  for (Action action : plan) observations.push_back(environment.step(action));
  return observations;
}

}  // namespace plots

#include "plots/environment.h"

namespace plots {

Observation Environment::apply(Action action) {
  // The two defaults call each other; an environment that overrides neither
  // would recurse until the stack ends.
  if (inside_default_apply_) throw Error("this environment overrides neither apply() nor apply_into()");
  inside_default_apply_ = true;
  Observation next;
  try {
    apply_into(action, next);
  } catch (...) {
    inside_default_apply_ = false;
    throw;
  }
  inside_default_apply_ = false;
  return next;
}

void Environment::throw_action_out_of_range(Action action) const {
  throw ActionOutOfRange("action " + std::to_string(action) + " is out of range: this environment has " +
                         std::to_string(num_actions()) + " actions (0.." + std::to_string(num_actions() - 1) + ")");
}

void Environment::save_state(std::vector<std::int64_t>& /*words*/) const {
  throw Error("this environment does not support snapshots (supports_snapshots() is false)");
}

void Environment::restore_state(const std::int64_t* /*words*/, std::size_t /*count*/) {
  throw Error("this environment does not support snapshots (supports_snapshots() is false)");
}

std::vector<Observation> rollout(Environment& environment, const std::vector<Action>& plan) {
  std::vector<Observation> observations;
  observations.reserve(plan.size() + 1);
  observations.push_back(environment.reset());
  for (Action action : plan) observations.push_back(environment.step(action));
  return observations;
}

}  // namespace plots

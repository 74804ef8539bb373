// The simulator interface. A plots environment is deterministic and
// resettable: the same action sequence from reset() always yields the same
// observations. Observations are flat integer vectors compared by exact
// equality, which is what "the agent reproduced the demonstrated observation"
// means in a discrete domain. Only the EpisodeRunner resets or steps an
// environment; agents never hold one.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "plots/errors.h"

namespace plots {

using Action = int;

// What a camera (or a microphone) would record at one moment. Its length is
// fixed per environment (Environment::observation_size()).
using Observation = std::vector<std::int32_t>;

struct ObservationHash {
  std::size_t operator()(const Observation& observation) const noexcept {
    // FNV-1a over the values: cheap, deterministic across runs and platforms.
    std::uint64_t hash = 1469598103934665603ull;
    for (std::int32_t value : observation) {
      hash ^= static_cast<std::uint32_t>(value);
      hash *= 1099511628211ull;
    }
    return static_cast<std::size_t>(hash);
  }
};

class Environment {
 public:
  virtual ~Environment() = default;

  // Number of discrete actions; valid actions are 0 .. num_actions() - 1.
  // Constant over the environment's life.
  virtual int num_actions() const = 0;

  // A short human name for an action, e.g. "left" or "press_thumb". Must be
  // defined for every valid action and stable across instances.
  virtual std::string action_name(Action action) const = 0;

  // Length of every observation this environment returns.
  virtual std::size_t observation_size() const = 0;

  // Puts the simulator in its initial state and returns the initial
  // observation. Must be callable any number of times; the result must be the
  // same every time.
  virtual Observation reset() = 0;

  // Applies one action and returns the next observation. Refuses an action
  // out of range with ActionOutOfRange before touching the state, so an
  // environment implementer cannot forget the check.
  Observation step(Action action) {
    if (action < 0 || action >= num_actions()) {
      throw ActionOutOfRange("action " + std::to_string(action) +
                             " is out of range: this environment has " +
                             std::to_string(num_actions()) + " actions (0.." +
                             std::to_string(num_actions() - 1) + ")");
    }
    return apply(action);
  }

  // A text picture of the current state for people (`plots-run --render`).
  // The default says that the environment has none.
  static constexpr const char* kNoRendering = "(this environment has no rendering)\n";
  virtual std::string render() const { return kNoRendering; }

 protected:
  // The transition, called by step() with a valid action. Must be
  // deterministic: its result depends only on the actions since reset().
  virtual Observation apply(Action action) = 0;
};

using EnvironmentFactory = std::function<std::unique_ptr<Environment>()>;

// Convenience for tests, demo recording and replay checks: runs `plan` from
// reset() and returns every observation, the initial one included.
std::vector<Observation> rollout(Environment& environment, const std::vector<Action>& plan);

}  // namespace plots

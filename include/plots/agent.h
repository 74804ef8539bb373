// The agent interface. An agent proposes the action for the current step
// and hears whether it reproduced the demonstrated observation. It never
// sees the demonstrator's actions (the demonstration holds none) and it
// never holds an environment: the EpisodeRunner resets and steps, and counts
// every episode and step, so an agent cannot learn for free.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "plots/demonstration.h"
#include "plots/environment.h"
#include "plots/export.h"
#include "plots/rng.h"

namespace plots {

// What an agent is told about the task before learning. The runner keeps
// its own copy of the demonstration and judges every step against it.
struct PLOTS_API Task {
  int num_actions = 0;
  std::vector<std::string> action_names;
  std::size_t horizon = 0;        // number of actions in the procedure
  SketchAnnotation structure;     // the demo's sketch and alignment, if any
  std::string demo_source;        // for error messages ("needs a sketch: FILE has none")
  std::string environment;        // the registered name, for per-domain defaults
  // The demonstrated observations (demonstration[0] is the reset
  // observation). Learning from observation shows them to every agent, but
  // only an imitation learner trains on them directly (GAIL's
  // discriminator). The plan-search agents and the other baselines learn
  // from the runner's verdicts alone and must not read them:
  // tests/core/baselines/demonstration_use_test.cpp checks that every
  // registered agent either refuses to run without them or runs the same.
  std::vector<Observation> demonstration;
};

// Counters an agent reports about its own work, e.g. "backtracks" or
// "hypotheses_created". Names are snake_case; values are totals.
using AgentStats = std::map<std::string, long long>;

class PLOTS_API Agent {
 public:
  virtual ~Agent() = default;

  // Called once before the first episode. Throws InputError if the task
  // lacks something the agent needs (a sketch, an alignment), naming the
  // demo source.
  virtual void start(const Task& task) = 0;

  // Called before every episode. Returns false when the agent has
  // established that no plan reproduces the demonstration (its search space
  // is exhausted); the runner then stops without resetting again.
  virtual bool begin_episode() = 0;

  // The action to take at 0-based `step`, having seen `observation` (the
  // environment's current one: the reset observation for step 0). All
  // randomness must come from `rng`, which the runner seeds.
  virtual Action propose(std::size_t step, const Observation& observation, Rng& rng) = 0;

  // The outcome of the action just proposed: the observation it produced and
  // whether that equals the demonstrated one. After a mismatch the episode
  // ends; after a match at the last step the procedure is learned.
  virtual void observe(std::size_t step, Action action, const Observation& next, bool matched) = 0;

  // Optional, for speed. Called after begin_episode() returned true: how many
  // of this episode's first actions the agent will take exactly as the
  // previous episode took them. All of them matched then, so this must not
  // exceed the previous episode's matched steps (0 in the first episode).
  // The runner takes those steps for the agent without calling propose() or
  // observe() (restoring a snapshot, or resetting and replaying them), counts
  // them as steps of this episode, and first calls propose() for step n.
  // Afterwards the agent must stand where proposing and observing those
  // steps would have left it. Whether the runner restores or replays, the
  // agent sees the same calls, so snapshots change no count. The default, 0,
  // asks for nothing.
  virtual std::size_t repeated_steps() { return 0; }

  // Counters for the result; "backtracks" is reported in LearnResult.
  virtual AgentStats stats() const { return {}; }
};

// What an agent needs from a demonstration beyond its observations, declared
// by its registry entry so that tools can tell "not applicable" from an
// error before running anything.
struct PLOTS_API AgentNeeds {
  bool sketch = false;
  bool alignment = false;

  // Why an agent with these needs cannot learn a demo with `structure`
  // ("DEMO has no sketch"), or nullopt when it can.
  std::optional<std::string> unmet(const SketchAnnotation& structure, const std::string& demo_source) const;
};

}  // namespace plots

// The continuous agent interface. An optimiser such as COBYLA evaluates its
// objective many times per demonstrated step, and every evaluation is an
// episode: reset, replay the learned prefix, try the candidate action. So
// instead of proposing one action at a time (plots::Agent), a continuous
// agent is handed an EpisodeOracle by the runner. The oracle's only
// operation runs one counted episode for a given action sequence and says
// how close each observation came to the demonstration; the agent never
// holds the environment, never sees the demonstrated observations, and
// cannot run an episode the runner does not count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "plots/agent.h"
#include "plots/continuous/environment.h"
#include "plots/demonstration.h"
#include "plots/errors.h"
#include "plots/export.h"
#include "plots/rng.h"

namespace plots {

// What an agent is told before it starts. The demonstrated observations
// stay with the runner, which judges every episode.
struct PLOTS_API ContinuousTask {
  ActionBounds bounds;                     // the action box
  std::vector<std::string> action_names;   // one per action component
  std::size_t observation_dimension = 0;
  std::size_t horizon = 0;                 // number of actions in the procedure
  double tolerance = 0.0;                  // l2 distance within which a step matches
  SketchAnnotation structure;              // the demo's sketch and alignment, if any
  std::string demo_source;                 // for error messages

  std::size_t action_dimension() const { return static_cast<std::size_t>(bounds.lower.size()); }
};

// What one episode showed. The episode stops after the first action whose
// observation is not within tolerance, as a discrete episode ends at the
// first mismatch, so observations.size() is matched or matched + 1.
struct PLOTS_API EpisodeReport {
  // observations[i] is the observation after action i.
  std::vector<ContinuousObservation> observations;
  // distances[i] = ||observations[i] - demonstrated observation i + 1||_2.
  std::vector<double> distances;
  // Number of leading actions whose observation was within tolerance.
  std::size_t matched = 0;
  // True when this episode reproduced the whole demonstration.
  bool complete = false;
};

// Thrown by EpisodeOracle::run_episode when no episode may run any more:
// the episode budget is spent, an earlier episode already reproduced the
// whole demonstration, or the run's stop token was set. The runner catches
// it and ends the learning run, so an agent may simply let it propagate.
class PLOTS_API NoEpisodesLeft : public Error {
 public:
  using Error::Error;
};

// The agent's only access to the environment. Constructed by the runner
// for one learning run and valid only during ContinuousAgent::search; it
// resets, steps and counts.
class PLOTS_API EpisodeOracle {
 public:
  EpisodeOracle(const EpisodeOracle&) = delete;
  EpisodeOracle& operator=(const EpisodeOracle&) = delete;

  // Runs one counted episode: reset, then `actions` in order, stopping after
  // the first one that misses the tolerance. `actions` must hold between 1
  // and horizon() actions, each inside the bounds (ActionOutOfRange
  // otherwise, before anything is counted). Throws NoEpisodesLeft when
  // episodes_remaining() is 0, the demonstration is already reproduced, or
  // the run was asked to stop.
  EpisodeReport run_episode(const std::vector<ContinuousAction>& actions);

  std::uint64_t episodes_used() const;
  std::uint64_t episodes_remaining() const;
  std::size_t horizon() const;

 private:
  friend class ContinuousEpisodeRunner;
  struct State;
  explicit EpisodeOracle(State& state) : state_(state) {}
  State& state_;
};

class PLOTS_API ContinuousAgent {
 public:
  virtual ~ContinuousAgent() = default;

  // Called once before any episode. Throws InputError if the task lacks
  // something the agent needs (a sketch, an alignment), naming the demo
  // source.
  virtual void start(const ContinuousTask& task) = 0;

  // Searches for a plan by running episodes through `oracle`, and returns
  // when an episode has reproduced the whole demonstration or the agent
  // gives up. It must terminate: every path through it either runs an
  // episode (of which there are finitely many) or gets closer to returning.
  // All randomness comes from `rng`, which the runner seeds.
  virtual void search(EpisodeOracle& oracle, Rng& rng) = 0;

  // Counters for the result, e.g. "backtracks" (back-ups) or
  // "seeded_starts". Names are snake_case; values are totals.
  virtual AgentStats stats() const { return {}; }
};

}  // namespace plots

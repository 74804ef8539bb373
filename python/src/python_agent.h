// An agent written in Python, seen by the C++ EpisodeRunner as a
// plots::Agent: the runner still resets and steps the environment and counts
// the episodes; the Python object only chooses actions. Its protocol:
//   start(task)            task: a dict of num_actions, action_names, horizon,
//                          sketch, alignment, environment and demonstration
//                          (the demonstrated observations; never actions)
//   begin_episode() -> bool   False: no plan exists, the run ends
//   propose(step, observation, rng) -> action   rng: a random.Random the
//                          runner's seed seeds (all randomness from it)
//   observe(step, action, next_observation, matched)
// and optionally repeated_steps() -> int and stats() -> dict of ints (the
// Agent contract of plots/agent.h). Every call takes the GIL; an exception
// the Python code raises is kept (take_raised_python_error) and re-raised as
// itself by learn().
#pragma once

#include <nanobind/nanobind.h>

#include <string>

#include "plots/agent.h"

namespace plots::python {

class PythonAgent final : public Agent {
 public:
  // `agent`: an instance (with propose), or a class or callable that makes
  // one. Throws InputError naming what is missing. Needs the GIL.
  explicit PythonAgent(nanobind::object agent);
  ~PythonAgent() override;

  // The agent's `name` (a str), else its class's name.
  const std::string& name() const { return name_; }

  void start(const Task& task) override;
  bool begin_episode() override;
  Action propose(std::size_t step, const Observation& observation, Rng& rng) override;
  void observe(std::size_t step, Action action, const Observation& next, bool matched) override;
  std::size_t repeated_steps() override;
  AgentStats stats() const override;

 private:
  nanobind::object agent_;
  nanobind::object random_;  // random.Random, seeded from the runner's rng at the first propose()
  std::string name_;
};

}  // namespace plots::python

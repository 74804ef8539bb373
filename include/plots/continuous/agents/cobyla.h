// The COBYLA agents of the paper's continuous extension. Step by step, a
// derivative-free local search (NLopt's LN_COBYLA, within the action bounds)
// minimises the l2 distance between the observation the candidate action
// reaches and the demonstrated one; every objective evaluation is one
// episode (reset, replay the learned prefix, try the candidate), and a step
// is accepted as soon as an episode matches it within tolerance.
//
// `cobyla` starts every search from a uniformly random action. `cobyla-sketch`
// starts from the action its subtask hypothesis predicts: for a step at
// offset k of a sketch element labelled L (by the demo's alignment), the
// action learned at offset k of the latest earlier element labelled L.
// Because observations only match within tolerance, that action rarely
// reproduces the step exactly, but it starts the search near a solution
// (the paper: about half the episodes of random starts). Where there is no
// earlier instance, it continues the motion the plan has made so far within
// the element (continue_motion: the latest change of action extrapolated),
// and only an element's first step starts at random. It reads the plan it
// learned and the alignment, never a demonstrated action.
//
// A step that no search matches within its evaluation budget makes the
// agent back up: the previous step is re-solved from a fresh random start
// and the search resumes from there. After a bounded number of back-ups the
// agent gives up, and the runner reports the longest matched prefix.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "plots/continuous/agent.h"
#include "plots/export.h"
#include "plots/parameters.h"

namespace plots {

struct PLOTS_API CobylaOptions {
  // Start from the sketch hypothesis's action where it has one (cobyla-sketch).
  bool seed_from_sketch = false;
  // Episodes one step's search may spend before it counts as failed.
  std::size_t evaluations_per_step = 60;
  // Back-ups allowed in one learning run before the agent gives up.
  std::size_t max_backups = 40;
  // COBYLA's initial trust-region radius, as a fraction of each component's
  // range: large for a random start (the solution may be anywhere in the
  // box), small for a hypothesis's start (the solution should be near).
  double random_start_step = 0.25;
  double seeded_start_step = 0.05;
  // Where no earlier instance offers a hypothesis (and on no retry), start
  // from where the plan's latest motion leads instead of at random: the
  // latest change of action extrapolated, within the subtask when the demo
  // has an alignment (continuation_start). On for cobyla-sketch.
  bool continue_motion = false;
};

class PLOTS_API CobylaAgent final : public ContinuousAgent {
 public:
  explicit CobylaAgent(CobylaOptions options = {});

  // Throws InputError if seed_from_sketch is set and the demonstration has no
  // sketch with an alignment (naming the demo source).
  void start(const ContinuousTask& task) override;
  void search(EpisodeOracle& oracle, Rng& rng) override;
  AgentStats stats() const override;

  const CobylaOptions& options() const { return options_; }

 private:
  // The start the subtask hypothesis proposes for `step`, if any.
  std::optional<ContinuousAction> hypothesis_start(std::size_t step, const std::vector<ContinuousAction>& plan) const;
  // The start continuing the plan's latest motion proposes for `step`, and
  // its trust-region radius per component, if any.
  std::optional<std::pair<ContinuousAction, Eigen::VectorXd>> continuation_start(
      std::size_t step, const std::vector<ContinuousAction>& plan) const;
  ContinuousAction random_start(Rng& rng) const;

  CobylaOptions options_;
  ContinuousTask task_;
  // sketch_element_of_step_[t] = index of the sketch element step t belongs to.
  std::vector<std::size_t> sketch_element_of_step_;
  AgentStats stats_;
};

// The registered variants' parameters (evaluations_per_step, max_backups,
// defaults as in CobylaOptions) and the agent they make.
PLOTS_API ParameterSpecs cobyla_parameters(bool seed_from_sketch);
PLOTS_API std::unique_ptr<ContinuousAgent> make_cobyla_agent(bool seed_from_sketch, const Parameters& parameters);

}  // namespace plots

// A synthetic procedure family for tests and scale work: a chain of
// `horizon` steps where, at each step, exactly one of `num_actions` actions
// advances and every other action falls off the chain. Optionally some steps
// are aliased (a decoy action gives the same observation but dooms the run a
// few steps later, which forces backtracking), and optionally the correct
// actions are generated from a sketch so subtasks repeat.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "plots/demonstration.h"
#include "plots/environment.h"
#include "plots/export.h"

namespace plots {

struct PLOTS_API ChainSpec {
  int num_actions = 5;
  // Number of actions in the procedure; ignored when `sketch` is given (the
  // subtasks' lengths then decide it).
  std::size_t horizon = 60;
  // Draws the correct actions (and subtask contents, decoys).
  std::uint64_t seed = 1;
  // Every `alias_every`-th step (0 = none) has a decoy action that yields the
  // same observation as the correct one but leaves the chain in a doomed
  // state: `alias_depth` steps later no action matches.
  std::size_t alias_every = 0;
  std::size_t alias_depth = 2;
  // If non-empty, the procedure is the concatenation of these subtasks; each
  // distinct label gets one random action sequence of length in
  // [min_subtask_length, max_subtask_length], repeated wherever it recurs.
  std::vector<std::string> sketch;
  std::size_t min_subtask_length = 2;
  std::size_t max_subtask_length = 5;
};

class PLOTS_API SyntheticChain final : public Environment {
 public:
  explicit SyntheticChain(ChainSpec spec);

  int num_actions() const override { return spec_.num_actions; }
  std::string action_name(Action action) const override;
  std::size_t observation_size() const override { return 1; }
  Observation reset() override;
  std::string render() const override;
  bool supports_snapshots() const override { return true; }
  void save_state(std::vector<std::int64_t>& words) const override;
  void restore_state(const std::int64_t* words, std::size_t count) override;

  // The generating plan and structure, used only to record the demo.
  const std::vector<Action>& expert_plan() const { return correct_; }
  const SketchAnnotation& structure() const { return structure_; }
  // The demonstration of the expert plan, labelled `environment_name`.
  Demonstration record(const std::string& environment_name);

 protected:
  void apply_into(Action action, Observation& next) override;

 private:
  static constexpr std::int32_t kOffChain = -1;

  ChainSpec spec_;
  std::vector<Action> correct_;   // correct_[t]: the advancing action at step t
  std::vector<Action> decoy_;     // decoy_[t]: the aliased decoy, or -1
  SketchAnnotation structure_;
  std::int32_t position_ = 0;     // steps matched so far, or kOffChain
  std::size_t doomed_at_ = 0;     // 0 = not doomed; else the step where all actions fail
};

}  // namespace plots

// The continuous kind of plots/learn.h: what the continuous section gives
// plots::learn, the benchmark and the listings, and what a continuous run
// adds to the kind-neutral LearnedRun.
#pragma once

#include "plots/continuous/demonstration.h"
#include "plots/continuous/environment.h"
#include "plots/continuous/runner.h"
#include "plots/export.h"
#include "plots/learn.h"

namespace plots {

// A continuous run: the typed result, the demonstration it learned (with
// the tolerance it was learned at), where that demo came from (for plan
// files) and the environment's factory, for a caller that draws it
// (plots-run --plot).
class PLOTS_API ContinuousRun final : public LearnedRun {
 public:
  ContinuousLearnResult result;
  ContinuousDemonstration demo;
  DemoOrigin demo_origin = DemoOrigin::committed;
  ContinuousEnvironmentFactory make;

  std::string kind() const override;
  const RunReport& report() const override { return result; }
  std::size_t plan_length() const override { return result.plan.size(); }
  std::vector<std::uint64_t> episodes_per_step() const override { return result.episodes_per_step; }
  std::string to_json(JsonOptions options = {}) const override { return plots::to_json(result, options); }
  std::string summary() const override;
  std::string render() const override;
};

// The continuous section's kind (ContinuousSection::learning_kind()).
PLOTS_API const EnvironmentKind& continuous_kind();

}  // namespace plots

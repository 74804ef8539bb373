// plots-run on a continuous environment: what its own flag --plot and
// --save-plan write (the run itself is plots::learn's, as for every kind),
// and --replay of a continuous plan file.
#include <cstdio>
#include <iostream>
#include <memory>

#include "plot_scripts.h"
#include "plots/continuous/figure.h"
#include "plots/continuous/plan_file.h"
#include "plots/continuous/registry.h"
#include "plots/continuous/learn.h"
#include "plots_run.h"

namespace plots::cli {

namespace {

PathFigure path_figure(const ContinuousLearnResult& result, const ContinuousDemonstration& demo,
                       const ContinuousEnvironmentFactory& make) {
  PathFigure figure;
  figure.title = result.environment_parameters.spec(result.environment) +
                 ": demonstrated and learned end-effector paths (H = " + std::to_string(result.horizon) + ")";
  figure.tolerance = result.tolerance;
  figure.structure = demo.structure;
  figure.demonstrated = demo.observations;
  figure.learned_label = result.agent + ", seed " + std::to_string(result.seed) + ": " + describe(result.outcome) +
                         " in " + std::to_string(result.episodes) + " episodes";
  figure.learned = result.observations;
  auto view = make();
  view->reset();
  figure.scene_start = view->scene();
  for (const ContinuousAction& action : result.plan) view->step(action);
  figure.scene_end = view->scene();
  return figure;
}

}  // namespace

RunOutputs continuous_outputs(const RunOptions& options) {
  check_writable(options.save_plan, "--save-plan");
  std::shared_ptr<PlotScript> plotter;
  if (!options.plot_file.empty()) {
    check_png_output(options.plot_file, "--plot");
    plotter = std::make_shared<PlotScript>("plot_arm.py");
  }
  return [&options, plotter](const LearnedRun& run) {
    const auto& continuous = dynamic_cast<const ContinuousRun&>(run);
    if (plotter) {
      // The figure's data lives beside the picture only while it is drawn.
      plotter->draw(path_figure_json(path_figure(continuous.result, continuous.demo, continuous.make)), "",
                    options.plot_file);
      if (!options.quiet && !options.json && !options.json_line) std::cout << "figure       " << options.plot_file << "\n";
    }
    if (!options.save_plan.empty()) {
      save_learned_plan(options, continuous.result, plan_file_of(continuous.result, continuous.demo_origin));
    }
  };
}

int replay_continuous(const std::string& path, const PlanFile& plan, const RunOptions& options,
                      const Registry& registry) {
  const ContinuousPlanReplay replay = replay_continuous_plan_file(plan, registry, options.demo_file, path);
  if (!options.quiet) {
    std::printf("plan         %s (%zu actions, agent %s, seed %llu)\n", path.c_str(), plan.length(),
                plan.agent_spec.c_str(), static_cast<unsigned long long>(plan.seed));
    std::printf("environment  %s (H = %zu, tolerance %g, demo %s)\n", replay.environment.spec().c_str(),
                replay.demo.horizon(), plan.tolerance, replay.demo.source.c_str());
    std::printf("replay       %s\n", replay.report.text().c_str());
  }
  return replay.report.reproduced ? kLearned : kNotLearned;
}

}  // namespace plots::cli

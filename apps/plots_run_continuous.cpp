// plots-run on a continuous environment: what its own flag --plot writes
// (the run itself is plots::learn's, as for every kind).
#include <cstdio>
#include <iostream>
#include <memory>

#include "plot_scripts.h"
#include "plots/continuous/figure.h"
#include "plots/continuous/registry.h"
#include "plots/continuous/learn.h"
#include "plots_run.h"

namespace plots::cli {

namespace {

PathFigure path_figure(const ContinuousLearnResult& result, const ContinuousDemonstration& demo,
                       const ContinuousEnvironmentFactory& make) {
  PathFigure figure;
  figure.title = result.environment + ": demonstrated and learned end-effector paths (H = " +
                 std::to_string(result.horizon) + ")";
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
  std::shared_ptr<PlotScript> plotter;
  if (!options.plot_file.empty()) {
    check_png_output(options.plot_file, "--plot");
    plotter = std::make_shared<PlotScript>("plot_arm.py");
  }
  return [&options, plotter](const LearnedRun& run) {
    if (!plotter) return;
    const auto& continuous = dynamic_cast<const ContinuousRun&>(run);
    // The figure's data lives beside the picture only while it is drawn.
    plotter->draw(path_figure_json(path_figure(continuous.result, continuous.demo, continuous.make)), "",
                  options.plot_file);
    if (!options.quiet && !options.json && !options.json_line) std::cout << "figure       " << options.plot_file << "\n";
  };
}

}  // namespace plots::cli

// The data of a picture of a continuous run: the demonstrated and the
// learned paths of a two-dimensional observation (the arm's end effector),
// with the scene's landmarks and the tolerance, as plain JSON. The library
// makes the data; drawing it (scripts/plot_arm.py with matplotlib, which
// `plots-run --plot` runs) is the tools' business, so the picture can be
// redrawn or restyled without rerunning the agent.
#pragma once

#include <string>
#include <vector>

#include "plots/continuous/environment.h"
#include "plots/demonstration.h"
#include "plots/export.h"

namespace plots {

struct PLOTS_API PathFigure {
  std::string title;
  double tolerance = 0.0;
  SketchAnnotation structure;  // colours the demonstrated path by sketch element
  std::vector<ContinuousObservation> demonstrated;
  std::string learned_label;   // e.g. "cobyla-sketch, seed 1: learned in 412 episodes"
  std::vector<ContinuousObservation> learned;
  std::vector<SceneShape> scene_start;  // the scene after reset
  std::vector<SceneShape> scene_end;    // the scene after the learned plan
};

// The figure's data as JSON (the input of scripts/plot_arm.py). Throws
// InputError unless the observations are two-dimensional.
PLOTS_API std::string path_figure_json(const PathFigure& figure);

}  // namespace plots

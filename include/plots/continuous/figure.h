// Pictures of continuous runs: the demonstrated and the learned paths of a
// two-dimensional observation (the arm's end effector), with the scene's
// landmarks and the tolerance, drawn by scripts/plot_arm.py with matplotlib.
// The figure's data is plain JSON, so the picture can be redrawn or restyled
// without rerunning the learner.
#pragma once

#include <string>
#include <vector>

#include "plots/continuous/environment.h"
#include "plots/demonstration.h"

namespace plots {

struct PathFigure {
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
std::string path_figure_json(const PathFigure& figure);

// Draws `figure` into `png_path` with scripts/plot_arm.py. The interpreter
// is the one named by the PLOTS_PYTHON environment variable if it is set;
// otherwise the first of /usr/bin/python3 (where Debian's python3-matplotlib
// lives) and the `python3` on PATH that can import matplotlib. Throws
// InputError saying what to install when none can, or when the script is
// missing, and naming the script's exit status when drawing fails.
void draw_path_figure(const PathFigure& figure, const std::string& png_path);

// The same checks as draw_path_figure (an interpreter with matplotlib, the
// script), without drawing: lets a tool refuse --plot before a long run.
void check_path_figure_tools();

}  // namespace plots

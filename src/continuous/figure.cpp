#include "plots/continuous/figure.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/demonstration_json.h"

extern char** environ;

namespace plots {

namespace {

nlohmann::json points(const std::vector<ContinuousObservation>& observations, const std::string& what) {
  nlohmann::json array = nlohmann::json::array();
  for (std::size_t t = 0; t < observations.size(); ++t) {
    if (observations[t].size() != 2) {
      throw InputError("figure: " + what + " observation " + std::to_string(t) + " has " +
                       std::to_string(observations[t].size()) + " values; a path figure draws 2-D observations");
    }
    array.push_back({observations[t][0], observations[t][1]});
  }
  return array;
}

nlohmann::json shapes(const std::vector<SceneShape>& scene) {
  nlohmann::json array = nlohmann::json::array();
  for (const SceneShape& shape : scene) {
    nlohmann::json item;
    item["kind"] = shape.kind == SceneShape::Kind::circle ? "circle" : "polyline";
    item["label"] = shape.label;
    item["radius"] = shape.radius;
    item["points"] = nlohmann::json::array();
    for (const Eigen::Vector2d& point : shape.points) item["points"].push_back({point.x(), point.y()});
    array.push_back(std::move(item));
  }
  return array;
}

// Runs `argv` (argv[0] is looked up on PATH when it has no slash) and
// returns its exit status, or -1 if it could not be started. With `quiet`
// its output goes to /dev/null.
int run_program(const std::vector<std::string>& argv, bool quiet) {
  std::vector<char*> arguments;
  for (const std::string& argument : argv) arguments.push_back(const_cast<char*>(argument.c_str()));
  arguments.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) {
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  }
  pid_t child = 0;
  const int spawned = posix_spawnp(&child, arguments[0], &actions, nullptr, arguments.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1;
  int status = 0;
  if (waitpid(child, &status, 0) != child) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool has_matplotlib(const std::string& python) {
  return run_program({python, "-c", "import matplotlib"}, true) == 0;
}

std::string choose_python() {
  if (const char* chosen = std::getenv("PLOTS_PYTHON"); chosen && *chosen) {
    if (!has_matplotlib(chosen)) {
      throw InputError(std::string("--plot: PLOTS_PYTHON is '") + chosen +
                       "', which cannot import matplotlib; install matplotlib for it or unset PLOTS_PYTHON");
    }
    return chosen;
  }
  // Debian's python3-matplotlib belongs to /usr/bin/python3; a `python3`
  // earlier on PATH (pyenv, a venv) is often another interpreter without it.
  for (const char* candidate : {"/usr/bin/python3", "python3"}) {
    if (has_matplotlib(candidate)) return candidate;
  }
  throw InputError(
      "--plot needs matplotlib, but neither /usr/bin/python3 nor the python3 on PATH can import it; install "
      "python3-matplotlib (scripts/setup.sh does) or set PLOTS_PYTHON to an interpreter that has it");
}

std::string plot_script() {
  for (const char* candidate : {PLOTS_SOURCE_PLOT_SCRIPT, PLOTS_INSTALL_PLOT_SCRIPT}) {
    if (std::ifstream(candidate).good()) return candidate;
  }
  throw InputError(std::string("--plot: the drawing script is missing (looked for ") + PLOTS_SOURCE_PLOT_SCRIPT +
                   " and " + PLOTS_INSTALL_PLOT_SCRIPT + ")");
}

}  // namespace

std::string path_figure_json(const PathFigure& figure) {
  nlohmann::json document;
  document["title"] = figure.title;
  document["tolerance"] = figure.tolerance;
  document["sketch"] = figure.structure.sketch ? nlohmann::json(*figure.structure.sketch) : nlohmann::json();
  document["alignment"] = figure.structure.alignment ? nlohmann::json(*figure.structure.alignment) : nlohmann::json();
  document["demonstrated"] = points(figure.demonstrated, "demonstrated");
  document["learned_label"] = figure.learned_label;
  document["learned"] = points(figure.learned, "learned");
  document["scene_start"] = shapes(figure.scene_start);
  document["scene_end"] = shapes(figure.scene_end);
  return document.dump(1);
}

void check_path_figure_tools() {
  plot_script();
  choose_python();
}

void draw_path_figure(const PathFigure& figure, const std::string& png_path) {
  const std::string data = path_figure_json(figure);
  const std::string script = plot_script();
  const std::string python = choose_python();
  const std::string data_path = png_path + ".data.json";
  detail::write_file_atomically(data_path, data);
  const int status = run_program({python, script, data_path, png_path}, false);
  std::remove(data_path.c_str());
  if (status != 0) {
    throw InputError("--plot: " + python + " " + script + " failed (exit status " + std::to_string(status) +
                     ") drawing " + png_path);
  }
}

}  // namespace plots

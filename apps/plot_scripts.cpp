#include "plot_scripts.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "plots/data_files.h"
#include "plots/errors.h"

extern char** environ;

namespace plots::cli {

namespace {

// Runs `argv` (argv[0] looked up on PATH when it has no slash) and returns
// its exit status, or -1 if it could not be started; with `silent` its
// output goes to /dev/null.
int run_program(const std::vector<std::string>& argv, bool silent) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (silent) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  }
  std::vector<char*> arguments;
  for (const std::string& argument : argv) arguments.push_back(const_cast<char*>(argument.c_str()));
  arguments.push_back(nullptr);
  pid_t child = 0;
  const int spawned = posix_spawnp(&child, arguments[0], &actions, nullptr, arguments.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1;
  int status = 0;
  while (waitpid(child, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool has_matplotlib(const std::string& python) { return run_program({python, "-c", "import matplotlib"}, true) == 0; }

}  // namespace

PlotScript::PlotScript(const std::string& script_name) {
  const std::filesystem::path script = std::filesystem::path(scripts_directory()) / script_name;
  if (!std::filesystem::is_regular_file(script)) {
    throw InputError("--plot: the drawing script " + script.string() + " is missing");
  }
  script_ = script.string();
  if (const char* chosen = std::getenv("PLOTS_PYTHON"); chosen && *chosen) {
    if (!has_matplotlib(chosen)) {
      throw InputError(std::string("--plot needs Python 3 with matplotlib, but PLOTS_PYTHON is '") + chosen +
                       "', which cannot import it; install matplotlib for it (the distribution's python3-matplotlib, "
                       "scripts/setup.sh) or unset PLOTS_PYTHON");
    }
    python_ = chosen;
    return;
  }
  // The distribution's matplotlib belongs to /usr/bin/python3; the python3
  // first on PATH may be another interpreter (pyenv, a venv) without it.
  for (const char* candidate : {"/usr/bin/python3", "python3"}) {
    if (has_matplotlib(candidate)) {
      python_ = candidate;
      return;
    }
  }
  throw InputError(
      "--plot needs Python 3 with matplotlib, but neither /usr/bin/python3 nor the python3 on PATH can import it; "
      "install the distribution's python3-matplotlib (scripts/setup.sh) or set PLOTS_PYTHON to an interpreter that "
      "has it");
}

void PlotScript::draw(const std::string& data_json, const std::string& data_path, const std::string& png_path) const {
  // Temporaries beside the PNG (the rename stays on one file system), named
  // with the process id; the PNG's keeps ".png" so matplotlib draws a PNG.
  const std::string tag = ".tmp." + std::to_string(static_cast<long long>(getpid()));
  const std::string data_file = data_path.empty() ? png_path + tag + ".data.json" : data_path;
  const std::string drawn = png_path + tag + ".png";
  struct Remove {
    std::vector<std::string> paths;
    ~Remove() {
      for (const std::string& path : paths) std::remove(path.c_str());
    }
  } temporaries{{drawn}};
  if (data_path.empty()) temporaries.paths.push_back(data_file);
  write_text_file_atomically(data_file, data_json);
  const int status = run_program({python_, script_, data_file, drawn}, false);
  if (status != 0) {
    throw Error("the plot script failed (exit status " + std::to_string(status) + "): " + python_ + " " + script_ +
                " " + data_file + " " + drawn);
  }
  if (std::rename(drawn.c_str(), png_path.c_str()) != 0) {
    throw InputError("--plot: cannot move the drawn figure into place as '" + png_path + "': " + std::strerror(errno));
  }
}

}  // namespace plots::cli

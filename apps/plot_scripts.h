// Drawing figures with plots' matplotlib scripts (plot_curves.py for
// plots-bench --plot, plot_arm.py for plots-run --plot). The library writes
// a figure's data as JSON; this helper finds the script and a Python 3 that
// can import matplotlib, and runs one on the other without a shell. Drawing
// is the tools' business, so the library never starts a program.
#pragma once

#include <string>

namespace plots::cli {

class PlotScript {
 public:
  // Finds `script_name` in plots::scripts_directory() and an interpreter:
  // $PLOTS_PYTHON if set, else the first of /usr/bin/python3 (where the
  // distribution's python3-matplotlib lives) and the python3 on PATH that
  // can import matplotlib. Throws InputError saying what to install or set.
  // Constructed before a long run, so --plot fails up front.
  explicit PlotScript(const std::string& script_name);

  // Writes `data_json` to `data_path` (atomically) and runs the script on
  // it to draw `png_path`; with `data_path` empty the data goes to a
  // temporary file beside the PNG, removed afterwards. The script draws
  // into a temporary PNG that is renamed into place, so an interrupted or
  // failed drawing never leaves a cut-short PNG. Throws plots::Error naming
  // the command when the script fails.
  void draw(const std::string& data_json, const std::string& data_path, const std::string& png_path) const;

  const std::string& python() const { return python_; }
  const std::string& script() const { return script_; }

 private:
  std::string python_;
  std::string script_;
};

}  // namespace plots::cli

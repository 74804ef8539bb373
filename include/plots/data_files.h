// Where plots finds its data (demonstrations, maps, recipes) and its helper
// scripts, and the file reading and writing every loader and tool shares.
// Data is looked for, in order: in the PLOTS_DATA_DIR environment variable;
// in the share/plots/ folder beside the installed library, wherever the
// install tree was moved; in the source tree, for a library that runs from
// its build tree. An installed library never reads the source tree.
#pragma once

#include <string>

namespace plots {

// The data directory in use. Throws InputError if none exists, naming the
// places searched.
std::string data_directory();

// data_directory() + "/" + relative.
std::string data_path(const std::string& relative);

// A registry entry's demo file: an absolute path as it is, a relative one
// under the data directory's demos/ folder.
std::string demo_path(const std::string& demo_file);

// The folder of plots' scripts (plot_curves.py, plot_arm.py): the
// PLOTS_SCRIPTS_DIR environment variable (to draw with scripts of one's
// own), else beside the installed library, else the source tree's scripts/
// for a build tree. Throws InputError naming the places searched if none
// exists.
std::string scripts_directory();

// The whole content of a text file; throws InputError naming the file if it
// cannot be read.
std::string read_text_file(const std::string& path);

// Writes `text` to `path` through a temporary file in the same folder that
// is renamed into place, so a failed or interrupted write never leaves a
// partial file or destroys the old one. Throws InputError naming the path.
void write_text_file_atomically(const std::string& path, const std::string& text);

}  // namespace plots

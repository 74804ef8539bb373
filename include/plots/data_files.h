// Where plots finds its data (demonstrations, maps, recipes) and its helper
// scripts, and the file reading and writing every loader and tool shares.
// Data is looked for, in order: in the PLOTS_DATA_DIR environment variable;
// in the share/plots/ folder beside the installed library, wherever the
// install tree was moved; in the source tree, for a library that runs from
// its build tree. An installed library never reads the source tree.
#pragma once

#include <cstddef>
#include <string>

#include "plots/export.h"

namespace plots {

// The data directory in use. Throws InputError if none exists, naming the
// places searched.
PLOTS_API std::string data_directory();

// data_directory() + "/" + relative.
PLOTS_API std::string data_path(const std::string& relative);

// A registry entry's demo file: an absolute path as it is, a relative one
// under the data directory's demos/ folder.
PLOTS_API std::string demo_path(const std::string& demo_file);

// The folder of plots' scripts (plot_curves.py, plot_arm.py): the
// PLOTS_SCRIPTS_DIR environment variable (to draw with scripts of one's
// own), else beside the installed library, else the source tree's scripts/
// for a build tree. Throws InputError naming the places searched if none
// exists.
PLOTS_API std::string scripts_directory();

// The largest input file plots reads (64 MiB): a demonstration of a million
// steps takes a few MiB, and the cap keeps a mistaken path (a disk image, a
// log) from filling memory.
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{64} << 20;

// The whole content of a text file. Throws InputError naming the file if it
// cannot be opened or read, if it is not a regular file (a directory, a
// FIFO, a device such as /dev/zero, also through a symbolic link: refused
// before anything is read, so none of them can hang or fill memory), or if
// it holds more than kMaxInputFileBytes.
PLOTS_API std::string read_text_file(const std::string& path);

// Throws InputError naming `what` (a flag, "--csv") and `path` unless an
// output file can be written there: its folder exists and is writable, and
// the path is not a directory, a device, a FIFO or anything else that is
// not a regular file (an existing regular file is replaced). Tools call it
// for every output before the work starts.
PLOTS_API void check_output_file(const std::string& path, const std::string& what);

// Writes `text` to `path` through a temporary file in the same folder that
// is renamed into place, so a failed or interrupted write never leaves a
// partial file or destroys the old one. Checks `path` as check_output_file
// does (a device such as /dev/full is refused, never replaced) and every
// write, flush and close. Throws InputError naming the path.
PLOTS_API void write_text_file_atomically(const std::string& path, const std::string& text);

}  // namespace plots

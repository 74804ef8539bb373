// Where plots finds its data (demonstrations, maps, recipes). In order: the
// PLOTS_DATA_DIR environment variable, the source tree's data/ (for a build
// tree), the installed share/plots/data.
#pragma once

#include <string>

namespace plots {

// The data directory in use. Throws InputError if none exists, naming the
// places searched.
std::string data_directory();

// data_directory() + "/" + relative.
std::string data_path(const std::string& relative);

// The whole content of a text file; throws InputError naming the file if it
// cannot be read.
std::string read_text_file(const std::string& path);

}  // namespace plots

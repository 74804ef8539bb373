#include "plots/data_files.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "plots/errors.h"

namespace plots {

std::string data_directory() {
  namespace fs = std::filesystem;
  std::string searched;
  if (const char* from_environment = std::getenv("PLOTS_DATA_DIR"); from_environment && *from_environment) {
    if (fs::is_directory(from_environment)) return from_environment;
    throw InputError(std::string("PLOTS_DATA_DIR is set to '") + from_environment + "', which is not a directory");
  }
  // Compile-time locations, set by CMake: the source tree (for builds that
  // are run in place) and the install prefix.
  for (const char* candidate : {PLOTS_SOURCE_DATA_DIR, PLOTS_INSTALL_DATA_DIR}) {
    if (fs::is_directory(candidate)) return candidate;
    searched += std::string(" '") + candidate + "'";
  }
  throw InputError("cannot find the plots data directory; searched" + searched +
                   "; set PLOTS_DATA_DIR to the folder holding demos/");
}

std::string data_path(const std::string& relative) { return data_directory() + "/" + relative; }

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path + ": reading failed");
  return text.str();
}

}  // namespace plots

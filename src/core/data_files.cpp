#include "plots/data_files.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "plots/errors.h"

namespace plots {

namespace {

namespace fs = std::filesystem;

// The folder of the file that holds this code: the shared library, or the
// program for a static build.
fs::path code_directory() {
#if PLOTS_SHARED_LIBS
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&code_directory), &info) != 0 && info.dli_fname && *info.dli_fname) {
    std::error_code error;
    const fs::path file = fs::weakly_canonical(fs::path(info.dli_fname), error);
    if (!error) return file.parent_path();
  }
#endif
  std::error_code error;
  const fs::path program = fs::read_symlink("/proc/self/exe", error);
  return error ? fs::path() : program.parent_path();
}

bool inside(const fs::path& path, const fs::path& folder) {
  std::error_code error;
  const fs::path relative = fs::relative(path, fs::weakly_canonical(folder, error), error);
  return !error && !relative.empty() && *relative.begin() != "..";
}

// share/plots/<what> beside the installed code, or the source tree's
// <source_folder> while the code runs from the build tree. `searched`
// collects what was looked at, for the error message.
std::string find_installed_or_source(const std::string& what, const std::string& source_folder, std::string& searched) {
  const fs::path code = code_directory();
  if (!code.empty()) {
    const fs::path installed = (code / PLOTS_CODE_TO_SHARE / what).lexically_normal();
    if (fs::is_directory(installed)) return installed.string();
    searched += " '" + installed.string() + "'";
    if (inside(code, PLOTS_BUILD_DIR)) {
      const fs::path source = fs::path(PLOTS_SOURCE_DIR) / source_folder;
      if (fs::is_directory(source)) return source.string();
      searched += " '" + source.string() + "'";
    }
  }
  return "";
}

// The folder an environment variable names, if it is set; throws
// InputError if it names something else.
std::optional<std::string> directory_from_environment(const char* variable) {
  const char* value = std::getenv(variable);
  if (!value || !*value) return std::nullopt;
  if (!fs::is_directory(value)) {
    throw InputError(std::string(variable) + " is set to '" + value + "', which is not a directory");
  }
  return std::string(value);
}

}  // namespace

std::string data_directory() {
  if (auto chosen = directory_from_environment("PLOTS_DATA_DIR")) return *chosen;
  std::string searched;
  std::string found = find_installed_or_source("data", "data", searched);
  if (!found.empty()) return found;
  throw InputError("cannot find the plots data directory; searched" + searched +
                   "; set PLOTS_DATA_DIR to the folder holding demos/");
}

std::string data_path(const std::string& relative) { return data_directory() + "/" + relative; }

std::string demo_path(const std::string& demo_file) {
  if (fs::path(demo_file).is_absolute()) return demo_file;
  return data_path("demos/" + demo_file);
}

std::string scripts_directory() {
  if (auto chosen = directory_from_environment("PLOTS_SCRIPTS_DIR")) return *chosen;
  std::string searched;
  std::string found = find_installed_or_source("scripts", "scripts", searched);
  if (!found.empty()) return found;
  throw InputError("cannot find the plots scripts folder; searched" + searched);
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path + ": reading failed");
  return text.str();
}

void write_text_file_atomically(const std::string& path, const std::string& text) {
  // In the same folder, so the rename cannot cross file systems; with the
  // process id, so two writers never share a temporary.
  const std::string temporary = path + ".tmp." + std::to_string(static_cast<long long>(getpid()));
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot open '" + temporary + "' for writing");
    out << text;
    out.flush();
    if (!out) {
      out.close();
      std::remove(temporary.c_str());
      throw InputError(path + ": writing '" + temporary + "' failed");
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw InputError(path + ": cannot move the new file into place");
  }
}

}  // namespace plots

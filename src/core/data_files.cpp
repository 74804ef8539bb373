#include "plots/data_files.h"

#include <dlfcn.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <optional>

#include "detail/json_fields.h"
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

namespace {

// What `mode` is, for "is a directory, not a regular file".
std::string file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Closes a descriptor on every way out.
struct Descriptor {
  int fd;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string read_text_file(const std::string& path) {
  const std::string name = detail::quoted(path);
  // O_NONBLOCK so that opening a FIFO nobody writes to returns at once
  // instead of waiting for a writer; the kind is then checked on the open
  // descriptor itself, so nothing can be swapped in between.
  Descriptor file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (file.fd < 0) throw InputError(name + ": cannot open file for reading: " + std::strerror(errno));
  struct stat status {};
  if (::fstat(file.fd, &status) != 0) throw InputError(name + ": cannot read its status: " + std::strerror(errno));
  if (!S_ISREG(status.st_mode)) {
    throw InputError(name + " is " + file_kind(status.st_mode) + ", not a regular file; plots reads its input from files");
  }
  const auto limit = static_cast<std::uintmax_t>(kMaxInputFileBytes);
  if (static_cast<std::uintmax_t>(status.st_size) > limit) {
    throw InputError(name + " is " + std::to_string(static_cast<long long>(status.st_size)) +
                     " bytes, more than the " + std::to_string(limit) + " bytes plots reads from one input file");
  }
  std::string text;
  text.reserve(static_cast<std::size_t>(status.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t got = ::read(file.fd, buffer, sizeof buffer);
    if (got == 0) break;
    if (got < 0) {
      if (errno == EINTR) continue;
      throw InputError(name + ": reading failed: " + std::strerror(errno));
    }
    // A file that grows while it is read is still held to the cap.
    if (text.size() + static_cast<std::size_t>(got) > kMaxInputFileBytes) {
      throw InputError(name + " grew beyond the " + std::to_string(limit) + " bytes plots reads from one input file");
    }
    text.append(buffer, static_cast<std::size_t>(got));
  }
  return text;
}

void check_output_file(const std::string& path, const std::string& what) {
  const std::string prefix = (what.empty() ? "" : what + ": ") + detail::quoted(path);
  if (path.empty()) throw InputError((what.empty() ? std::string("output") : what) + ": empty file name");
  struct stat status {};
  if (::stat(path.c_str(), &status) == 0 && !S_ISREG(status.st_mode)) {
    throw InputError(prefix + " is " + file_kind(status.st_mode) + "; outputs are written to regular files");
  }
  const fs::path parent = fs::absolute(fs::path(path)).parent_path();
  std::error_code error;
  if (!fs::is_directory(parent, error)) {
    throw InputError(prefix + ": cannot write there, directory " + detail::quoted(parent.string()) + " does not exist");
  }
  if (::access(parent.c_str(), W_OK) != 0) {
    throw InputError(prefix + ": cannot write there, directory " + detail::quoted(parent.string()) +
                     " is not writable: " + std::strerror(errno));
  }
}

void write_text_file_atomically(const std::string& path, const std::string& text) {
  check_output_file(path, "");
  const std::string name = detail::quoted(path);
  // In the same folder, so the rename cannot cross file systems; with the
  // process id, so two writers never share a temporary.
  const std::string temporary = path + ".tmp." + std::to_string(static_cast<long long>(getpid()));
  Descriptor file{::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644)};
  if (file.fd < 0) {
    throw InputError(name + ": cannot create " + detail::quoted(temporary) + ": " + std::strerror(errno));
  }
  auto fail = [&](const std::string& doing) {
    const std::string reason = std::strerror(errno);
    ::close(file.fd);
    file.fd = -1;
    std::remove(temporary.c_str());
    throw InputError(name + ": " + doing + " " + detail::quoted(temporary) + " failed: " + reason);
  };
  for (std::size_t written = 0; written < text.size();) {
    const ssize_t put = ::write(file.fd, text.data() + written, text.size() - written);
    if (put < 0 && errno == EINTR) continue;
    if (put <= 0) fail("writing");
    written += static_cast<std::size_t>(put);
  }
  // A full disk may only show at fsync or close.
  if (::fsync(file.fd) != 0) fail("flushing");
  const int closed = ::close(file.fd);
  file.fd = -1;
  if (closed != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temporary.c_str());
    throw InputError(name + ": closing " + detail::quoted(temporary) + " failed: " + reason);
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temporary.c_str());
    throw InputError(name + ": cannot move the new file into place: " + reason);
  }
}

}  // namespace plots

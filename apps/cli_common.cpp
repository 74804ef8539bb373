#include "cli_common.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <csignal>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>

#include "plots/continuous/registry.h"
#include "plots/errors.h"
#include "plots/plugin.h"

namespace plots::cli {

int run_guarded(const std::string& tool, const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::cerr << tool << ": error: " << e.what() << "\n";
    return kUsageError;
  } catch (const EnvironmentContractError& e) {
    std::cerr << tool << ": environment error: " << e.what() << "\n";
    return kInternalError;
  } catch (const std::exception& e) {
    std::cerr << tool << ": internal error: " << e.what() << "\n";
    return kInternalError;
  }
}

std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kUsageError;
  }
  return std::nullopt;
}

std::string join(const std::vector<std::string>& names, const std::string& separator) {
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : separator) + name;
  return text;
}

CLI::Validator whole_number(bool positive) {
  return CLI::Validator(
      [positive](std::string& text) -> std::string {
        const bool digits =
            !text.empty() && std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isdigit(c); });
        if (!digits || (positive && text.find_first_not_of('0') == std::string::npos)) {
          return std::string("must be a ") + (positive ? "positive" : "non-negative") + " whole number, got '" + text + "'";
        }
        if (text.size() > 19) return "'" + text + "' is too large";
        return "";
      },
      positive ? "POSITIVE" : "NON-NEGATIVE");
}

void add_plugin_option(CLI::App& app, std::vector<std::string>& plugins) {
  app.add_option("--plugin", plugins,
                 "load environments and agents from this plugin library (repeatable; a bare NAME is looked for as "
                 "libNAME.so in $PLOTS_PLUGIN_PATH)")
      ->take_all();
}

Registry tool_registry(const std::vector<std::string>& plugins) {
  Registry registry = builtin_with_continuous();
  for (const std::string& plugin : plugins) load_plugin(registry, plugin);
  return registry;
}

void check_writable(const std::string& path, const std::string& flag) {
  if (path.empty()) return;
  namespace fs = std::filesystem;
  const fs::path parent = fs::absolute(fs::path(path)).parent_path();
  if (!fs::is_directory(parent)) {
    throw InputError(flag + ": cannot write '" + path + "': directory '" + parent.string() + "' does not exist");
  }
  if (fs::is_directory(path)) throw InputError(flag + ": '" + path + "' is a directory");
}

TerminalProgress::TerminalProgress() : enabled_(isatty(STDERR_FILENO) != 0) {}

TerminalProgress::~TerminalProgress() { clear(); }

void TerminalProgress::show(const std::string& line) {
  if (!enabled_) return;
  const std::string padding(shown_ > line.size() ? shown_ - line.size() : 0, ' ');
  std::fprintf(stderr, "\r%s%s", line.c_str(), padding.c_str());
  std::fflush(stderr);
  shown_ = line.size();
}

void TerminalProgress::clear() {
  if (!enabled_ || shown_ == 0) return;
  std::fprintf(stderr, "\r%s\r", std::string(shown_, ' ').c_str());
  std::fflush(stderr);
  shown_ = 0;
}

namespace {

StopToken* interrupt_target = nullptr;

void request_stop_on_interrupt(int) {
  if (interrupt_target) interrupt_target->request_stop();
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the process
}

}  // namespace

StopOnInterrupt::StopOnInterrupt(StopToken& stop) {
  interrupt_target = &stop;
  // A program started with SIGINT ignored (in the background) keeps it so.
  if (std::signal(SIGINT, request_stop_on_interrupt) == SIG_IGN) std::signal(SIGINT, SIG_IGN);
}

StopOnInterrupt::~StopOnInterrupt() {
  std::signal(SIGINT, SIG_DFL);
  interrupt_target = nullptr;
}

}  // namespace plots::cli

// What every plots command-line tool shares: the documented exit codes and
// the mapping from the library's exceptions to them.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace plots::cli {

// Exit codes, documented in README.md and each tool's --help.
enum ExitCode : int {
  kLearned = 0,         // success (for plots-run: the procedure was learned)
  kNotLearned = 1,      // not learned within budget, or no plan exists
  kUsageError = 2,      // bad flags, unknown names, bad input files
  kInternalError = 3,   // an environment broke its contract, or a bug
};

// Runs `body`, turning plots::InputError and CLI parse errors into a message
// on stderr and kUsageError, and other failures into kInternalError.
int run_guarded(const std::string& tool, const std::function<int()>& body);

// Parses the command line. Returns the exit code to stop with (0 after
// --help, kUsageError after a bad flag, with CLI11's message printed), or
// nullopt to go on.
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv);

// Comma-separated names joined for messages.
std::string join(const std::vector<std::string>& names, const std::string& separator = ", ");

}  // namespace plots::cli

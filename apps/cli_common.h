// What every plots command-line tool shares: the documented exit codes and
// the mapping from the library's exceptions to them.
#pragma once

#include <functional>
#include <string>
#include <vector>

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

// Comma-separated names joined for messages.
std::string join(const std::vector<std::string>& names, const std::string& separator = ", ");

}  // namespace plots::cli

// What every plots command-line tool shares: the documented exit codes and
// the mapping from the library's exceptions to them, the command-line
// parse, the registry a tool works on (built-in entries of both kinds plus
// --plugin libraries), progress on a terminal, and Ctrl-C as a stop request.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "plots/isolation.h"
#include "plots/registry.h"
#include "plots/run_report.h"

namespace CLI {
class App;
class Validator;
}  // namespace CLI

namespace plots::cli {

// Exit codes, documented in README.md and each tool's --help.
enum ExitCode : int {
  kLearned = 0,         // success (for plots-run: the procedure was learned)
  kNotLearned = 1,      // not learned within budget (episodes or memory), no plan exists, or stopped
  kUsageError = 2,      // bad flags, unknown names, bad input files
  kInternalError = 3,   // an environment broke its contract, or a bug
};

// Runs `body`, turning plots::InputError and CLI parse errors into a message
// on stderr and kUsageError, running out of memory (the --max-memory limit)
// into kNotLearned, and other failures (an exception that is not a
// std::exception too) into kInternalError. Then flushes standard output: a
// write to it that failed, then or at any time before (a full disk, a closed
// pipe's end), is a message and kUsageError, never a silent success.
int run_guarded(const std::string& tool, const std::function<int()>& body);

// Parses the command line. Returns the exit code to stop with (0 after
// --help, kUsageError after a bad flag, with CLI11's message printed), or
// nullopt to go on. An option given an empty value (--save-plan '', --envs
// '') is an InputError: no option takes one.
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv);

// A string from a file or the command line as messages show it: quoted,
// control characters escaped (the library's own rule, plots::quoted).
std::string quote_input(const std::string& text);

// Names joined for messages.
std::string join(const std::vector<std::string>& names, const std::string& separator = ", ");

// A validator for whole numbers that says what is wanted (CLI11's own
// reports its range as 0 to DBL_MAX).
CLI::Validator whole_number(bool positive);

// Adds --max-memory MiB to `app`, defaulting to 3/4 of the machine's
// physical memory (0: no limit). Call apply_memory_limit() with it after parsing.
void add_memory_option(CLI::App& app, std::uint64_t& mebibytes);

// Caps the process's address space at `mebibytes` MiB (setrlimit
// RLIMIT_AS, plus a reserve of half as much that the first failed
// allocation releases, so unwinding and the message have room; 0 leaves it
// alone), so a run that would need more fails with std::bad_alloc, which
// run_guarded reports as "out of memory" with exit code kNotLearned, instead
// of eating the machine. The tools also pass the same figure to
// RunnerOptions::max_memory_bytes, the runner's own stop between episodes.
// Not applied in a sanitizer build, whose shadow memory needs the whole
// address space.
void apply_memory_limit(std::uint64_t mebibytes);

// Adds the repeatable --plugin option.
void add_plugin_option(CLI::App& app, std::vector<std::string>& plugins);

// The registry a tool works on: the core's and the continuous library's
// built-in entries, then every plugin's, in order (plots/plugin.h).
Registry tool_registry(const std::vector<std::string>& plugins);

// --isolate auto|on|off and --step-timeout SECONDS (plots/isolation.h):
// whether to run a user's environment in a child process, where its crash
// or hang ends only that run. `auto` isolates the plugins' environments.
struct IsolationChoice {
  std::string mode = "auto";
  double step_timeout_seconds = kDefaultStepTimeoutSeconds;

  // Whether `environment` (a registered name in `registry`) is isolated.
  bool isolates(const Registry& registry, const std::string& environment) const;
  // The environments of `registry` that are isolated.
  std::set<std::string> isolated(const Registry& registry) const;
  IsolationOptions options() const;
};
void add_isolation_options(CLI::App& app, IsolationChoice& choice, const std::string& what);

// Throws InputError naming `flag` unless `path` is empty or can be written
// (plots::check_output_file). Checked before a long run, not after.
void check_writable(const std::string& path, const std::string& flag);

// As check_writable, and `path` must end in .png: the plot scripts draw
// PNGs, and matplotlib would pick another format (or fail) from the name.
void check_png_output(const std::string& path, const std::string& flag);

// One line of progress on stderr, redrawn in place, only when stderr is a
// terminal.
class TerminalProgress {
 public:
  TerminalProgress();
  ~TerminalProgress();
  bool enabled() const { return enabled_; }
  void show(const std::string& line);
  void clear();

 private:
  bool enabled_;
  std::size_t shown_ = 0;
};

// While alive, the first Ctrl-C (SIGINT), SIGTERM (what `timeout` and batch
// schedulers send) or SIGHUP (the terminal closed) requests `stop` instead
// of killing the process, so the tool reports and writes what it has. A
// second one (half a second or more after the first: `timeout` delivers its
// signal twice, to the tool and to its process group) ends the process at
// once: `on_second` runs first (on a thread
// of its own, while the work goes on; a tool writes what is finished there),
// then standard output is flushed and the process exits with kNotLearned
// ("stopped"). A signal that was ignored when the tool started (SIGINT for a
// program started in the background, SIGHUP under nohup) stays ignored.
// Construct it before starting any thread: the signals are blocked in the
// constructing thread, and the threads it starts, and taken by a watcher
// thread (sigwait), so no work is done in a signal handler.
class StopOnSignal {
 public:
  StopOnSignal(StopToken& stop, std::string tool, std::function<void(const std::string& signal)> on_second = {});
  ~StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

 private:
  struct Watcher;
  std::unique_ptr<Watcher> watcher_;
};

// Refuses (InputError naming the flags) output paths that name the same
// file as each other or as an input: --csv X --json X would let one
// overwrite the other, --save-plan DEMO would replace the demonstration.
// Paths are compared canonically (symbolic links, '..', hard links); empty
// paths are left out. `inputs` are only compared with the outputs.
struct NamedPath {
  std::string flag;
  std::string path;
};
void refuse_colliding_paths(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs = {});

// `text` safe to print on a terminal: control characters (the C0 and C1
// controls, DEL) written as \u001b escapes, so a description from a plugin
// or a data file cannot drive the terminal. Other text is kept as it is.
std::string printable(const std::string& text);


}  // namespace plots::cli

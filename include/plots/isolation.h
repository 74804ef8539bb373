// Running a user's environment where its crash cannot take the caller down.
// A plugin's or a Python simulator's step() may segfault, abort(), throw
// something that is not a std::exception, or loop forever; in-process, any
// of these ends the tool and every finished run with it. run_isolated runs
// a piece of work (one learning run, one --check) in a forked child process
// and returns its answer, or, when the child died or hung, a report of
// what happened and where: the signal, and the last call into the
// environment the child had begun (which call, the episode, the step and
// the actions since reset), which the child writes to memory shared with
// the parent as it goes (EnvironmentWatch). The parent kills a child whose
// single call into the environment runs longer than the step time limit
// and reports the hang the same way.
//
// The contract:
// - `work` runs in the child, on a copy of the caller's memory (fork); what
//   it changes there is lost, only the string it returns comes back. It
//   must not rely on other threads of the caller (they do not exist in the
//   child) nor on locks another thread may hold at the fork (the C
//   library's allocator is safe; a caller's own mutexes are not).
// - The child ignores SIGINT, SIGTERM and SIGHUP (the caller decides when
//   to stop: a stop requested on the caller's token is passed to the
//   child's, IsolationContext::stop()) and dies with its parent (Linux).
// - A call into the environment is timed only while it runs (between
//   EnvironmentWatch::entering and left): an agent's own thinking between
//   steps, and building the environment, are not limited.
// - An exception escaping `work` is reported as a failure naming it; a
//   std::exception by its what().
// - POSIX only (fork, pipes, shared memory); on other systems
//   isolation_supported() is false and run_isolated runs `work` in-process.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "plots/environment.h"
#include "plots/export.h"
#include "plots/run_report.h"

namespace plots {

// The step time limit's default: long enough for any simulator the paper's
// domains resemble (a step takes microseconds to milliseconds), short
// enough that a hung run is reported within a coffee break.
inline constexpr double kDefaultStepTimeoutSeconds = 10.0;

struct PLOTS_API IsolationOptions {
  // A single call into the environment (reset, step, save or restore of a
  // snapshot) running longer than this is a hang: the child is killed with
  // SIGKILL and the run reported. 0 means no limit.
  double step_timeout_seconds = kDefaultStepTimeoutSeconds;
};

// Told before and after every call into the environment, so that whoever
// supervises the run can say where it was when the environment died or
// hung. The EpisodeRunner and the watched environments (watch_environment)
// call it; an implementation must be cheap (it runs on every step) and
// must not throw.
class PLOTS_API EnvironmentWatch {
 public:
  virtual ~EnvironmentWatch() = default;
  // What the run is doing ("learning", "verifying the learned plan on a
  // fresh instance", a conformance check's name); `stage` must outlive the
  // run (a string literal, or one the watch copies).
  virtual void stage(const std::string& stage) noexcept = 0;
  // Before a call: `call` ("step()", "reset()", ...) of step `step`
  // (0-based) of episode `episode` (1-based). For step() `action` is the
  // action taken; the actions since reset are those given for steps
  // 0 .. step - 1 of this episode (a watch keeps them by step).
  virtual void entering(const char* call, std::uint64_t episode, std::size_t step,
                        std::optional<Action> action) noexcept = 0;
  virtual void left() noexcept = 0;
};

// `make` with every environment it builds reporting its calls to `watch`:
// episodes are counted by reset() across the instances, steps from reset.
// For checks that drive environments themselves (the conformance checks);
// the EpisodeRunner reports its own position, which it knows better (it
// restores snapshots). `watch` must outlive the environments.
PLOTS_API EnvironmentFactory watch_environment(EnvironmentFactory make, EnvironmentWatch& watch);

// What the child can use: the watch to report to, the stop token the
// caller's stop request reaches, and a way to send what is finished so far
// (the parent keeps the last one sent, IsolatedResult::progress, which
// survives the child's death).
class PLOTS_API IsolationContext {
 public:
  virtual ~IsolationContext() = default;
  virtual EnvironmentWatch& watch() = 0;
  virtual const StopToken& stop() const = 0;
  virtual void send_progress(const std::string& text) = 0;
};

// Where the child was when it died or hung: its last call into the
// environment.
struct PLOTS_API EnvironmentPosition {
  std::string stage;
  std::string call;  // empty when the child had made no call yet
  bool inside_call = false;  // the call had begun and not returned
  std::uint64_t episode = 0;
  std::size_t step = 0;
  std::vector<Action> actions;  // since reset, the last being the one taken (for step())
  std::size_t actions_not_kept = 0;  // actions beyond what the shared memory holds
  // "in step() of episode 3, step 5, after the actions [0 1 2] (taking 1), while learning"
  std::string text() const;
};

struct PLOTS_API IsolatedResult {
  bool completed = false;  // the work returned; `answer` is what it returned
  std::string answer;
  // Otherwise what happened, with where: "killed by signal 11 (SIGSEGV) in
  // step() of episode 3, step 5, after ...", "hung: a step() call ran
  // longer than the step time limit of 10 s ...", "threw: ...".
  std::string failure;
  int signal = 0;          // the signal that ended the child, if one did
  bool timed_out = false;  // the parent killed it for the step time limit
  std::optional<EnvironmentPosition> position;
  std::string progress;  // the last text the work sent with send_progress
};

// Whether this system can run work in a child process.
PLOTS_API bool isolation_supported();

// Runs `work` in a child process (see the contract above) and waits for
// it. `stop`, when set and requested, is passed on to the child's token.
// Throws Error only when the child cannot be started (fork, pipe or
// shared memory refused).
PLOTS_API IsolatedResult run_isolated(const std::function<std::string(IsolationContext&)>& work,
                            const IsolationOptions& options = {}, const StopToken* stop = nullptr);

// The name of a signal, "SIGSEGV", or "signal N".
PLOTS_API std::string signal_name(int signal);

}  // namespace plots

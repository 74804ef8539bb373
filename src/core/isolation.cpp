#include "plots/isolation.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <new>

#include "detail/action_text.h"

#if defined(__unix__) || defined(__APPLE__)
#define PLOTS_HAVE_FORK 1
#include <fcntl.h>
#include <poll.h>
#include <sys/mman.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#if defined(__linux__)
#include <sys/prctl.h>
#endif
#else
#define PLOTS_HAVE_FORK 0
#endif

namespace plots {

std::string signal_name(int signal) {
  switch (signal) {
    case SIGSEGV: return "SIGSEGV";
    case SIGABRT: return "SIGABRT";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
#if PLOTS_HAVE_FORK
    case SIGBUS: return "SIGBUS";
    case SIGKILL: return "SIGKILL";
    case SIGPIPE: return "SIGPIPE";
    case SIGHUP: return "SIGHUP";
#endif
    default: return "signal " + std::to_string(signal);
  }
}

std::string EnvironmentPosition::text() const {
  if (call.empty()) return "before its first call into the environment" + (stage.empty() ? "" : ", while " + stage);
  std::string text = inside_call ? "in " + call : "after " + call + " returned,";
  text += " of episode " + std::to_string(episode) + ", step " + std::to_string(step);
  const bool stepping = call == "step()" && !actions.empty() && actions.size() == step + 1;
  std::vector<Action> before(actions.begin(), actions.end() - (stepping ? 1 : 0));
  text += ", after the actions " + detail::describe_actions(before);
  if (actions_not_kept > 0) text += " (and " + std::to_string(actions_not_kept) + " more not kept)";
  if (stepping) text += " (taking action " + std::to_string(actions.back()) + ")";
  if (!stage.empty()) text += ", while " + stage;
  return text;
}

namespace {

// Counts episodes by reset() across the instances one factory made, and
// steps from the last reset (or restore) of each instance.
class WatchedEnvironment final : public Environment {
 public:
  WatchedEnvironment(std::unique_ptr<Environment> inner, EnvironmentWatch& watch,
                     std::shared_ptr<std::uint64_t> episodes)
      : inner_(std::move(inner)), watch_(watch), episodes_(std::move(episodes)) {}

  int num_actions() const override { return inner_->num_actions(); }
  std::string action_name(Action action) const override { return inner_->action_name(action); }
  std::size_t observation_size() const override { return inner_->observation_size(); }
  Observation reset() override {
    episode_ = ++*episodes_;
    step_ = 0;
    const Call call(watch_, "reset()", episode_, 0, std::nullopt);
    return inner_->reset();
  }
  std::string render() const override {
    const Call call(watch_, "render()", episode_, step_, std::nullopt);
    return inner_->render();
  }
  bool supports_snapshots() const override { return inner_->supports_snapshots(); }
  void save_state(std::vector<std::int64_t>& words) const override {
    const Call call(watch_, "save_state()", episode_, step_, std::nullopt);
    inner_->save_state(words);
  }
  void restore_state(const std::int64_t* words, std::size_t count) override {
    const Call call(watch_, "restore_state()", episode_, step_, std::nullopt);
    inner_->restore_state(words, count);
  }

 protected:
  void apply_into(Action action, Observation& next) override {
    const Call call(watch_, "step()", episode_, step_, action);
    inner_->step_into(action, next);
    ++step_;
  }

 private:
  // entering() now, left() however the call ends.
  struct Call {
    Call(EnvironmentWatch& watch, const char* what, std::uint64_t episode, std::size_t step,
         std::optional<Action> action)
        : watch_(watch) {
      watch_.entering(what, episode, step, action);
    }
    ~Call() { watch_.left(); }
    EnvironmentWatch& watch_;
  };

  std::unique_ptr<Environment> inner_;
  EnvironmentWatch& watch_;
  std::shared_ptr<std::uint64_t> episodes_;
  std::uint64_t episode_ = 0;
  std::size_t step_ = 0;
};

}  // namespace

EnvironmentFactory watch_environment(EnvironmentFactory make, EnvironmentWatch& watch) {
  auto episodes = std::make_shared<std::uint64_t>(0);
  return [make = std::move(make), &watch, episodes]() -> std::unique_ptr<Environment> {
    auto inner = make();
    if (!inner) return nullptr;
    return std::make_unique<WatchedEnvironment>(std::move(inner), watch, episodes);
  };
}

bool isolation_supported() { return PLOTS_HAVE_FORK != 0; }

#if PLOTS_HAVE_FORK

namespace {

// What the child writes as it goes and the parent reads: a page or so of
// memory shared by the two (mmap before fork). Only the child writes,
// except `stop`, which only the parent sets.
struct SharedPosition {
  static constexpr std::size_t kActionsKept = std::size_t{1} << 16;
  static constexpr std::size_t kNameLength = 24;
  static constexpr std::size_t kStageLength = 160;

  std::atomic<std::uint64_t> calls_begun{0};
  std::atomic<std::uint64_t> calls_ended{0};
  std::atomic<std::uint64_t> episode{0};
  std::atomic<std::uint64_t> step{0};
  std::atomic<bool> stepping{false};  // the call is step() and actions[step] its action
  char call[kNameLength] = {};
  char stage[kStageLength] = {};
  StopToken stop;
  Action actions[kActionsKept] = {};
};

void copy_text(char* to, std::size_t capacity, const char* from) {
  std::size_t i = 0;
  for (; from[i] != '\0' && i + 1 < capacity; ++i) to[i] = from[i];
  to[i] = '\0';
}

bool write_all(int fd, const char* data, std::size_t size);
bool write_frame(int fd, char kind, const std::string& text);

class ChildContext final : public IsolationContext, EnvironmentWatch {
 public:
  ChildContext(SharedPosition& shared, int answer_fd) : shared_(shared), answer_fd_(answer_fd) {}
  EnvironmentWatch& watch() override { return *this; }
  const StopToken& stop() const override { return shared_.stop; }
  void send_progress(const std::string& text) override { write_frame(answer_fd_, 'P', text); }

  void stage(const std::string& stage) noexcept override {
    copy_text(shared_.stage, SharedPosition::kStageLength, stage.c_str());
  }
  void entering(const char* call, std::uint64_t episode, std::size_t step,
                std::optional<Action> action) noexcept override {
    shared_.episode.store(episode, std::memory_order_relaxed);
    shared_.step.store(step, std::memory_order_relaxed);
    if (action && step < SharedPosition::kActionsKept) shared_.actions[step] = *action;
    shared_.stepping.store(action.has_value(), std::memory_order_relaxed);
    if (call != last_call_) {  // the same literal as last time: the name is already there
      copy_text(shared_.call, SharedPosition::kNameLength, call);
      last_call_ = call;
    }
    shared_.calls_begun.fetch_add(1, std::memory_order_release);
  }
  void left() noexcept override {
    shared_.calls_ended.store(shared_.calls_begun.load(std::memory_order_relaxed), std::memory_order_release);
  }

 private:
  SharedPosition& shared_;
  const int answer_fd_;
  const char* last_call_ = nullptr;
};

EnvironmentPosition read_position(const SharedPosition& shared) {
  EnvironmentPosition position;
  position.stage = shared.stage;
  const std::uint64_t begun = shared.calls_begun.load(std::memory_order_acquire);
  if (begun == 0) return position;
  position.call = shared.call;
  position.inside_call = shared.calls_ended.load(std::memory_order_acquire) != begun;
  position.episode = shared.episode.load();
  position.step = static_cast<std::size_t>(shared.step.load());
  const std::size_t known = position.step + (shared.stepping.load() ? 1 : 0);
  const std::size_t kept = std::min(known, SharedPosition::kActionsKept);
  position.actions.assign(shared.actions, shared.actions + kept);
  position.actions_not_kept = known - kept;
  return position;
}

// What the child sends on the pipe, frames of a kind byte ('P' progress,
// then 'A' the answer or 'E' an escaped exception), eight bytes of length
// and the text.
constexpr std::size_t kFrameHeader = 9;

bool write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t written = ::write(fd, data, size);
    if (written < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += written;
    size -= static_cast<std::size_t>(written);
  }
  return true;
}

bool write_frame(int fd, char kind, const std::string& text) {
  char header[kFrameHeader];
  header[0] = kind;
  const std::uint64_t length = text.size();
  std::memcpy(header + 1, &length, sizeof length);
  return write_all(fd, header, sizeof header) && write_all(fd, text.data(), text.size());
}

[[noreturn]] void child_main(const std::function<std::string(IsolationContext&)>& work, SharedPosition& shared,
                             int answer_fd, pid_t parent) {
#if defined(__linux__)
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(125);  // the parent died before the line above
#else
  (void)parent;
#endif
  // The parent decides when to stop; a Ctrl-C reaches it and comes here
  // through the shared stop token.
  std::signal(SIGINT, SIG_IGN);
  std::signal(SIGTERM, SIG_IGN);
  std::signal(SIGHUP, SIG_IGN);
  std::signal(SIGPIPE, SIG_DFL);
  // A crash ends the child with its signal, which is what the parent
  // reports; a handler the caller installed (a test framework's, a crash
  // reporter's) would print as if the caller had crashed.
  for (int fatal : {SIGSEGV, SIGABRT, SIGBUS, SIGFPE, SIGILL}) std::signal(fatal, SIG_DFL);
  // The caller's alternate signal stack is its own business too.
  stack_t no_stack{};
  no_stack.ss_flags = SS_DISABLE;
  ::sigaltstack(&no_stack, nullptr);
  ChildContext context(shared, answer_fd);
  char kind = 'A';
  std::string text;
  try {
    text = work(context);
  } catch (const std::exception& e) {
    kind = 'E';
    text = std::string("threw: ") + e.what();
  } catch (...) {
    kind = 'E';
    text = "threw an exception that is not a std::exception";
  }
  const bool sent = write_frame(answer_fd, kind, text);
  // _exit, not exit: the parent's buffers and static destructors are the
  // parent's business, not the copy's.
  ::_exit(sent ? 0 : 124);
}

std::string describe_end(int status) {
  if (WIFSIGNALED(status)) return "killed by " + signal_name(WTERMSIG(status));
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  return "ended with wait status " + std::to_string(status);
}

std::string format_seconds(double seconds) {
  std::string text = std::to_string(seconds);
  while (text.size() > 1 && text.back() == '0') text.pop_back();
  if (!text.empty() && text.back() == '.') text.pop_back();
  return text;
}

}  // namespace

IsolatedResult run_isolated(const std::function<std::string(IsolationContext&)>& work, const IsolationOptions& options,
                            const StopToken* stop) {
  void* memory = ::mmap(nullptr, sizeof(SharedPosition), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (memory == MAP_FAILED) throw Error(std::string("isolation: cannot map shared memory: ") + std::strerror(errno));
  auto* shared = new (memory) SharedPosition();
  struct Unmap {
    void* memory;
    ~Unmap() { ::munmap(memory, sizeof(SharedPosition)); }
  } unmap{memory};

  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw Error(std::string("isolation: cannot make a pipe: ") + std::strerror(errno));
  const pid_t parent = ::getpid();
  const pid_t child = ::fork();
  if (child < 0) {
    const int error = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(std::string("isolation: cannot fork: ") + std::strerror(error));
  }
  if (child == 0) {
    ::close(fds[0]);
    child_main(work, *shared, fds[1], parent);
  }
  ::close(fds[1]);
  ::fcntl(fds[0], F_SETFL, ::fcntl(fds[0], F_GETFL) | O_NONBLOCK);

  // Another thread's child may hold a copy of this pipe's write end, so
  // the end of the answer is known from its length, not from end-of-file,
  // and the child's end from waitpid.
  std::string frame;  // what has come and is not yet a whole frame
  std::string progress;
  char final_kind = 0;  // 'A' or 'E' once the last frame is in
  std::string final_text;
  auto frame_complete = [&] {
    for (;;) {
      if (final_kind != 0) return true;
      if (frame.size() < kFrameHeader) return false;
      std::uint64_t length = 0;
      std::memcpy(&length, frame.data() + 1, sizeof length);
      if (frame.size() < kFrameHeader + length) return false;
      std::string text = frame.substr(kFrameHeader, length);
      const char kind = frame[0];
      frame.erase(0, kFrameHeader + length);
      if (kind == 'P') {
        progress = std::move(text);
      } else {
        final_kind = kind;
        final_text = std::move(text);
      }
    }
  };
  auto drain = [&] {
    char buffer[65536];
    for (;;) {
      const ssize_t got = ::read(fds[0], buffer, sizeof buffer);
      if (got > 0) {
        frame.append(buffer, static_cast<std::size_t>(got));
        continue;
      }
      if (got < 0 && errno == EINTR) continue;
      return;  // EAGAIN (nothing more now) or end of file
    }
  };

  using Clock = std::chrono::steady_clock;
  const auto limit = std::chrono::duration<double>(options.step_timeout_seconds);
  std::uint64_t timed_call = 0;
  Clock::time_point call_seen{};
  bool timed_out = false;
  int status = 0;
  bool reaped = false;
  while (!reaped) {
    pollfd readable{fds[0], POLLIN, 0};
    ::poll(&readable, 1, 20);
    drain();
    if (frame_complete()) {
      while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
      }
      reaped = true;
      break;
    }
    if (stop && stop->stop_requested()) shared->stop.request_stop();
    const std::uint64_t begun = shared->calls_begun.load(std::memory_order_acquire);
    if (options.step_timeout_seconds > 0 && !timed_out && begun != shared->calls_ended.load(std::memory_order_acquire)) {
      const auto now = Clock::now();
      if (begun != timed_call) {
        timed_call = begun;
        call_seen = now;
      } else if (now - call_seen > limit) {
        ::kill(child, SIGKILL);
        timed_out = true;
      }
    }
    const pid_t ended = ::waitpid(child, &status, WNOHANG);
    if (ended == child) {
      drain();
      reaped = true;
    }
  }
  ::close(fds[0]);

  IsolatedResult result;
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  result.timed_out = timed_out;
  result.progress = std::move(progress);
  if (frame_complete() && WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    if (final_kind == 'A') {
      result.completed = true;
      result.answer = std::move(final_text);
    } else {
      result.failure = std::move(final_text);
    }
    return result;
  }
  result.position = read_position(*shared);
  if (timed_out) {
    result.failure = "hung: " + (result.position->call.empty() ? std::string("a call") : "a " + result.position->call + " call") +
                     " ran longer than the step time limit of " + format_seconds(options.step_timeout_seconds) +
                     " s and was killed, " + result.position->text();
  } else {
    result.failure = describe_end(status) + " " + result.position->text();
  }
  return result;
}

#else

namespace {

// An in-process context, for systems without fork: the caller's stop, and a
// watch that forgets (there is no one to tell).
class InProcessContext final : public IsolationContext, EnvironmentWatch {
 public:
  explicit InProcessContext(const StopToken* stop) : stop_(stop) {}
  EnvironmentWatch& watch() override { return *this; }
  const StopToken& stop() const override { return stop_ ? *stop_ : never_; }
  void send_progress(const std::string&) override {}
  void stage(const std::string&) noexcept override {}
  void entering(const char*, std::uint64_t, std::size_t, std::optional<Action>) noexcept override {}
  void left() noexcept override {}

 private:
  const StopToken* stop_;
  StopToken never_;
};

IsolatedResult run_in_process(const std::function<std::string(IsolationContext&)>& work, const StopToken* stop) {
  IsolatedResult result;
  InProcessContext context(stop);
  try {
    result.answer = work(context);
    result.completed = true;
  } catch (const std::exception& e) {
    result.failure = std::string("threw: ") + e.what();
  } catch (...) {
    result.failure = "threw an exception that is not a std::exception";
  }
  return result;
}

}  // namespace

IsolatedResult run_isolated(const std::function<std::string(IsolationContext&)>& work, const IsolationOptions&,
                            const StopToken* stop) {
  return run_in_process(work, stop);
}

#endif

}  // namespace plots

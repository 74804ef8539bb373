#include "cli_common.h"

#include <pthread.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <limits>
#include <new>
#include <thread>

#include <CLI/CLI.hpp>

#include "plots/continuous/registry.h"
#include "plots/data_files.h"
#include "plots/errors.h"
#include "plots/plugin.h"

namespace plots::cli {

namespace {

// The limit apply_memory_limit() set, for the out-of-memory message.
std::uint64_t memory_limit_mebibytes = 0;

// Address space held back under the limit and given up at the first failed
// allocation, so that unwinding (nlohmann's destructor, for one, allocates
// its work list) and the message still have memory to run in; without it
// the second std::bad_alloc, in a noexcept destructor, ends in terminate.
void* memory_reserve = nullptr;

void release_reserve_and_fail() {
  std::free(memory_reserve);
  memory_reserve = nullptr;
  throw std::bad_alloc();
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

}  // namespace

namespace {

// Flushes standard output (both the C and the C++ stream); false when a
// write to it failed, now or earlier.
bool flush_standard_output() {
  std::cout.flush();
  const bool flushed = std::fflush(stdout) == 0;
  return flushed && !std::ferror(stdout) && !std::cout.fail();
}

int guarded_body(const std::string& tool, const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::cerr << tool << ": error: " << e.what() << "\n";
    return kUsageError;
  } catch (const std::bad_alloc&) {
    std::cerr << tool << ": out of memory: the run needed more than "
              << (memory_limit_mebibytes ? "the limit of " + std::to_string(memory_limit_mebibytes) + " MiB (--max-memory)"
                                         : std::string("the memory available"))
              << "; stopped (raise --max-memory, or use a shorter demonstration or a smaller configuration)\n";
    return kNotLearned;
  } catch (const EnvironmentContractError& e) {
    std::cerr << tool << ": environment error: " << e.what() << "\n";
    return kInternalError;
  } catch (const std::exception& e) {
    std::cerr << tool << ": internal error: " << e.what() << "\n";
    return kInternalError;
  } catch (...) {
    std::cerr << tool << ": internal error: an exception that is not a std::exception (thrown by an environment's "
              << "or agent's own code?)\n";
    return kInternalError;
  }
}

}  // namespace

int run_guarded(const std::string& tool, const std::function<int()>& body) {
  const int code = guarded_body(tool, body);
  errno = 0;
  if (flush_standard_output()) return code;
  const std::string reason = errno != 0 ? std::strerror(errno) : "the stream reported an error";
  std::cerr << tool << ": error: cannot write to standard output: " << reason << "; the output is incomplete\n";
  return std::max<int>(code, kUsageError);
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
  for (const CLI::Option* option : app.get_options()) {
    if (option->count() == 0 || option->get_lnames().empty()) continue;
    for (const std::string& value : option->results()) {
      if (!value.empty()) continue;
      const bool file = option->get_type_name() == "FILE" || option->get_type_name() == "DIR";
      throw InputError("--" + option->get_lnames().front() + ": empty " + (file ? "file name" : "value"));
    }
  }
  return std::nullopt;
}

std::string quote_input(const std::string& text) { return quoted(text); }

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
        // Digits only, so strtoull fails on nothing but a value beyond 64 bits.
        errno = 0;
        std::strtoull(text.c_str(), nullptr, 10);
        if (errno == ERANGE) return "'" + text + "' is too large; the largest is 18446744073709551615";
        return "";
      },
      positive ? "POSITIVE" : "NON-NEGATIVE");
}

void add_memory_option(CLI::App& app, std::uint64_t& mebibytes) {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGESIZE);
  if (pages > 0 && page_size > 0) {
    mebibytes = static_cast<std::uint64_t>(pages) / 4 * 3 * static_cast<std::uint64_t>(page_size) >> 20;
  }
  app.add_option("--max-memory", mebibytes,
                 "stop with 'out of memory' (exit 1) rather than use more than this many MiB of address space, and "
                 "stop a learning run whose resident memory passes it (exit 1, its partial result reported); 0: no "
                 "limit (default: 3/4 of the physical memory)")
      ->capture_default_str()
      ->check(whole_number(false));
}

void apply_memory_limit(std::uint64_t mebibytes) {
  if (mebibytes == 0 || kSanitized) return;
  if (mebibytes > (std::numeric_limits<rlim_t>::max() >> 20)) {
    throw InputError("--max-memory: " + std::to_string(mebibytes) + " MiB is beyond what the system can limit");
  }
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) != 0) throw Error(std::string("getrlimit: ") + std::strerror(errno));
  const rlim_t wanted = static_cast<rlim_t>(mebibytes) << 20;
  // A reserve of half the limit (at least 32 MiB) on top of it: address
  // space only, never touched, so it costs no memory, and freed at the first
  // failed allocation so that stopping has room. Half, because nlohmann's
  // destructor needs a work list as long as the largest array it frees,
  // while unwinding. The run itself gets `mebibytes`, as the flag says.
  const rlim_t reserve = std::max<rlim_t>(rlim_t{32} << 20, wanted / 2);
  const rlim_t with_reserve = wanted + reserve;
  // Never raise a limit set from outside (ulimit -v); only lower it.
  if (limit.rlim_cur != RLIM_INFINITY && limit.rlim_cur <= with_reserve) {
    memory_limit_mebibytes = std::min<std::uint64_t>(mebibytes, static_cast<std::uint64_t>(limit.rlim_cur >> 20));
    return;
  }
  limit.rlim_cur = with_reserve;
  if (setrlimit(RLIMIT_AS, &limit) != 0) throw Error(std::string("setrlimit: ") + std::strerror(errno));
  memory_limit_mebibytes = mebibytes;
  memory_reserve = std::malloc(static_cast<std::size_t>(reserve));
  std::set_new_handler(release_reserve_and_fail);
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

std::set<std::string> IsolationChoice::isolated(const Registry& registry) const {
  std::set<std::string> names;
  if (mode == "off") return names;
  const std::vector<std::string> builtin = mode == "on" ? std::vector<std::string>{} : tool_registry({}).environment_names();
  for (const std::string& name : registry.environment_names()) {
    if (std::find(builtin.begin(), builtin.end(), name) == builtin.end()) names.insert(name);
  }
  return names;
}

bool IsolationChoice::isolates(const Registry& registry, const std::string& environment) const {
  return isolated(registry).count(environment) > 0;
}

IsolationOptions IsolationChoice::options() const {
  IsolationOptions isolation;
  isolation.step_timeout_seconds = step_timeout_seconds;
  return isolation;
}

void add_isolation_options(CLI::App& app, IsolationChoice& choice, const std::string& what) {
  app.add_option("--isolate", choice.mode,
                 "run " + what + " in a child process, so that a crash or hang of the environment ends only that: "
                 "auto (the plugins' environments), on (every one), off")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "on", "off"}));
  app.add_option("--step-timeout", choice.step_timeout_seconds,
                 "SECONDS one call into an isolated environment may take before it is killed as hung (0: no limit)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
}

void check_writable(const std::string& path, const std::string& flag) {
  if (!path.empty()) check_output_file(path, flag);
}

void check_png_output(const std::string& path, const std::string& flag) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
  if (extension != ".png") throw InputError(flag + ": '" + path + "' must name a .png file (the figure is a PNG)");
  check_output_file(path, flag);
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

// A second signal sooner than this after the first is taken as the same one.
constexpr std::chrono::milliseconds kRepeatWindow{500};

struct StopOnSignal::Watcher {
  Watcher(StopToken& stop_token, std::string tool_name, std::function<void(const std::string&)> second)
      : stop(stop_token), tool(std::move(tool_name)), on_second(std::move(second)) {}

  StopToken& stop;
  std::string tool;
  std::function<void(const std::string&)> on_second;
  sigset_t signals{};
  sigset_t previous_mask{};
  std::atomic<bool> closing{false};
  int wake_signal = 0;  // one of `signals`, sent to the thread to end it
  std::thread thread;

  void watch() {
    bool stopping = false;
    std::chrono::steady_clock::time_point first;
    for (;;) {
      int signal = 0;
      if (sigwait(&signals, &signal) != 0) continue;
      if (closing.load()) return;
      const std::string name = signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "SIGHUP";
      // `timeout` sends its signal to the tool and again to its process
      // group, and Ctrl-C reaches every process of a pipeline: a repeat
      // within kRepeatWindow is that one signal, not a second request.
      if (stopping && std::chrono::steady_clock::now() - first < kRepeatWindow) continue;
      if (!stopping) {
        stopping = true;
        first = std::chrono::steady_clock::now();
        stop.request_stop();
        std::cerr << "\n" << tool << ": " << name << ": stopping after the work in progress (a second signal ends "
                  << "at once, keeping what is finished)\n";
        continue;
      }
      std::cerr << "\n" << tool << ": second " << name << ": ending now\n";
      bool written = true;
      if (on_second) {
        try {
          on_second(name);
        } catch (const std::exception& e) {
          std::cerr << tool << ": error: " << e.what() << "\n";
          written = false;
        }
      }
      written = flush_standard_output() && written;
      std::_Exit(written ? kNotLearned : kUsageError);
    }
  }
};

StopOnSignal::StopOnSignal(StopToken& stop, std::string tool, std::function<void(const std::string&)> on_second)
    : watcher_(std::make_unique<Watcher>(stop, std::move(tool), std::move(on_second))) {
  sigemptyset(&watcher_->signals);
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction current {};
    if (sigaction(signal, nullptr, &current) == 0 && current.sa_handler == SIG_IGN) continue;
    sigaddset(&watcher_->signals, signal);
    if (!watcher_->wake_signal) watcher_->wake_signal = signal;
  }
  if (!watcher_->wake_signal) return;  // every one ignored
  pthread_sigmask(SIG_BLOCK, &watcher_->signals, &watcher_->previous_mask);
  watcher_->thread = std::thread([watcher = watcher_.get()] { watcher->watch(); });
}

StopOnSignal::~StopOnSignal() {
  if (!watcher_->thread.joinable()) return;
  watcher_->closing = true;
  pthread_kill(watcher_->thread.native_handle(), watcher_->wake_signal);
  watcher_->thread.join();
  // A signal still pending now (the wake-up, when the watcher took a real
  // signal instead, or timeout's repeat to the process group) would take its
  // default action once unblocked and kill the tool before it reports what
  // it finished: take them here. The work they asked to stop is over.
  const timespec now{0, 0};
  while (sigtimedwait(&watcher_->signals, nullptr, &now) > 0) watcher_->stop.request_stop();
  pthread_sigmask(SIG_SETMASK, &watcher_->previous_mask, nullptr);
}

void refuse_colliding_paths(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs) {
  namespace fs = std::filesystem;
  auto same_file = [](const std::string& a, const std::string& b) {
    std::error_code error;
    if (fs::exists(a, error) && fs::exists(b, error)) return fs::equivalent(a, b, error);
    const fs::path canonical_a = fs::weakly_canonical(fs::absolute(a), error);
    const fs::path canonical_b = fs::weakly_canonical(fs::absolute(b), error);
    return canonical_a == canonical_b;
  };
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    if (outputs[i].path.empty()) continue;
    for (std::size_t j = 0; j < i + inputs.size(); ++j) {
      const NamedPath& other = j < i ? outputs[j] : inputs[j - i];
      if (other.path.empty() || !same_file(outputs[i].path, other.path)) continue;
      const bool input = j >= i;
      throw InputError(outputs[i].flag + " and " + other.flag + " name the same file (" + quote_input(outputs[i].path) +
                       (outputs[i].path == other.path ? "" : " and " + quote_input(other.path)) + "); " +
                       (input ? "writing it would replace the input" : "one would overwrite the other"));
    }
  }
}

std::string printable(const std::string& text) {
  static const char* const kHex = "0123456789abcdef";
  std::string shown;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto byte = static_cast<unsigned char>(text[i]);
    const auto next = i + 1 < text.size() ? static_cast<unsigned char>(text[i + 1]) : 0;
    unsigned control = 0x100;  // none
    if (byte < 0x20 || byte == 0x7f) {
      control = byte;
    } else if (byte == 0xc2 && next >= 0x80 && next <= 0x9f) {  // U+0080 .. U+009F in UTF-8
      control = next;
      ++i;
    }
    if (control == 0x100) {
      shown += text[i];
    } else {
      shown += std::string("\\u00") + kHex[control >> 4] + kHex[control & 0xf];
    }
  }
  return shown;
}

}  // namespace plots::cli

// plots-bench: the paper's Table 1 in one command. Runs every chosen agent on
// every chosen environment's committed demonstration for many seeds, in
// parallel, and prints episodes to learn (mean and spread), success rate,
// steps and wall time beside the paper's figure; optionally writes every run
// as CSV and JSON and draws learning curves.
//
// Each run builds its own environment, agent and EpisodeRunner from the
// registry and its seed, so its result depends on the seed alone, never on
// the thread that ran it or the order the runs finished in.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "plots/plots.h"

extern char** environ;

namespace {

// ---------------------------------------------------------------------------
// The paper's Table 1 (Mu, Goel, Brunskill, AAMAS 2019): average episodes
// until the procedure is learned. "30,000+" (RMax+ and UCB+ on Piano) means
// not learned within the paper's 30,000-episode budget. This is the only
// place the paper's numbers live.
struct PaperFigure {
  const char* environment;
  const char* agent;
  double episodes;
  bool at_least;  // "30,000+": the budget, a lower bound
};

constexpr PaperFigure kPaperTable1[] = {
    {"island", "sketch", 92, false}, {"island", "nosketch", 80, false}, {"island", "bps", 137, false},
    {"island", "oracle", 72, false}, {"island", "rmax", 265, false},    {"island", "ucb", 265, false},
    {"gem", "sketch", 43, false},    {"gem", "nosketch", 43, false},    {"gem", "bps", 44, false},
    {"gem", "oracle", 43, false},    {"gem", "rmax", 86, false},        {"gem", "ucb", 86, false},
    {"piano", "sketch", 405, false}, {"piano", "nosketch", 392, false}, {"piano", "bps", 539, false},
    {"piano", "oracle", 206, false}, {"piano", "rmax", 30000, true},    {"piano", "ucb", 30000, true},
    {"cpr", "sketch", 319, false},   {"cpr", "nosketch", 286, false},   {"cpr", "bps", 2005, false},
    {"cpr", "oracle", 455, false},   {"cpr", "rmax", 4230, false},      {"cpr", "ucb", 4302, false},
};
// The table's row and column order, used for the default ordering.
const std::vector<std::string> kPaperEnvironments = {"island", "gem", "piano", "cpr"};
const std::vector<std::string> kPaperAgents = {"sketch", "nosketch", "bps", "oracle", "rmax", "ucb"};
// The paper's budget, our default.
constexpr std::uint64_t kPaperBudget = 30000;

std::optional<PaperFigure> paper_figure(const std::string& environment, const std::string& agent) {
  for (const PaperFigure& figure : kPaperTable1) {
    if (environment == figure.environment && agent == figure.agent) return figure;
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------

constexpr const char* kDescription =
    "Reproduce the paper's Table 1: learn every chosen environment's committed demonstration with every\n"
    "chosen agent for many seeds, in parallel, and compare episodes to learn with the paper's figures.\n\n"
    "Defaults: every registered environment except the synthetic chains (chain, chain-*: test and scaling\n"
    "fixtures with no Table 1 row; '--envs all' includes them), every registered agent but the\n"
    "policy-gradient baselines (thousands of episodes a run: name them with --agents),\n"
    "100 seeds (1..100), the paper's budget of 30000 episodes per run, one thread per core.\n\n"
    "Examples:\n"
    "  plots-bench --jobs 2\n"
    "  plots-bench --envs island,gem --agents sketch,bps,rmax --seeds 20 --csv runs.csv\n"
    "  plots-bench --envs chain --agents bps,rmax --seeds 3 --json runs.json --plot curves.png\n\n"
    "Every run's result depends only on its seed; every CSV column but the last (wall_seconds) is the\n"
    "same for any --jobs. A progress bar is drawn on stderr when stderr is a terminal.\n"
    "--plot writes the curve data as JSON and runs plot_curves.py on it (from the source tree's scripts/,\n"
    "else the installed share/plots/scripts/; $PLOTS_PLOT_SCRIPT overrides) with Python 3 and matplotlib:\n"
    "$PLOTS_PYTHON if set, else /usr/bin/python3, else python3.\n\n"
    "Exit codes: 0 the benchmark ran (whether or not every run learned); 2 usage or input error;\n"
    "            3 an environment broke its contract, the plot script failed, or an internal error.";

struct Options {
  std::string environments;
  std::string agents;
  std::uint64_t seeds = 100;
  std::uint64_t first_seed = 1;
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  std::uint64_t max_episodes = kPaperBudget;
  int hypotheses = 0;
  std::string csv_file;
  std::string json_file;
  std::string plot_file;
  std::string curves_file;
};

// CLI11's PositiveNumber reports its range as 0 to DBL_MAX; these say what
// is wanted.
CLI::Validator whole_number(bool positive) {
  return CLI::Validator(
      [positive](std::string& text) -> std::string {
        const bool digits =
            !text.empty() && std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isdigit(c); });
        if (!digits || (positive && text.find_first_not_of('0') == std::string::npos)) {
          return std::string("must be a ") + (positive ? "positive" : "non-negative") + " whole number, got '" + text + "'";
        }
        return "";
      },
      positive ? "POSITIVE" : "NON-NEGATIVE");
}

bool is_synthetic_chain(const std::string& name) { return name == "chain" || name.rfind("chain-", 0) == 0; }

std::vector<std::string> split_list(const std::string& text, const std::string& flag) {
  std::vector<std::string> names;
  std::stringstream stream(text);
  std::string name;
  while (std::getline(stream, name, ',')) {
    if (name.empty()) throw plots::InputError(flag + ": empty name in '" + text + "'");
    if (std::find(names.begin(), names.end(), name) != names.end()) {
      throw plots::InputError(flag + ": '" + name + "' is listed twice");
    }
    names.push_back(name);
  }
  if (names.empty()) throw plots::InputError(flag + ": no names given");
  return names;
}

// The paper's order first, then the rest alphabetically (as given).
std::vector<std::string> paper_order(std::vector<std::string> names, const std::vector<std::string>& paper) {
  std::stable_sort(names.begin(), names.end(), [&](const std::string& a, const std::string& b) {
    auto rank = [&](const std::string& n) {
      auto it = std::find(paper.begin(), paper.end(), n);
      return static_cast<std::size_t>(it - paper.begin());
    };
    return rank(a) < rank(b);
  });
  return names;
}

std::vector<std::string> choose_environments(const plots::Registry& registry, const std::string& flag_value) {
  const std::vector<std::string> registered = registry.environment_names();
  if (flag_value == "all") return paper_order(registered, kPaperEnvironments);
  if (!flag_value.empty()) {
    std::vector<std::string> names = split_list(flag_value, "--envs");
    for (const std::string& name : names) registry.environment(name);  // throws, listing valid names
    return names;
  }
  std::vector<std::string> names;
  for (const std::string& name : registered) {
    if (!is_synthetic_chain(name)) names.push_back(name);
  }
  if (names.empty()) {
    std::cerr << "plots-bench: note: only synthetic environments are registered; benchmarking them\n";
    names = registered;
  }
  return paper_order(names, kPaperEnvironments);
}

std::vector<std::string> choose_agents(const plots::Registry& registry, const std::string& flag_value) {
  if (flag_value.empty()) {
    std::vector<std::string> names;
    for (const std::string& name : registry.agent_names()) {
      if (!registry.agent(name).policy_gradient) names.push_back(name);
    }
    return paper_order(names, kPaperAgents);
  }
  std::vector<std::string> names = split_list(flag_value, "--agents");
  for (const std::string& name : names) registry.agent(name);
  return names;
}

// Fails before a long run rather than after it.
void check_writable(const std::string& path, const std::string& flag) {
  if (path.empty()) return;
  namespace fs = std::filesystem;
  const fs::path parent = fs::absolute(fs::path(path)).parent_path();
  if (!fs::is_directory(parent)) {
    throw plots::InputError(flag + ": cannot write '" + path + "': directory '" + parent.string() + "' does not exist");
  }
  if (fs::is_directory(path)) throw plots::InputError(flag + ": '" + path + "' is a directory");
}

// The processor, for the record a benchmark's numbers need ("" if unknown).
std::string cpu_model() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "";
}

// ---------------------------------------------------------------------------
// Running another program (the plot script) without a shell, so no path
// needs quoting.

int run_program(const std::vector<std::string>& argv, bool silent) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (silent) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  }
  std::vector<char*> args;
  for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

struct Plotter {
  std::string python;
  std::string script;
};

// The plot script: $PLOTS_PLOT_SCRIPT, else the source tree's scripts/ (a
// build run in place), else the installed share/plots/scripts/.
std::string find_plot_script() {
  if (const char* from_environment = std::getenv("PLOTS_PLOT_SCRIPT"); from_environment && *from_environment) {
    if (std::filesystem::is_regular_file(from_environment)) return from_environment;
    throw plots::InputError(std::string("PLOTS_PLOT_SCRIPT is set to '") + from_environment + "', which is not a file");
  }
  std::string searched;
  for (const char* directory : {PLOTS_SOURCE_SCRIPT_DIR, PLOTS_INSTALL_SCRIPT_DIR}) {
    const std::string candidate = std::string(directory) + "/plot_curves.py";
    if (std::filesystem::is_regular_file(candidate)) return candidate;
    searched += " '" + candidate + "'";
  }
  throw plots::InputError("--plot: cannot find plot_curves.py; searched" + searched + "; set PLOTS_PLOT_SCRIPT");
}

// The distribution's matplotlib belongs to /usr/bin/python3; the python3
// first on PATH may be another interpreter (pyenv, a venv) without it.
std::string find_python_with_matplotlib() {
  std::vector<std::string> candidates;
  if (const char* chosen = std::getenv("PLOTS_PYTHON"); chosen && *chosen) {
    candidates = {chosen};
  } else {
    candidates = {"/usr/bin/python3", "python3"};
  }
  for (const std::string& python : candidates) {
    if (run_program({python, "-c", "import matplotlib"}, true) == 0) return python;
  }
  throw plots::InputError("--plot needs Python 3 with matplotlib, but none of " + plots::cli::join(candidates) +
                          " can import it; install the distribution's python3-matplotlib (scripts/setup.sh) "
                          "or set PLOTS_PYTHON to an interpreter that has it");
}

// ---------------------------------------------------------------------------

struct Job {
  std::size_t environment;
  std::size_t agent;
  std::uint64_t seed;
};

struct RunRecord {
  bool ran = false;
  plots::Outcome outcome = plots::Outcome::budget_exhausted;
  std::uint64_t episodes = 0;
  std::uint64_t steps = 0;
  long long backtracks = 0;
  std::size_t plan_length = 0;
  double wall_seconds = 0;
  std::vector<float> curve;  // fraction learned at each point of the curve grid
};

const char* outcome_id(plots::Outcome outcome) {
  switch (outcome) {
    case plots::Outcome::learned: return "learned";
    case plots::Outcome::budget_exhausted: return "budget_exhausted";
    case plots::Outcome::no_plan_exists: return "no_plan_exists";
  }
  return "unknown";
}

// Episode counts at which curves are sampled: about 200 points spaced evenly
// on a log scale from 1 to the budget, which is what the plot's axis shows.
std::vector<std::uint64_t> curve_grid(std::uint64_t budget) {
  std::vector<std::uint64_t> grid;
  const int points = 200;
  const double top = std::log(static_cast<double>(budget));
  for (int i = 0; i <= points; ++i) {
    const auto episodes = static_cast<std::uint64_t>(std::llround(std::exp(top * i / points)));
    if (grid.empty() || episodes > grid.back()) grid.push_back(std::max<std::uint64_t>(1, episodes));
  }
  if (grid.back() != budget) grid.push_back(budget);
  return grid;
}

// The fraction of the procedure learned after e episodes: the longest
// prefix any of the first e episodes matched, over H. After the run ended it
// stays where it ended (1 if learned).
std::vector<float> sample_curve(const plots::LearnResult& result, const std::vector<std::uint64_t>& grid) {
  std::vector<float> samples;
  samples.reserve(grid.size());
  const double horizon = static_cast<double>(std::max<std::size_t>(1, result.horizon));
  std::uint32_t best = 0;
  std::size_t seen = 0;
  for (std::uint64_t episodes : grid) {
    while (seen < result.matched_per_episode.size() && seen < episodes) {
      best = std::max(best, result.matched_per_episode[seen]);
      ++seen;
    }
    samples.push_back(static_cast<float>(best / horizon));
  }
  return samples;
}

struct PairSummary {
  std::string environment;
  std::string agent;
  std::size_t horizon = 0;
  std::optional<std::string> not_applicable;  // why the agent cannot run on this demo
  std::size_t runs = 0;
  std::size_t learned = 0;
  bool censored = false;  // some run hit the budget: the mean is a lower bound
  double episodes_mean = 0, episodes_sd = 0, steps_mean = 0, wall_mean = 0;
  std::uint64_t episodes_max = 0;
  std::vector<double> curve_mean, curve_lower, curve_upper;
};

double quantile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(values.size() - 1, below + 1);
  return values[below] + (values[above] - values[below]) * (position - static_cast<double>(below));
}

std::string format_fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

std::string paper_label(const std::string& environment, const std::string& agent) {
  const auto figure = paper_figure(environment, agent);
  if (!figure) return "-";
  return format_fixed(figure->episodes, 0) + (figure->at_least ? "+" : "");
}

std::string episodes_label(const PairSummary& pair) {
  return format_fixed(pair.episodes_mean, 1) + (pair.censored ? "+" : "") + " ± " + format_fixed(pair.episodes_sd, 1);
}

void print_table(const std::vector<PairSummary>& pairs) {
  const std::vector<std::string> header = {"environment", "agent", "H", "learned", "episodes (mean ± sd)", "paper",
                                           "steps (mean)", "wall s (mean)"};
  std::vector<std::vector<std::string>> rows;
  for (const PairSummary& pair : pairs) {
    if (pair.not_applicable) {
      rows.push_back({pair.environment, pair.agent, std::to_string(pair.horizon), "n/a", "n/a (see below)",
                      paper_label(pair.environment, pair.agent), "", ""});
      continue;
    }
    rows.push_back({pair.environment, pair.agent, std::to_string(pair.horizon),
                    std::to_string(pair.learned) + "/" + std::to_string(pair.runs), episodes_label(pair),
                    paper_label(pair.environment, pair.agent), format_fixed(pair.steps_mean, 0),
                    format_fixed(pair.wall_mean, 4)});
  }
  // Display widths count code points, so "±" is one column.
  auto width = [](const std::string& text) {
    std::size_t count = 0;
    for (unsigned char c : text) count += (c & 0xC0) != 0x80;
    return count;
  };
  std::vector<std::size_t> widths(header.size());
  for (std::size_t c = 0; c < header.size(); ++c) {
    widths[c] = width(header[c]);
    for (const auto& row : rows) widths[c] = std::max(widths[c], width(row[c]));
  }
  auto print_row = [&](const std::vector<std::string>& cells) {
    std::string line;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const bool numeric = c == 2 || c >= 5;
      const std::string pad(widths[c] > width(cells[c]) ? widths[c] - width(cells[c]) : 0, ' ');
      line += numeric ? pad + cells[c] : cells[c] + pad;
      if (c + 1 < cells.size()) line += "  ";
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    std::cout << line << "\n";
  };
  print_row(header);
  for (const auto& row : rows) print_row(row);
  if (std::any_of(pairs.begin(), pairs.end(), [](const PairSummary& p) { return p.censored; })) {
    std::cout << "+ some runs were not learned within the budget; they count as the budget, so the mean is a lower "
                 "bound (as the paper's \"30000+\")\n";
  }
  for (const PairSummary& pair : pairs) {
    if (pair.not_applicable) std::cout << "n/a: " << pair.agent << " on " << pair.environment << ": " << *pair.not_applicable << "\n";
  }
}

class ProgressBar {
 public:
  explicit ProgressBar(std::size_t total) : total_(total), enabled_(isatty(STDERR_FILENO) != 0) {}

  void draw(std::size_t done, double elapsed) const {
    if (!enabled_) return;
    const int width = 30;
    const int filled = total_ == 0 ? width : static_cast<int>(width * done / total_);
    std::fprintf(stderr, "\r[%s%s] %zu/%zu runs, %.1f s", std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(width - filled), '.').c_str(), done, total_, elapsed);
    std::fflush(stderr);
  }

  void finish() const {
    if (enabled_) std::fprintf(stderr, "\r%*s\r", 70, "");
  }

 private:
  std::size_t total_;
  bool enabled_;
};

// ---------------------------------------------------------------------------

int run(int argc, char** argv) {
  CLI::App app{kDescription, "plots-bench"};
  Options options;
  app.add_option("--envs", options.environments,
                 "comma-separated environments, or 'all' (default: every registered one but the synthetic chains)");
  app.add_option("--agents", options.agents,
                 "comma-separated agents (default: every registered agent but the policy-gradient ones)");
  app.add_option("--seeds", options.seeds, "number of seeds per environment and agent")
      ->capture_default_str()
      ->check(whole_number(true));
  app.add_option("--first-seed", options.first_seed, "the seeds are first-seed .. first-seed + seeds - 1")
      ->capture_default_str()
      ->check(whole_number(false));
  app.add_option("--jobs", options.jobs, "threads running seeds in parallel")
      ->capture_default_str()
      ->check(whole_number(true));
  app.add_option("--max-episodes", options.max_episodes, "episode budget of each run (the paper's: 30000)")
      ->capture_default_str()
      ->check(whole_number(true));
  app.add_option("--hypotheses", options.hypotheses, "active hypotheses N1 for hypothesis-tracking agents (0 = default)")
      ->check(whole_number(false));
  app.add_option("--csv", options.csv_file, "write one row per run to FILE");
  app.add_option("--json", options.json_file, "write the configuration, the summary and every run to FILE");
  app.add_option("--plot", options.plot_file, "draw learning curves to FILE.png (needs matplotlib)");
  app.add_option("--curves", options.curves_file,
                 "where --plot keeps the curve data it plots (default: the plot's name with .curves.json)");

  if (auto stop = plots::cli::parse_command_line(app, argc, argv)) return *stop;

  const plots::Registry& registry = plots::Registry::builtin();
  const std::vector<std::string> environments = choose_environments(registry, options.environments);
  const std::vector<std::string> agents = choose_agents(registry, options.agents);
  if (options.first_seed > UINT64_MAX - options.seeds) throw plots::InputError("--first-seed: seeds would overflow");

  std::optional<Plotter> plotter;
  if (!options.plot_file.empty()) {
    const std::string& plot = options.plot_file;
    std::string extension = std::filesystem::path(plot).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
    if (extension != ".png") throw plots::InputError("--plot: '" + plot + "' must name a .png file");
    if (options.curves_file.empty()) options.curves_file = plot.substr(0, plot.size() - 4) + ".curves.json";
    check_writable(plot, "--plot");
    check_writable(options.curves_file, "--curves");
    plotter = Plotter{find_python_with_matplotlib(), find_plot_script()};
  } else if (!options.curves_file.empty()) {
    throw plots::InputError("--curves: only used with --plot");
  }
  check_writable(options.csv_file, "--csv");
  check_writable(options.json_file, "--json");

  // Demos are loaded once, up front, so a bad committed demo is a usage
  // error before anything runs; each run gets its own copy.
  std::vector<plots::Demonstration> demos;
  for (const std::string& name : environments) demos.push_back(registry.default_demo(name));

  std::vector<Job> jobs;
  for (std::size_t e = 0; e < environments.size(); ++e) {
    for (std::size_t a = 0; a < agents.size(); ++a) {
      for (std::uint64_t s = 0; s < options.seeds; ++s) jobs.push_back(Job{e, a, options.first_seed + s});
    }
  }
  const std::vector<std::uint64_t> grid = curve_grid(options.max_episodes);
  const unsigned threads = static_cast<unsigned>(std::min<std::size_t>(options.jobs, std::max<std::size_t>(1, jobs.size())));

  std::cout << "plots-bench: " << environments.size() << " environments (" << plots::cli::join(environments) << ") x "
            << agents.size() << " agents (" << plots::cli::join(agents) << ") x " << options.seeds
            << " seeds = " << jobs.size() << " runs on " << threads << (threads == 1 ? " thread" : " threads")
            << ", at most " << options.max_episodes
            << " episodes each\n"
            << std::flush;

  const std::size_t pair_count = environments.size() * agents.size();
  std::vector<RunRecord> records(jobs.size());
  std::vector<std::optional<std::string>> not_applicable(pair_count);
  std::vector<char> skip_pair(pair_count, 0);
  std::mutex shared;  // guards not_applicable, skip_pair, failure
  std::exception_ptr failure;
  std::atomic<std::size_t> next_job{0};
  std::atomic<std::size_t> finished{0};
  std::atomic<bool> stop{false};

  plots::AgentConfig config;
  config.hypotheses = options.hypotheses;
  const auto started = std::chrono::steady_clock::now();

  auto worker = [&] {
    for (;;) {
      const std::size_t index = next_job.fetch_add(1);
      if (index >= jobs.size() || stop.load()) return;
      const Job& job = jobs[index];
      const std::size_t pair = job.environment * agents.size() + job.agent;
      {
        std::lock_guard<std::mutex> lock(shared);
        if (skip_pair[pair]) {
          ++finished;
          continue;
        }
      }
      try {
        plots::RunnerOptions runner_options;
        runner_options.seed = job.seed;
        runner_options.max_episodes = options.max_episodes;
        runner_options.record_curve = plotter.has_value();
        plots::EpisodeRunner runner(registry.environment(environments[job.environment]).make, demos[job.environment],
                                    runner_options);
        auto agent = registry.agent(agents[job.agent]).make(config);
        const plots::LearnResult result = runner.learn(*agent, agents[job.agent]);
        RunRecord& record = records[index];
        record.ran = true;
        record.outcome = result.outcome;
        record.episodes = result.episodes;
        record.steps = result.steps;
        record.backtracks = result.backtracks;
        record.plan_length = result.plan.size();
        record.wall_seconds = result.wall_seconds;
        if (plotter) record.curve = sample_curve(result, grid);
      } catch (const plots::InputError& e) {
        // The agent cannot work on this demo (e.g. it needs a sketch the demo
        // lacks): that holds for every seed, so the pair is reported as not
        // applicable instead of failing the whole benchmark.
        std::lock_guard<std::mutex> lock(shared);
        skip_pair[pair] = 1;
        if (!not_applicable[pair]) not_applicable[pair] = e.what();
      } catch (...) {
        std::lock_guard<std::mutex> lock(shared);
        if (!failure) failure = std::current_exception();
        stop = true;
      }
      ++finished;
    }
  };

  ProgressBar progress(jobs.size());
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(); };
  while (finished.load() < jobs.size() && !stop.load()) {
    progress.draw(finished.load(), elapsed());
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  for (std::thread& thread : pool) thread.join();
  progress.finish();
  const double total_wall = elapsed();
  if (failure) std::rethrow_exception(failure);

  // --- summaries ---
  std::vector<PairSummary> pairs(pair_count);
  for (std::size_t e = 0; e < environments.size(); ++e) {
    for (std::size_t a = 0; a < agents.size(); ++a) {
      PairSummary& pair = pairs[e * agents.size() + a];
      pair.environment = environments[e];
      pair.agent = agents[a];
      pair.horizon = demos[e].horizon();
      pair.not_applicable = not_applicable[e * agents.size() + a];
    }
  }
  std::vector<std::vector<const RunRecord*>> runs_of(pair_count);
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (records[i].ran) runs_of[jobs[i].environment * agents.size() + jobs[i].agent].push_back(&records[i]);
  }
  for (std::size_t p = 0; p < pair_count; ++p) {
    PairSummary& pair = pairs[p];
    const auto& runs = runs_of[p];
    if (pair.not_applicable || runs.empty()) continue;
    pair.runs = runs.size();
    double sum = 0, steps = 0, wall = 0;
    for (const RunRecord* run : runs) {
      pair.learned += run->outcome == plots::Outcome::learned;
      pair.censored |= run->outcome == plots::Outcome::budget_exhausted;
      pair.episodes_max = std::max(pair.episodes_max, run->episodes);
      sum += static_cast<double>(run->episodes);
      steps += static_cast<double>(run->steps);
      wall += run->wall_seconds;
    }
    const double n = static_cast<double>(runs.size());
    pair.episodes_mean = sum / n;
    pair.steps_mean = steps / n;
    pair.wall_mean = wall / n;
    double squares = 0;
    for (const RunRecord* run : runs) squares += std::pow(static_cast<double>(run->episodes) - pair.episodes_mean, 2);
    pair.episodes_sd = runs.size() > 1 ? std::sqrt(squares / (n - 1)) : 0.0;  // sample standard deviation
    if (plotter) {
      for (std::size_t g = 0; g < grid.size(); ++g) {
        std::vector<double> values;
        for (const RunRecord* run : runs) values.push_back(run->curve[g]);
        double total = 0;
        for (double v : values) total += v;
        pair.curve_mean.push_back(total / n);
        pair.curve_lower.push_back(quantile(values, 0.25));
        pair.curve_upper.push_back(quantile(values, 0.75));
      }
    }
  }

  print_table(pairs);
  std::cout << "total wall time " << format_fixed(total_wall, 1) << " s (" << threads
            << (threads == 1 ? " thread" : " threads") << ")\n";

  // --- files ---
  auto open_output = [](const std::string& path) {
    std::ofstream out(path, std::ios::binary);
    if (!out) throw plots::InputError(path + ": cannot open file for writing");
    return out;
  };
  if (!options.csv_file.empty()) {
    std::ofstream out = open_output(options.csv_file);
    // Everything but the last column depends only on the seed.
    out << "environment,agent,seed,outcome,episodes,steps,backtracks,plan_length,horizon,wall_seconds\n";
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      const RunRecord& run = records[i];
      if (!run.ran) continue;
      out << environments[jobs[i].environment] << "," << agents[jobs[i].agent] << "," << jobs[i].seed << ","
          << outcome_id(run.outcome) << "," << run.episodes << "," << run.steps << "," << run.backtracks << ","
          << run.plan_length << "," << demos[jobs[i].environment].horizon() << "," << format_fixed(run.wall_seconds, 6)
          << "\n";
    }
    if (!out) throw plots::InputError(options.csv_file + ": writing failed");
  }

  if (!options.json_file.empty()) {
    nlohmann::json document;
    std::string command;
    for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(argv[i]);
    document["tool"] = "plots-bench";
    document["command"] = command;
    document["configuration"] = {{"environments", environments}, {"agents", agents},
                                 {"seeds", options.seeds},       {"first_seed", options.first_seed},
                                 {"max_episodes", options.max_episodes}, {"jobs", threads},
                                 {"hypotheses", options.hypotheses}};
    document["machine"] = {{"hardware_threads", std::thread::hardware_concurrency()}, {"cpu", cpu_model()}};
    document["total_wall_seconds"] = total_wall;
    document["summary"] = nlohmann::json::array();
    for (const PairSummary& pair : pairs) {
      nlohmann::json entry = {{"environment", pair.environment}, {"agent", pair.agent}, {"horizon", pair.horizon}};
      const auto figure = paper_figure(pair.environment, pair.agent);
      entry["paper_episodes"] = figure ? nlohmann::json(figure->episodes) : nlohmann::json(nullptr);
      entry["paper_lower_bound"] = figure ? figure->at_least : false;
      if (pair.not_applicable) {
        entry["not_applicable"] = *pair.not_applicable;
      } else {
        entry.update({{"runs", pair.runs},
                      {"learned", pair.learned},
                      {"success_rate", pair.runs ? static_cast<double>(pair.learned) / static_cast<double>(pair.runs) : 0.0},
                      {"episodes_mean", pair.episodes_mean},
                      {"episodes_sd", pair.episodes_sd},
                      {"episodes_lower_bound", pair.censored},
                      {"steps_mean", pair.steps_mean},
                      {"wall_seconds_mean", pair.wall_mean}});
      }
      document["summary"].push_back(entry);
    }
    document["runs"] = nlohmann::json::array();
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      const RunRecord& run = records[i];
      if (!run.ran) continue;
      document["runs"].push_back({{"environment", environments[jobs[i].environment]},
                                  {"agent", agents[jobs[i].agent]},
                                  {"seed", jobs[i].seed},
                                  {"outcome", outcome_id(run.outcome)},
                                  {"episodes", run.episodes},
                                  {"steps", run.steps},
                                  {"backtracks", run.backtracks},
                                  {"plan_length", run.plan_length},
                                  {"wall_seconds", run.wall_seconds}});
    }
    std::ofstream out = open_output(options.json_file);
    out << document.dump(2) << "\n";
    if (!out) throw plots::InputError(options.json_file + ": writing failed");
  }

  if (plotter) {
    nlohmann::json curves;
    curves["episodes"] = grid;
    curves["band"] = "25th to 75th percentile over seeds";
    curves["seeds"] = options.seeds;
    curves["max_episodes"] = options.max_episodes;
    curves["environments"] = nlohmann::json::array();
    for (std::size_t e = 0; e < environments.size(); ++e) {
      nlohmann::json panel = {{"name", environments[e]}, {"horizon", demos[e].horizon()}};
      std::uint64_t episodes_max = 1;
      panel["agents"] = nlohmann::json::array();
      for (std::size_t a = 0; a < agents.size(); ++a) {
        const PairSummary& pair = pairs[e * agents.size() + a];
        if (pair.not_applicable || pair.runs == 0) continue;
        episodes_max = std::max(episodes_max, pair.episodes_max);
        panel["agents"].push_back({{"name", pair.agent},
                                   {"runs", pair.runs},
                                   {"learned", pair.learned},
                                   {"mean", pair.curve_mean},
                                   {"lower", pair.curve_lower},
                                   {"upper", pair.curve_upper}});
      }
      panel["max_episodes_observed"] = episodes_max;
      curves["environments"].push_back(panel);
    }
    {
      std::ofstream out = open_output(options.curves_file);
      out << curves.dump() << "\n";
      if (!out) throw plots::InputError(options.curves_file + ": writing failed");
    }
    const int status = run_program({plotter->python, plotter->script, options.curves_file, options.plot_file}, false);
    if (status != 0) {
      throw plots::Error("the plot script failed (exit status " + std::to_string(status) + "): " + plotter->python +
                         " " + plotter->script + " " + options.curves_file + " " + options.plot_file);
    }
    std::cout << "learning curves: " << options.plot_file << " (data: " << options.curves_file << ")\n";
  }
  return plots::cli::kLearned;
}

}  // namespace

int main(int argc, char** argv) {
  return plots::cli::run_guarded("plots-bench", [&] { return run(argc, argv); });
}

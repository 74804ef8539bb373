// plots-bench: the paper's Table 1 in one command. The command line and the
// printing; the engine (jobs, thread pool, summaries, CSV and JSON) is the
// library's (plots/benchmark.h), so its results are the same from any
// caller.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <optional>
#include <thread>

#include <CLI/CLI.hpp>

#include "cli_common.h"
#include "plot_scripts.h"
#include "plots/benchmark.h"
#include "plots/continuous/demonstration.h"
#include "plots/data_files.h"
#include "plots/learn.h"
#include "plots/parameters.h"

namespace plots::cli {

namespace {

constexpr const char* kDescription =
    "Reproduce the paper's Table 1: learn every chosen environment's demonstration with every chosen agent\n"
    "for many seeds, in parallel, and compare episodes to learn with the paper's figures.\n\n"
    "Defaults: every environment with a row in the paper's Table 1 ('--envs all' adds the rest, the synthetic\n"
    "chains and plugins' environments included), every registered agent, 100 seeds (1..100), the paper's budget\n"
    "of 30000 episodes per run, one thread per core. Environments and agents are specs, NAME or\n"
    "NAME(key=value,...), separated by commas (plots-run --list shows the parameters).\n\n"
    "Examples:\n"
    "  plots-bench --jobs 2\n"
    "  plots-bench --envs island,gem --agents sketch,bps,rmax --seeds 20 --csv runs.csv\n"
    "  plots-bench --envs 'chain(horizon=200,actions=3)' --agents bps,'sketch(hypotheses=4)' --seeds 5\n"
    "  plots-bench --plugin ./libtea.so --envs tea --agents bps,sketch --seeds 10\n"
    "  plots-bench --envs chain --agents bps,rmax --seeds 3 --json runs.json --plot curves.png\n"
    "  plots-bench --envs arm --agents cobyla,cobyla-sketch --seeds 20\n\n"
    "A continuous environment (arm) is benchmarked as any other, with continuous agents (cobyla,\n"
    "cobyla-sketch); an agent of another kind than the environment is 'not applicable'. A continuous run\n"
    "has no plan-search backtracks: its backtracks column is the back-ups its agent reports (COBYLA's: a\n"
    "step whose search failed, undone). --tolerance overrides a continuous demo's tolerance; continuous\n"
    "runs in the JSON and JSON Lines carry episodes_per_step, the episodes each step's search took.\n\n"
    "Isolation: each run of a plugin's environment runs in a child process (--isolate auto, the default;\n"
    "'on' isolates every environment, 'off' none), so a simulator that crashes, aborts or throws something\n"
    "that is not a std::exception ends only its run; a single call into the environment running longer than\n"
    "--step-timeout seconds (default 10; 0: no limit) is a hang, and the run is killed. Such a run, and one\n"
    "whose environment breaks its contract (e.g. is not deterministic), is a row of its own with outcome\n"
    "'error' and what happened, where (episode, step, actions) in the CSV's and JSON's 'error'; the other\n"
    "runs go on.\n\n"
    "Every run's result depends only on its seed; every CSV column but the last (wall_seconds) is the\n"
    "same for any --jobs. A progress bar is drawn on stderr when stderr is a terminal; Ctrl-C (or SIGTERM,\n"
    "SIGHUP) stops the benchmark and writes the runs already finished (the JSON marks them incomplete); a\n"
    "second one ends it at once, writing the runs finished so far without waiting for those in progress.\n"
    "--plot writes the curve data as JSON and runs plot_curves.py on it (from $PLOTS_SCRIPTS_DIR, else the\n"
    "installed share/plots/scripts/, else the source tree's scripts/) with Python 3 and matplotlib:\n"
    "$PLOTS_PYTHON if set, else /usr/bin/python3, else python3.\n\n"
    "Exit codes: 0 the benchmark ran (whether or not every run learned); 1 interrupted (finished runs are\n"
    "            written) or out of memory (--max-memory); 2 usage or input error (an empty value, two\n"
    "            outputs naming one file, more runs than the memory can hold), or an output that cannot be\n"
    "            written, standard output included; 3 an environment broke its contract, the plot script\n"
    "            failed, or an internal error.";

struct Options {
  std::string environments;
  std::string agents;
  std::uint64_t seeds = 100;
  std::uint64_t first_seed = 1;
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  std::uint64_t max_episodes = kPaperBudget;
  std::optional<double> tolerance;  // continuous environments' demos
  std::string csv_file;
  std::string json_file;
  std::string jsonl_file;
  std::string plot_file;
  std::string curves_file;
  std::vector<std::string> plugins;
  IsolationChoice isolation;
};

std::vector<std::string> choose_environments(const Registry& registry, const std::string& flag_value,
                                             std::optional<double> tolerance) {
  if (flag_value == "all") return all_environments(registry);
  if (!flag_value.empty()) {
    std::vector<std::string> specs = split_specs(flag_value, "--envs");
    // Throws, naming what is wrong, before the benchmark starts.
    for (const std::string& spec : specs) kind_of_environment(registry, spec).prepare(registry, spec, "", tolerance);
    return specs;
  }
  std::vector<std::string> names = paper_environments(registry);
  if (names.empty()) {
    for (const std::string& name : registry.environment_names()) {
      if (!registry.environment(name).is_fixture) names.push_back(name);
    }
    if (names.empty()) names = registry.environment_names();
    std::cerr << "plots-bench: note: no environment has a Table 1 row; benchmarking " << join(names) << "\n";
  }
  return names;
}

std::vector<std::string> choose_agents(const Registry& registry, const std::string& flag_value) {
  if (flag_value.empty()) return benchmark_agents(registry);
  std::vector<std::string> specs = split_specs(flag_value, "--agents");
  for (const std::string& spec : specs) agent_profile(registry, spec);  // of any kind
  return specs;
}

std::string format_seconds(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", seconds);
  return text;
}

std::string progress_bar(std::size_t done, std::size_t total, double elapsed) {
  const std::size_t width = 30;
  const std::size_t filled = total == 0 ? width : width * done / total;
  return "[" + std::string(filled, '#') + std::string(width - filled, '.') + "] " + std::to_string(done) + "/" +
         std::to_string(total) + " runs, " + format_seconds(elapsed) + " s";
}

// Refuses a benchmark whose records alone (a job and a record a run, the
// least it keeps) would not fit in the memory the process can hold, before
// allocating them: --seeds 18446744073709551615 is a usage error, not a
// slow march to the memory limit.
void check_jobs_fit_in_memory(const std::vector<std::string>& environments, const std::vector<std::string>& agents,
                              std::uint64_t seeds) {
  const long double runs = static_cast<long double>(environments.size()) * agents.size() * seeds;
  char text[160];
  std::snprintf(text, sizeof text, "--seeds: %zu environments x %zu agents x %llu seeds = %.4Lg runs; keeping their records",
                environments.size(), agents.size(), static_cast<unsigned long long>(seeds), runs);
  check_fits_in_memory(runs * (sizeof(BenchmarkJob) + sizeof(RunRecord)), text);
}

// Prints the table and writes every output the options ask for, from
// `records` (the unfinished ones with ran = false); `plotter` draws the
// curves (null: none are drawn, as when a second Ctrl-C ends the run).
void write_outputs(const Options& options, const Registry& registry, BenchmarkSetting& setting,
                   const std::vector<RunRecord>& records, PlotScript* plotter) {
  setting.complete = std::all_of(records.begin(), records.end(),
                                 [](const RunRecord& record) { return record.ran || record.not_applicable; });
  const std::vector<PairSummary> summaries = summarize(records);
  std::cout << benchmark_table(registry, summaries);
  std::cout << headline_lines(registry, summaries);
  std::cout << "total wall time " << format_seconds(setting.total_wall_seconds) << " s (" << setting.threads
            << (setting.threads == 1 ? " thread" : " threads") << ")\n";
  if (!setting.complete) {
    const auto finished = std::count_if(records.begin(), records.end(), [](const RunRecord& r) { return r.ran; });
    std::cout << "interrupted: " << finished << " of " << records.size()
              << " runs finished; the table and files hold those\n";
  }
  std::cout << std::flush;

  if (!options.csv_file.empty()) write_text_file_atomically(options.csv_file, runs_csv(records));
  if (!options.json_file.empty()) write_text_file_atomically(options.json_file, benchmark_json(setting, summaries, records));
  if (!options.jsonl_file.empty()) {
    std::string lines;
    for (const RunRecord& record : records) {
      if (record.ran) lines += run_record_json_line(record, options.max_episodes);
    }
    write_text_file_atomically(options.jsonl_file, lines);
  }
  if (plotter) {
    plotter->draw(curves_json(summaries, curve_grid(options.max_episodes), options.seeds, options.max_episodes),
                  options.curves_file, options.plot_file);
    std::cout << "learning curves: " << options.plot_file << " (data: " << options.curves_file << ")\n";
  }
}

int run(int argc, char** argv) {
  CLI::App app{kDescription, "plots-bench"};
  Options options;
  app.add_option("--envs", options.environments,
                 "comma-separated environment specs, or 'all' (default: every one with a Table 1 row)");
  app.add_option("--agents", options.agents, "comma-separated agent specs (default: every registered agent)");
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
  double tolerance = 0.0;
  app.add_option("--tolerance", tolerance,
                 "continuous environments: l2 distance within which a step matches (default: each demo's)");
  app.add_option("--csv", options.csv_file, "write one row per run to FILE")->type_name("FILE");
  app.add_option("--json", options.json_file, "write the configuration, provenance, the summary and every run to FILE")
      ->type_name("FILE");
  app.add_option("--jsonl", options.jsonl_file, "write every run as one line of JSON (JSON Lines) to FILE")
      ->type_name("FILE");
  app.add_option("--plot", options.plot_file, "draw learning curves to FILE.png (needs matplotlib)")->type_name("FILE");
  app.add_option("--curves", options.curves_file,
                 "where --plot keeps the curve data it plots (default: the plot's name with .curves.json)")
      ->type_name("FILE");
  add_plugin_option(app, options.plugins);
  add_isolation_options(app, options.isolation, "each run");
  std::uint64_t max_memory = 0;
  add_memory_option(app, max_memory);
  if (auto stop = parse_command_line(app, argc, argv)) return *stop;
  apply_memory_limit(max_memory);
  if (app.count("--tolerance")) {
    check_tolerance(tolerance, "--tolerance");
    options.tolerance = tolerance;
  }

  const Registry registry = tool_registry(options.plugins);
  const std::vector<std::string> environments = choose_environments(registry, options.environments, options.tolerance);
  const std::vector<std::string> agents = choose_agents(registry, options.agents);
  check_jobs_fit_in_memory(environments, agents, options.seeds);
  const std::vector<BenchmarkJob> jobs = benchmark_jobs(environments, agents, options.first_seed, options.seeds);

  std::optional<PlotScript> plotter;
  if (!options.plot_file.empty()) {
    const std::string& plot = options.plot_file;
    check_png_output(plot, "--plot");
    if (options.curves_file.empty()) options.curves_file = plot.substr(0, plot.size() - 4) + ".curves.json";
    check_writable(options.curves_file, "--curves");
    plotter.emplace("plot_curves.py");
  } else if (!options.curves_file.empty()) {
    throw InputError("--curves: only used with --plot");
  }
  refuse_colliding_paths({{"--csv", options.csv_file},
                          {"--json", options.json_file},
                          {"--jsonl", options.jsonl_file},
                          {"--plot", options.plot_file},
                          {"--curves", options.curves_file}});
  check_writable(options.csv_file, "--csv");
  check_writable(options.json_file, "--json");
  check_writable(options.jsonl_file, "--jsonl");

  const unsigned threads = static_cast<unsigned>(std::min<std::size_t>(options.jobs, std::max<std::size_t>(1, jobs.size())));
  std::cout << "plots-bench: " << environments.size() << " environments (" << join(environments) << ") x "
            << agents.size() << " agents (" << join(agents) << ") x " << options.seeds << " seeds = " << jobs.size()
            << " runs on " << threads << (threads == 1 ? " thread" : " threads") << ", at most "
            << options.max_episodes << " episodes each\n"
            << std::flush;

  BenchmarkSetting setting;
  setting.environments = environments;
  setting.agents = agents;
  setting.seeds = options.seeds;
  setting.first_seed = options.first_seed;
  setting.max_episodes = options.max_episodes;
  setting.threads = threads;
  for (int i = 0; i < argc; ++i) setting.command += (i ? " " : "") + std::string(argv[i]);

  // The records of the runs finished so far, for a second Ctrl-C, which
  // writes them without waiting for the runs in progress.
  std::mutex finished_guard;
  std::vector<RunRecord> finished(jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) finished[i].job = jobs[i];

  BenchmarkOptions benchmark;
  benchmark.max_episodes = options.max_episodes;
  benchmark.tolerance = options.tolerance;
  benchmark.record_curves = plotter.has_value();
  benchmark.max_memory_bytes = max_memory << 20;
  benchmark.isolated = options.isolation.isolated(registry);
  benchmark.isolation = options.isolation.options();
  benchmark.on_finished = [&](std::size_t index, const RunRecord& record) {
    std::lock_guard<std::mutex> lock(finished_guard);
    finished[index] = record;
  };
  TerminalProgress progress;
  StopToken stop;
  const auto started = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(); };
  std::vector<RunRecord> records;
  {
    StopOnSignal signals(stop, "plots-bench", [&](const std::string&) {
      std::lock_guard<std::mutex> lock(finished_guard);
      setting.total_wall_seconds = elapsed();
      write_outputs(options, registry, setting, finished, nullptr);
    });
    records = run_benchmark(
        registry, jobs, benchmark, threads,
        [&](std::size_t done, std::size_t total) { progress.show(progress_bar(done, total, elapsed())); }, &stop);
  }
  progress.clear();
  setting.total_wall_seconds = elapsed();
  write_outputs(options, registry, setting, records, plotter ? &*plotter : nullptr);
  const auto failed = std::count_if(records.begin(), records.end(), [](const RunRecord& r) { return r.error.has_value(); });
  if (failed > 0) {
    std::cerr << "plots-bench: environment error: " << failed << (failed == 1 ? " run" : " runs")
              << " failed; the other runs are in the table and files\n";
    return kInternalError;
  }
  return setting.complete ? kLearned : kNotLearned;
}

}  // namespace

}  // namespace plots::cli

int main(int argc, char** argv) {
  return plots::cli::run_guarded("plots-bench", [&] { return plots::cli::run(argc, argv); });
}

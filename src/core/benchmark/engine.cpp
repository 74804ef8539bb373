#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "plots/benchmark.h"
#include "plots/episode_runner.h"
#include "plots/isolation.h"
#include "plots/learn.h"

namespace plots {

std::vector<BenchmarkJob> benchmark_jobs(const std::vector<std::string>& environments,
                                         const std::vector<std::string>& agents, std::uint64_t first_seed,
                                         std::uint64_t seeds) {
  if (seeds > 0 && first_seed > std::numeric_limits<std::uint64_t>::max() - (seeds - 1)) {
    throw InputError("seeds " + std::to_string(first_seed) + " onwards would overflow");
  }
  std::vector<BenchmarkJob> jobs;
  for (const std::string& environment : environments) {
    for (const std::string& agent : agents) {
      for (std::uint64_t s = 0; s < seeds; ++s) jobs.push_back(BenchmarkJob{environment, agent, first_seed + s});
    }
  }
  return jobs;
}

namespace {

// An environment spec resolved once by its kind (plots/learn.h): its demo
// read, and B_p where the kind defines it.
struct JobEnvironment {
  std::shared_ptr<const PreparedEnvironment> prepared;
  std::optional<double> information_bound;
};

JobEnvironment prepare_environment(const Registry& registry, const std::string& spec, std::optional<double> tolerance) {
  JobEnvironment environment;
  environment.prepared = kind_of_environment(registry, spec).prepare(registry, spec, "", tolerance);
  const PreparedEnvironment& prepared = *environment.prepared;
  if (prepared.structure.alignment) {
    if (const std::optional<int> actions = prepared.action_count()) {
      environment.information_bound = information_bound(prepared.structure, prepared.horizon, *actions);
    }
  }
  return environment;
}

// The record's provenance: everything known before the run.
RunRecord record_of(const JobEnvironment& environment, const AgentProfile& agent, const BenchmarkJob& job) {
  const PreparedEnvironment& prepared = *environment.prepared;
  RunRecord record;
  record.job = job;
  record.environment = prepared.name;
  record.agent = agent.name;
  record.environment_parameters = prepared.parameters;
  record.agent_parameters = agent.parameters;
  record.horizon = prepared.horizon;
  record.demo_source = prepared.demo_source;
  record.demo_sha256 = prepared.demo_sha256;
  record.information_bound = environment.information_bound;
  if (prepared.table1) {
    auto it = prepared.table1->episodes.find(agent.paper_column);
    if (it != prepared.table1->episodes.end()) record.paper = it->second;
  }
  return record;
}

void take_result(RunRecord& record, const RunReport& result, std::size_t plan_length, const BenchmarkOptions& options) {
  record.ran = true;
  record.outcome = result.outcome;
  record.episodes = result.episodes;
  record.steps = result.steps;
  record.simulator_steps = result.simulator_steps;
  record.backtracks = result.backtracks;
  record.plan_length = plan_length;
  record.wall_seconds = result.wall_seconds;
  if (options.record_curves) {
    record.curve = sample_curve(result.matched_per_episode, result.horizon, curve_grid(options.max_episodes));
  }
}

// The run itself, in this process, through the environment's kind; `watch`
// (may be null) is told where it is. A stop requested on `stop` (may be
// null) ends it between two steps; a run so ended is not finished, so it is
// left out like one never started rather than counted as not learned.
void run_here(RunRecord& record, const JobEnvironment& environment, const BenchmarkJob& job,
              const BenchmarkOptions& options, EnvironmentWatch* watch, const StopToken* stop) {
  RunnerOptions runner_options;
  runner_options.stop = stop;
  runner_options.seed = job.seed;
  runner_options.max_episodes = options.max_episodes;
  runner_options.max_memory_bytes = options.max_memory_bytes;
  runner_options.record_curve = options.record_curves;
  try {
    const std::unique_ptr<LearnedRun> run = environment.prepared->learn(job.agent, {}, runner_options, watch);
    if (run->report().outcome == Outcome::stopped) return;
    take_result(record, run->report(), run->plan_length(), options);
    record.episodes_per_step = run->episodes_per_step();
  } catch (const EnvironmentFailure& failure) {
    take_result(record, failure.partial(), failure.partial().plan.size(), options);
    record.error = failure.what();
  } catch (const EnvironmentContractError& error) {
    record.ran = true;
    record.error = error.what();
  }
}

// What crosses from an isolated run's child to the parent: the fields a
// run fills (the provenance the parent knows already).
std::string run_fields_json(const RunRecord& record) {
  nlohmann::json fields = {{"ran", record.ran},
                           {"outcome", static_cast<int>(record.outcome)},
                           {"episodes", record.episodes},
                           {"steps", record.steps},
                           {"simulator_steps", record.simulator_steps},
                           {"backtracks", record.backtracks},
                           {"plan_length", record.plan_length},
                           {"wall_seconds", record.wall_seconds},
                           {"curve", record.curve},
                           {"episodes_per_step", record.episodes_per_step}};
  if (record.error) fields["error"] = *record.error;
  return fields.dump();
}

void read_run_fields(RunRecord& record, const std::string& text) {
  const nlohmann::json fields = nlohmann::json::parse(text);
  record.ran = fields.at("ran").get<bool>();
  record.outcome = static_cast<Outcome>(fields.at("outcome").get<int>());
  record.episodes = fields.at("episodes").get<std::uint64_t>();
  record.steps = fields.at("steps").get<std::uint64_t>();
  record.simulator_steps = fields.at("simulator_steps").get<std::uint64_t>();
  record.backtracks = fields.at("backtracks").get<long long>();
  record.plan_length = fields.at("plan_length").get<std::size_t>();
  record.wall_seconds = fields.at("wall_seconds").get<double>();
  record.curve = fields.at("curve").get<std::vector<float>>();
  record.episodes_per_step = fields.at("episodes_per_step").get<std::vector<std::uint64_t>>();
  if (fields.contains("error")) record.error = fields.at("error").get<std::string>();
}

RunRecord run_prepared(const JobEnvironment& environment, const AgentProfile& agent, const BenchmarkJob& job,
                       const BenchmarkOptions& options, const StopToken* stop) {
  RunRecord record = record_of(environment, agent, job);
  const PreparedEnvironment& prepared = *environment.prepared;
  if (agent.kind != prepared.kind) {
    record.not_applicable = "agent '" + agent.name + "' is a " + agent.kind + " agent; '" + prepared.name + "' is a " +
                            prepared.kind + " environment";
    return record;
  }
  if (auto unmet = agent.needs.unmet(prepared.structure, prepared.demo_source)) {
    record.not_applicable = "agent '" + agent.name + "' cannot learn this demo: " + *unmet;
    return record;
  }
  if (!options.isolates(prepared.name)) {
    run_here(record, environment, job, options, nullptr, stop);
    return record;
  }
  const auto started = std::chrono::steady_clock::now();
  const IsolatedResult isolated = run_isolated(
      [&](IsolationContext& context) {
        RunRecord child = record;
        run_here(child, environment, job, options, &context.watch(), &context.stop());
        return run_fields_json(child);
      },
      options.isolation, stop);
  if (isolated.completed) {
    read_run_fields(record, isolated.answer);  // not `ran` if the stop ended it
  } else if (stop && stop->stop_requested()) {
    return record;  // ended with the benchmark: not finished, not counted
  } else {
    record.ran = true;
    record.outcome = Outcome::budget_exhausted;
    record.error = "the run's process " + isolated.failure;
    record.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  }
  return record;
}

}  // namespace

RunRecord job_record(const Registry& registry, const BenchmarkJob& job) {
  return record_of(prepare_environment(registry, job.environment, std::nullopt), agent_profile(registry, job.agent), job);
}

RunRecord run_benchmark_job(const Registry& registry, const BenchmarkJob& job, const BenchmarkOptions& options) {
  const JobEnvironment environment = prepare_environment(registry, job.environment, options.tolerance);
  return run_prepared(environment, agent_profile(registry, job.agent), job, options, nullptr);
}

std::vector<RunRecord> run_benchmark(const Registry& registry, const std::vector<BenchmarkJob>& jobs,
                                     const BenchmarkOptions& options, unsigned threads,
                                     const BenchmarkProgress& progress, const StopToken* stop) {
  // Every spec is resolved and every demo loaded before the first run, so a
  // bad spec or demo is reported before any time is spent.
  std::map<std::string, JobEnvironment> environments;
  std::map<std::string, AgentProfile> agents;
  for (const BenchmarkJob& job : jobs) {
    if (!environments.count(job.environment)) {
      environments.emplace(job.environment, prepare_environment(registry, job.environment, options.tolerance));
    }
    if (!agents.count(job.agent)) agents.emplace(job.agent, agent_profile(registry, job.agent));
  }

  std::vector<RunRecord> records(jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) records[i].job = jobs[i];
  std::mutex failure_guard;
  std::exception_ptr failure;
  std::atomic<std::size_t> next_job{0};
  std::atomic<std::size_t> finished{0};
  std::atomic<bool> failed{false};
  auto stopping = [&] { return failed.load() || (stop && stop->stop_requested()); };

  auto worker = [&] {
    for (;;) {
      const std::size_t index = next_job.fetch_add(1);
      if (index >= jobs.size() || stopping()) return;
      const BenchmarkJob& job = jobs[index];
      try {
        records[index] = run_prepared(environments.at(job.environment), agents.at(job.agent), job, options, stop);
        if (options.on_finished) options.on_finished(index, records[index]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_guard);
        if (!failure) failure = std::current_exception();
        failed = true;
      }
      ++finished;
    }
  };

  const unsigned pool_size = static_cast<unsigned>(std::min<std::size_t>(std::max(1u, threads), std::max<std::size_t>(1, jobs.size())));
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < pool_size; ++t) pool.emplace_back(worker);
  while (finished.load() < jobs.size() && !stopping()) {
    if (progress) progress(finished.load(), jobs.size());
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  for (std::thread& thread : pool) thread.join();
  if (progress) progress(finished.load(), jobs.size());
  if (failure) std::rethrow_exception(failure);
  return records;
}

namespace {

double quantile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(values.size() - 1, below + 1);
  return values[below] + (values[above] - values[below]) * (position - static_cast<double>(below));
}

}  // namespace

std::vector<PairSummary> summarize(const std::vector<RunRecord>& records) {
  std::vector<PairSummary> pairs;
  std::vector<std::vector<const RunRecord*>> runs_of;
  std::map<std::pair<std::string, std::string>, std::size_t> index_of;
  for (const RunRecord& record : records) {
    const auto key = std::make_pair(record.job.environment, record.job.agent);
    auto [it, fresh] = index_of.emplace(key, pairs.size());
    if (fresh) {
      PairSummary pair;
      pair.environment = record.job.environment;
      pair.agent = record.job.agent;
      pairs.push_back(pair);
      runs_of.emplace_back();
    }
    PairSummary& pair = pairs[it->second];
    if (!record.environment.empty()) {
      pair.horizon = record.horizon;
      pair.paper = record.paper;
      pair.information_bound = record.information_bound;
    }
    if (record.not_applicable && !pair.not_applicable) pair.not_applicable = record.not_applicable;
    if (record.ran && record.error) {
      ++pair.failed;
      if (!pair.first_error) pair.first_error = "seed " + std::to_string(record.job.seed) + ": " + *record.error;
    } else if (record.ran) {
      runs_of[it->second].push_back(&record);
    }
  }

  for (std::size_t p = 0; p < pairs.size(); ++p) {
    PairSummary& pair = pairs[p];
    const auto& runs = runs_of[p];
    if (pair.not_applicable || runs.empty()) continue;
    pair.runs = runs.size();
    double sum = 0, steps = 0, wall = 0;
    for (const RunRecord* run : runs) {
      pair.learned += run->outcome == Outcome::learned;
      pair.censored |= run->outcome == Outcome::budget_exhausted;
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
    const std::size_t points = runs.front()->curve.size();
    for (std::size_t g = 0; g < points; ++g) {
      std::vector<double> values;
      for (const RunRecord* run : runs) values.push_back(g < run->curve.size() ? run->curve[g] : 0.0);
      double total = 0;
      for (double v : values) total += v;
      pair.curve_mean.push_back(total / n);
      pair.curve_lower.push_back(quantile(values, 0.25));
      pair.curve_upper.push_back(quantile(values, 0.75));
    }
  }
  return pairs;
}

std::vector<std::uint64_t> curve_grid(std::uint64_t budget) {
  std::vector<std::uint64_t> grid;
  const int points = 200;
  const double top = std::log(static_cast<double>(std::max<std::uint64_t>(1, budget)));
  for (int i = 0; i <= points; ++i) {
    const auto episodes = static_cast<std::uint64_t>(std::llround(std::exp(top * i / points)));
    if (grid.empty() || episodes > grid.back()) grid.push_back(std::max<std::uint64_t>(1, episodes));
  }
  if (grid.back() != budget) grid.push_back(budget);
  return grid;
}

std::vector<float> sample_curve(const std::vector<std::uint32_t>& matched_per_episode, std::size_t horizon,
                                const std::vector<std::uint64_t>& grid) {
  std::vector<float> samples;
  samples.reserve(grid.size());
  const double length = static_cast<double>(std::max<std::size_t>(1, horizon));
  std::uint32_t best = 0;
  std::size_t seen = 0;
  for (std::uint64_t episodes : grid) {
    while (seen < matched_per_episode.size() && seen < episodes) {
      best = std::max(best, matched_per_episode[seen]);
      ++seen;
    }
    samples.push_back(static_cast<float>(best / length));
  }
  return samples;
}

std::vector<std::string> paper_environments(const Registry& registry) {
  std::vector<std::pair<int, std::string>> rows;
  for (const std::string& name : registry.environment_names()) {
    if (const auto& row = registry.environment(name).table1) rows.emplace_back(row->row, name);
  }
  std::sort(rows.begin(), rows.end());
  std::vector<std::string> names;
  for (const auto& [row, name] : rows) names.push_back(name);
  return names;
}

std::vector<std::string> all_environments(const Registry& registry) {
  std::vector<std::string> names = paper_environments(registry);
  for (const std::string& name : registry.environment_names()) {
    if (!registry.environment(name).table1) names.push_back(name);
  }
  return names;
}

std::vector<std::string> benchmark_agents(const Registry& registry) {
  std::vector<std::string> names;
  for (const std::string& name : registry.agent_names()) {
    if (registry.agent(name).benchmarked_by_default) names.push_back(name);
  }
  auto column = [&](const std::string& name) {
    return registry.agent(name).table1_column.value_or(std::numeric_limits<int>::max());
  };
  std::stable_sort(names.begin(), names.end(),
                   [&](const std::string& a, const std::string& b) { return column(a) < column(b); });
  return names;
}

std::vector<std::string> split_specs(const std::string& text, const std::string& flag) {
  std::vector<std::string> specs;
  std::string current;
  int depth = 0;
  auto finish = [&] {
    if (current.empty()) throw InputError(flag + ": empty name in '" + text + "'");
    if (std::find(specs.begin(), specs.end(), current) != specs.end()) {
      throw InputError(flag + ": '" + current + "' is listed twice");
    }
    specs.push_back(current);
    current.clear();
  };
  for (char c : text) {
    if (c == ',' && depth == 0) {
      finish();
      continue;
    }
    depth += c == '(' ? 1 : c == ')' ? -1 : 0;
    current += c;
  }
  finish();
  return specs;
}

}  // namespace plots

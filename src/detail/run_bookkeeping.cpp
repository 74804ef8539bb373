#include "detail/run_bookkeeping.h"

#include <unistd.h>

#include <cstdio>

#include "plots/version.h"

namespace plots {

namespace detail {

RunBookkeeping::RunBookkeeping(RunReport& report, const RunnerOptions& options, std::string environment,
                               std::string agent, std::size_t horizon, std::string demo_source,
                               std::string demo_sha256)
    : report_(report),
      options_(options),
      started_(std::chrono::steady_clock::now()),
      last_progress_(started_),
      last_memory_check_(started_) {
  report_.environment = std::move(environment);
  report_.agent = std::move(agent);
  report_.seed = options.seed;
  report_.max_episodes = options.max_episodes;
  report_.horizon = horizon;
  report_.demo_source = std::move(demo_source);
  report_.demo_sha256 = std::move(demo_sha256);
}

std::uint64_t resident_memory_bytes() {
  std::FILE* statm = std::fopen("/proc/self/statm", "r");
  if (!statm) return 0;
  unsigned long long total_pages = 0;
  unsigned long long resident_pages = 0;
  const int read = std::fscanf(statm, "%llu %llu", &total_pages, &resident_pages);
  std::fclose(statm);
  if (read != 2) return 0;
  return resident_pages * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

bool RunBookkeeping::memory_check_due() {
  episodes_at_clock_read_ = report_.episodes;
  steps_at_clock_read_ = report_.steps;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_memory_check_ < std::chrono::milliseconds(50)) return false;
  last_memory_check_ = now;
  return resident_memory_bytes() > options_.max_memory_bytes;
}

double RunBookkeeping::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

void RunBookkeeping::report_progress(std::size_t longest) {
  LearnProgress progress;
  progress.episodes = report_.episodes;
  progress.steps = report_.steps;
  progress.longest_matched = longest;
  progress.horizon = report_.horizon;
  progress.wall_seconds = elapsed();
  options_.on_progress(progress);
}

void RunBookkeeping::record_episode(std::size_t matched, std::size_t longest) {
  if (options_.record_curve) report_.matched_per_episode.push_back(static_cast<std::uint32_t>(matched));
  if (!options_.on_progress) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_progress_ < options_.progress_interval) return;
  last_progress_ = now;
  report_progress(longest);
}

void RunBookkeeping::finish(AgentStats agent_stats, std::size_t longest) {
  report_.agent_stats = std::move(agent_stats);
  if (auto it = report_.agent_stats.find("backtracks"); it != report_.agent_stats.end()) report_.backtracks = it->second;
  report_.wall_seconds = elapsed();
  if (options_.on_progress) report_progress(longest);
}

nlohmann::json parameters_json(const Parameters& parameters) {
  nlohmann::json object = nlohmann::json::object();
  for (const auto& [name, value] : parameters.values()) {
    std::visit([&object, &name = name](const auto& typed) { object[name] = typed; }, value);
  }
  return object;
}

nlohmann::json run_report_json(const RunReport& report, const JsonOptions& options) {
  nlohmann::json document;
  document["environment"] = report.environment;
  document["environment_spec"] = report.environment_parameters.spec(report.environment);
  document["environment_parameters"] = parameters_json(report.environment_parameters);
  document["agent"] = report.agent;
  document["agent_parameters"] = parameters_json(report.agent_parameters);
  document["seed"] = report.seed;
  document["max_episodes"] = report.max_episodes;
  document["outcome"] = describe(report.outcome);
  document["outcome_id"] = outcome_id(report.outcome);
  document["learned"] = report.learned();
  document["horizon"] = report.horizon;
  document["episodes"] = report.episodes;
  document["steps"] = report.steps;
  document["simulator_steps"] = report.simulator_steps;
  document["backtracks"] = report.backtracks;
  document["agent_stats"] = report.agent_stats;
  document["wall_seconds"] = report.wall_seconds;
  document["demo"] = {{"source", report.demo_source}, {"sha256", report.demo_sha256}};
  document["plots_version"] = version();
  document["git_commit"] = git_commit();
  if (options.with_curve) document["matched_per_episode"] = report.matched_per_episode;
  return document;
}

std::string dump(const nlohmann::json& document, const JsonOptions& options) {
  return options.one_line ? document.dump() : document.dump(2);
}

}  // namespace detail
}  // namespace plots

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <thread>

#include <nlohmann/json.hpp>

#include "detail/run_bookkeeping.h"
#include "plots/benchmark.h"
#include "plots/learn.h"
#include "plots/registry.h"
#include "plots/version.h"

namespace plots {

namespace {

std::string format_fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

std::string paper_label(const std::optional<PaperFigure>& figure) {
  if (!figure) return "-";
  return format_fixed(figure->episodes, 0) + (figure->at_least ? "+" : "");
}

std::string episodes_label(const PairSummary& pair) {
  return format_fixed(pair.episodes_mean, 1) + (pair.censored ? "+" : "") + " ± " + format_fixed(pair.episodes_sd, 1);
}

// Display width in code points, so "±" is one column.
std::size_t display_width(const std::string& text) {
  std::size_t count = 0;
  for (unsigned char c : text) count += (c & 0xC0) != 0x80;
  return count;
}

// A CSV field, quoted when it holds a comma or a quote (a spec may).
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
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

nlohmann::json figure_json(const std::optional<PaperFigure>& figure) {
  return figure ? nlohmann::json(figure->episodes) : nlohmann::json(nullptr);
}

nlohmann::json run_json(const RunRecord& run) {
  nlohmann::json document = {{"environment", run.job.environment},
          {"agent", run.job.agent},
          {"seed", run.job.seed},
          {"outcome", outcome_id(run.outcome)},
          {"episodes", run.episodes},
          {"steps", run.steps},
          {"simulator_steps", run.simulator_steps},
          {"backtracks", run.backtracks},
          {"plan_length", run.plan_length},
          {"horizon", run.horizon},
          {"wall_seconds", run.wall_seconds}};
  // Only for a kind that counts them (the continuous runner), so a discrete
  // benchmark's JSON is what it was.
  if (!run.episodes_per_step.empty()) document["episodes_per_step"] = run.episodes_per_step;
  if (run.error) {  // only then, so the JSON of a benchmark without failures is what it was
    document["outcome"] = "error";
    document["error"] = *run.error;
  }
  return document;
}

}  // namespace

namespace {

DemonstrationUse reads_of(const Registry& registry, const PairSummary& pair) {
  return agent_profile(registry, pair.agent).reads;
}

// "observations only", "observations + sketch", ...: a level in a sentence.
std::string level_phrase(DemonstrationUse reads) {
  return reads == DemonstrationUse::observations ? "observations only" : "observations " + demonstration_use_label(reads);
}

// The environments in the order the summaries first name them.
std::vector<std::string> environment_order(const std::vector<PairSummary>& summaries) {
  std::vector<std::string> order;
  for (const PairSummary& pair : summaries) {
    if (std::find(order.begin(), order.end(), pair.environment) == order.end()) order.push_back(pair.environment);
  }
  return order;
}

std::string mean_label(const PairSummary& pair) {
  return format_fixed(pair.episodes_mean, 1) + (pair.censored ? "+" : "");
}

}  // namespace

std::string benchmark_table(const Registry& registry, const std::vector<PairSummary>& summaries) {
  const std::vector<std::string> header = {"environment", "agent", "reads", "H", "learned", "episodes (mean ± sd)",
                                           "paper", "episodes / B_p", "steps (mean)", "wall s (mean)"};
  // Each environment's pairs grouped by what the agents read, in the
  // summaries' order within a group.
  std::vector<const PairSummary*> ordered;
  for (const std::string& environment : environment_order(summaries)) {
    std::vector<const PairSummary*> group;
    for (const PairSummary& pair : summaries) {
      if (pair.environment == environment) group.push_back(&pair);
    }
    std::stable_sort(group.begin(), group.end(), [&](const PairSummary* a, const PairSummary* b) {
      return reads_of(registry, *a) < reads_of(registry, *b);
    });
    ordered.insert(ordered.end(), group.begin(), group.end());
  }
  std::vector<std::vector<std::string>> rows;
  for (const PairSummary* summary : ordered) {
    const PairSummary& pair = *summary;
    const std::string reads = demonstration_use_label(reads_of(registry, pair));
    if (pair.not_applicable) {
      rows.push_back({pair.environment, pair.agent, reads, std::to_string(pair.horizon), "n/a", "n/a (see below)",
                      paper_label(pair.paper), "", "", ""});
      continue;
    }
    const std::string over_bound =
        pair.information_bound ? format_fixed(pair.episodes_mean / *pair.information_bound, 3) + (pair.censored ? "+" : "")
                               : "-";
    rows.push_back({pair.environment, pair.agent, reads, std::to_string(pair.horizon),
                    std::to_string(pair.learned) + "/" + std::to_string(pair.runs), episodes_label(pair),
                    paper_label(pair.paper), over_bound, format_fixed(pair.steps_mean, 0),
                    format_fixed(pair.wall_mean, 4)});
  }
  std::vector<std::size_t> widths(header.size());
  for (std::size_t c = 0; c < header.size(); ++c) {
    widths[c] = display_width(header[c]);
    for (const auto& row : rows) widths[c] = std::max(widths[c], display_width(row[c]));
  }
  std::string table;
  auto add_row = [&](const std::vector<std::string>& cells) {
    std::string line;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const bool numeric = c == 3 || c >= 6;
      const std::size_t width = display_width(cells[c]);
      const std::string pad(widths[c] > width ? widths[c] - width : 0, ' ');
      line += numeric ? pad + cells[c] : cells[c] + pad;
      if (c + 1 < cells.size()) line += "  ";
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    table += line + "\n";
  };
  add_row(header);
  for (const auto& row : rows) add_row(row);
  if (std::any_of(summaries.begin(), summaries.end(), [](const PairSummary& p) { return p.censored; })) {
    table += "+ some runs were not learned within the budget; they count as the budget, so the mean is a lower bound "
             "(as the paper's \"30000+\")\n";
  }
  if (std::any_of(summaries.begin(), summaries.end(), [](const PairSummary& p) { return p.information_bound.has_value(); })) {
    table += "B_p = 1 + U_p (k - 1) / 2, U_p the steps in the first instance of each subtask under the demo's "
             "alignment: no agent beats it in expectation when first instances are drawn at random (a real one's "
             "own repeats let agents go below)\n";
  }
  for (const PairSummary* pair : ordered) {
    if (pair->not_applicable) table += "n/a: " + pair->agent + " on " + pair->environment + ": " + *pair->not_applicable + "\n";
  }
  for (const PairSummary& pair : summaries) {
    if (pair.failed == 0) continue;
    table += "error: " + std::to_string(pair.failed) + (pair.failed == 1 ? " run" : " runs") + " of " + pair.agent +
             " on " + pair.environment + " failed (left out of the means; the CSV and JSON say why), the first " +
             *pair.first_error + "\n";
  }
  return table;
}

std::string headline_lines(const Registry& registry, const std::vector<PairSummary>& summaries) {
  // Per environment and level: the best pair of each family, and the pairs
  // that ran, best first.
  struct Best {
    const PairSummary* plan_search = nullptr;
    const PairSummary* policy_gradient = nullptr;
    std::vector<const PairSummary*> ran;
  };
  std::map<std::pair<std::string, DemonstrationUse>, Best> best;
  for (const PairSummary& pair : summaries) {
    if (pair.not_applicable || pair.runs == 0) continue;
    const AgentProfile agent = agent_profile(registry, pair.agent);
    Best& slot = best[{pair.environment, agent.reads}];
    slot.ran.push_back(&pair);
    const AgentFamily family = agent.family;
    if (family != AgentFamily::plan_search && family != AgentFamily::policy_gradient) continue;
    const PairSummary*& of_family = family == AgentFamily::plan_search ? slot.plan_search : slot.policy_gradient;
    if (!of_family || pair.episodes_mean < of_family->episodes_mean) of_family = &pair;
  }
  const std::vector<DemonstrationUse> levels = {DemonstrationUse::observations, DemonstrationUse::sketch,
                                                DemonstrationUse::alignment};
  std::string lines;
  for (const std::string& environment : environment_order(summaries)) {
    for (DemonstrationUse level : levels) {
      const auto found = best.find({environment, level});
      if (found == best.end() || !found->second.plan_search || !found->second.policy_gradient) continue;
      const PairSummary& plan = *found->second.plan_search;
      const PairSummary& gradient = *found->second.policy_gradient;
      const double ratio = gradient.episodes_mean / std::max(plan.episodes_mean, 1.0);
      // A censored mean is a lower bound: on the policy-gradient side it makes
      // the ratio one too; on the plan-search side the ratio is only an estimate.
      std::string verdict = format_fixed(ratio, ratio < 10 ? 1 : 0) + "x fewer episodes";
      if (plan.censored) {
        verdict += " (the plan-search mean is a lower bound)";
      } else if (gradient.censored) {
        verdict = "at least " + verdict;
      }
      lines += "headline " + environment + ", reading " + level_phrase(level) + ": best plan-search agent " +
               plan.agent + " " + mean_label(plan) + " episodes, best policy-gradient baseline " + gradient.agent + " " +
               mean_label(gradient) + ": " + verdict + "\n";
    }
  }
  for (const std::string& environment : environment_order(summaries)) {
    for (DemonstrationUse level : levels) {
      const auto found = best.find({environment, level});
      if (found == best.end() || found->second.ran.size() < 2) continue;
      std::vector<const PairSummary*> ran = found->second.ran;
      std::stable_sort(ran.begin(), ran.end(), [](const PairSummary* a, const PairSummary* b) {
        return a->episodes_mean < b->episodes_mean;
      });
      lines += "best " + environment + ", reading " + level_phrase(level) + ": " + ran[0]->agent + " " +
               mean_label(*ran[0]) + " episodes, next " + ran[1]->agent + " " + mean_label(*ran[1]) + "\n";
    }
  }
  return lines;
}

std::string runs_csv(const std::vector<RunRecord>& records) {
  std::string text = "environment,agent,seed,outcome,episodes,steps,backtracks,plan_length,horizon,error,wall_seconds\n";
  for (const RunRecord& run : records) {
    if (!run.ran) continue;
    text += csv_field(run.job.environment) + "," + csv_field(run.job.agent) + "," + std::to_string(run.job.seed) + "," +
            (run.error ? std::string("error") : outcome_id(run.outcome)) + "," + std::to_string(run.episodes) + "," +
            std::to_string(run.steps) + "," + std::to_string(run.backtracks) + "," + std::to_string(run.plan_length) +
            "," + std::to_string(run.horizon) + "," + csv_field(run.error.value_or("")) + "," +
            format_fixed(run.wall_seconds, 6) + "\n";
  }
  return text;
}

std::string benchmark_json(const BenchmarkSetting& setting, const std::vector<PairSummary>& summaries,
                           const std::vector<RunRecord>& records) {
  nlohmann::json document;
  document["tool"] = "plots-bench";
  document["plots_version"] = version();
  document["git_commit"] = git_commit();
  document["command"] = setting.command;
  document["complete"] = setting.complete;
  document["configuration"] = {{"environments", setting.environments}, {"agents", setting.agents},
                               {"seeds", setting.seeds},               {"first_seed", setting.first_seed},
                               {"max_episodes", setting.max_episodes}, {"jobs", setting.threads}};
  document["machine"] = {{"hardware_threads", std::thread::hardware_concurrency()}, {"cpu", cpu_model()}};
  document["total_wall_seconds"] = setting.total_wall_seconds;

  // Each spec once: what it resolved to, and for an environment its demo.
  nlohmann::json environments = nlohmann::json::object();
  nlohmann::json agents = nlohmann::json::object();
  for (const RunRecord& run : records) {
    if (run.environment.empty()) continue;  // never started
    if (!environments.contains(run.job.environment)) {
      environments[run.job.environment] = {{"name", run.environment},
                                           {"parameters", detail::parameters_json(run.environment_parameters)},
                                           {"demo", {{"source", run.demo_source}, {"sha256", run.demo_sha256}}}};
    }
    if (!agents.contains(run.job.agent)) {
      agents[run.job.agent] = {{"name", run.agent}, {"parameters", detail::parameters_json(run.agent_parameters)}};
    }
  }
  document["environments"] = environments;
  document["agents"] = agents;

  document["summary"] = nlohmann::json::array();
  for (const PairSummary& pair : summaries) {
    nlohmann::json entry = {{"environment", pair.environment}, {"agent", pair.agent}, {"horizon", pair.horizon}};
    entry["paper_episodes"] = figure_json(pair.paper);
    entry["paper_lower_bound"] = pair.paper ? pair.paper->at_least : false;
    entry["information_bound"] = pair.information_bound ? nlohmann::json(*pair.information_bound) : nlohmann::json(nullptr);
    if (pair.not_applicable) {
      entry["not_applicable"] = *pair.not_applicable;
    } else {
      entry.update({{"runs", pair.runs},
                    {"learned", pair.learned},
                    {"success_rate", pair.runs ? static_cast<double>(pair.learned) / static_cast<double>(pair.runs) : 0.0},
                    {"episodes_mean", pair.episodes_mean},
                    {"episodes_sd", pair.episodes_sd},
                    {"episodes_lower_bound", pair.censored},
                    {"episodes_over_bound", pair.information_bound
                                                ? nlohmann::json(pair.episodes_mean / *pair.information_bound)
                                                : nlohmann::json(nullptr)},
                    {"steps_mean", pair.steps_mean},
                    {"wall_seconds_mean", pair.wall_mean}});
      if (pair.failed > 0) entry.update({{"failed", pair.failed}, {"first_error", *pair.first_error}});
    }
    document["summary"].push_back(entry);
  }
  document["runs"] = nlohmann::json::array();
  for (const RunRecord& run : records) {
    if (run.ran) document["runs"].push_back(run_json(run));
  }
  return document.dump(2) + "\n";
}

std::string run_record_json_line(const RunRecord& record, std::uint64_t max_episodes) {
  nlohmann::json line = run_json(record);
  line["max_episodes"] = max_episodes;
  line["environment_parameters"] = detail::parameters_json(record.environment_parameters);
  line["agent_parameters"] = detail::parameters_json(record.agent_parameters);
  line["demo"] = {{"source", record.demo_source}, {"sha256", record.demo_sha256}};
  line["plots_version"] = version();
  line["git_commit"] = git_commit();
  return line.dump() + "\n";
}

std::string curves_json(const std::vector<PairSummary>& summaries, const std::vector<std::uint64_t>& grid,
                        std::uint64_t seeds, std::uint64_t max_episodes) {
  nlohmann::json curves;
  curves["episodes"] = grid;
  curves["band"] = "25th to 75th percentile over seeds";
  curves["seeds"] = seeds;
  curves["max_episodes"] = max_episodes;
  curves["environments"] = nlohmann::json::array();
  // One panel per environment, in the order the summaries name them.
  std::vector<std::string> order;
  for (const PairSummary& pair : summaries) {
    if (std::find(order.begin(), order.end(), pair.environment) == order.end()) order.push_back(pair.environment);
  }
  for (const std::string& environment : order) {
    nlohmann::json panel = {{"name", environment}};
    std::uint64_t episodes_max = 1;
    panel["agents"] = nlohmann::json::array();
    for (const PairSummary& pair : summaries) {
      if (pair.environment != environment) continue;
      panel["horizon"] = pair.horizon;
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
  return curves.dump() + "\n";
}

}  // namespace plots

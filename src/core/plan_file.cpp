#include "plots/plan_file.h"

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "detail/json_fields.h"
#include "plots/data_files.h"
#include "plots/version.h"

namespace plots {

std::vector<std::string> PlanFile::plan_names() const {
  std::vector<std::string> names;
  for (Action action : plan) {
    const auto index = static_cast<std::size_t>(action);
    names.push_back(action >= 0 && index < action_names.size() ? action_names[index] : "?");
  }
  return names;
}

namespace {

nlohmann::json values_json(const std::map<std::string, ParameterValue>& values) {
  nlohmann::json object = nlohmann::json::object();
  for (const auto& [name, value] : values) {
    std::visit([&object, &name = name](const auto& typed) { object[name] = typed; }, value);
  }
  return object;
}

std::map<std::string, ParameterValue> parse_values(const nlohmann::json& object, const std::string& source,
                                                   const std::string& field) {
  detail::expect_object(object, source, field);
  std::map<std::string, ParameterValue> values;
  for (const auto& member : object.items()) {
    const nlohmann::json& value = member.value();
    const std::string where = field + "." + member.key();
    if (value.is_boolean()) {
      values[member.key()] = value.get<bool>();
    } else if (value.is_number_unsigned()) {
      values[member.key()] = value.get<std::uint64_t>();
    } else if (value.is_number_integer()) {
      values[member.key()] = value.get<std::int64_t>();
    } else if (value.is_number()) {
      values[member.key()] = value.get<double>();
    } else {
      values[member.key()] = detail::expect_string(value, source, where);
    }
  }
  return values;
}

}  // namespace

std::string plan_file_json(const PlanFile& plan) {
  nlohmann::json document;
  document["format"] = "plots-plan";
  // Always the current version: a plan read from an older file is written
  // in the format this plots reads and writes.
  document["format_version"] = kPlanFileFormatVersion;
  document["kind"] = plan.kind;
  document["environment"] = plan.environment_spec;
  document["environment_parameters"] = values_json(plan.environment_parameters);
  document["action_names"] = plan.action_names;
  if (plan.continuous()) {
    // nlohmann prints a double in the shortest form that reads back to it.
    document["plan"] = plan.continuous_plan;
    document["tolerance"] = plan.tolerance;
  } else {
    document["plan"] = plan.plan;
    document["plan_names"] = plan.plan_names();
  }
  document["demo"] = {{"origin", describe(plan.demo_origin)}, {"source", plan.demo_source}, {"sha256", plan.demo_sha256}};
  document["agent"] = plan.agent_spec;
  document["agent_parameters"] = values_json(plan.agent_parameters);
  document["seed"] = plan.seed;
  document["episodes"] = plan.episodes;
  document["plots_version"] = plan.plots_version;
  document["git_commit"] = plan.git_commit;
  return document.dump(2) + "\n";
}

namespace {

void parse_discrete_plan(const nlohmann::json& document, const std::string& source, PlanFile& plan) {
  using detail::at;
  const nlohmann::json& actions = detail::require(document, "plan", source);
  detail::expect_array(actions, source, "plan");
  for (std::size_t t = 0; t < actions.size(); ++t) {
    const std::string field = detail::indexed("plan", t);
    const long long action = detail::expect_integer(actions[t], source, field, std::numeric_limits<long long>::min(),
                                                    std::numeric_limits<long long>::max());
    if (action < 0 || static_cast<unsigned long long>(action) >= plan.action_names.size()) {
      throw InputError(at(source, field) + " is " + std::to_string(action) + ", not one of the " +
                       std::to_string(plan.action_names.size()) + " actions in 'action_names'");
    }
    plan.plan.push_back(static_cast<Action>(action));
  }
  // plan_names is derived from plan and action_names; a file where they
  // disagree was edited, and which one the editor meant is unknowable.
  if (auto it = document.find("plan_names"); it != document.end()) {
    detail::expect_array(*it, source, "plan_names");
    const std::vector<std::string> derived = plan.plan_names();
    if (it->size() != derived.size()) {
      throw InputError(at(source, "plan_names") + " has " + std::to_string(it->size()) + " names but 'plan' has " +
                       std::to_string(derived.size()) + " actions");
    }
    for (std::size_t t = 0; t < derived.size(); ++t) {
      const std::string field = detail::indexed("plan_names", t);
      const std::string name = detail::expect_string((*it)[t], source, field);
      if (name != derived[t]) {
        throw InputError(at(source, field) + " is " + detail::quoted(name) + ", but plan[" + std::to_string(t) +
                         "] = " + std::to_string(plan.plan[t]) + " is " + detail::quoted(derived[t]) +
                         " in 'action_names'");
      }
    }
  }
}

// A finite JSON number; `field` names it.
double expect_finite(const nlohmann::json& value, const std::string& source, const std::string& field) {
  const double number = detail::expect_number(value, source, field);
  if (!std::isfinite(number)) throw InputError(detail::at(source, field) + " is not a finite number");
  return number;
}

void parse_continuous_plan(const nlohmann::json& document, const std::string& source, PlanFile& plan) {
  using detail::at;
  const nlohmann::json& actions = detail::require(document, "plan", source);
  detail::expect_array(actions, source, "plan");
  const std::size_t components = plan.action_names.size();
  if (components == 0) throw InputError(at(source, "action_names") + " is empty; a continuous action has components");
  for (std::size_t t = 0; t < actions.size(); ++t) {
    const std::string field = detail::indexed("plan", t);
    detail::expect_array(actions[t], source, field);
    if (actions[t].size() != components) {
      throw InputError(at(source, field) + " has " + std::to_string(actions[t].size()) + " values, but 'action_names' " +
                       "names " + std::to_string(components) + " action components");
    }
    std::vector<double> action;
    for (std::size_t i = 0; i < components; ++i) {
      action.push_back(expect_finite(actions[t][i], source, field + "[" + std::to_string(i) + "]"));
    }
    plan.continuous_plan.push_back(std::move(action));
  }
  plan.tolerance = expect_finite(detail::require(document, "tolerance", source), source, "tolerance");
  if (!(plan.tolerance > 0.0)) {
    throw InputError(at(source, "tolerance") + " is " + format_value(plan.tolerance) + "; it must be positive");
  }
}

}  // namespace

PlanFile parse_plan_file(const std::string& json_text, const std::string& source) {
  using detail::at;
  using detail::require;
  const detail::JsonDocument parsed = detail::parse_json(json_text, source);
  const nlohmann::json& document = parsed.value();
  detail::expect_object(document, source, "(top level)");
  if (detail::expect_string(require(document, "format", source), source, "format") != "plots-plan") {
    throw InputError(at(source, "format") + " is not \"plots-plan\": this is not a plots plan file");
  }
  PlanFile plan;
  const long long version = detail::expect_integer(require(document, "format_version", source), source, "format_version",
                                                   0, std::numeric_limits<int>::max());
  if (version != 1 && version != kPlanFileFormatVersion) {
    throw InputError(at(source, "format_version") + " is " + std::to_string(version) + "; this plots reads versions 1 to " +
                     std::to_string(kPlanFileFormatVersion));
  }
  plan.format_version = static_cast<int>(version);
  // Version 1 files hold discrete plans and have no kind.
  if (version == 1) {
    plan.kind = kDiscretePlan;
  } else {
    plan.kind = detail::expect_string(require(document, "kind", source), source, "kind");
    if (plan.kind != kDiscretePlan && plan.kind != kContinuousPlan) {
      throw InputError(at(source, "kind") + " is " + detail::quoted(plan.kind) + "; it is " + kDiscretePlan + " or " +
                       kContinuousPlan);
    }
  }
  // The fields of every kind, then the kind's own: a discrete plan's names
  // of its actions, a continuous plan's tolerance; version 1 had no kind.
  std::vector<std::string> known = {"format", "format_version", "environment", "environment_parameters", "action_names",
                                    "plan", "demo", "agent", "agent_parameters", "seed", "episodes", "plots_version",
                                    "git_commit"};
  if (version != 1) known.push_back("kind");
  known.push_back(plan.continuous() ? "tolerance" : "plan_names");
  detail::expect_known_fields(document, known, source, "");
  plan.environment_spec = detail::expect_string(require(document, "environment", source), source, "environment");
  if (auto it = document.find("environment_parameters"); it != document.end()) {
    plan.environment_parameters = parse_values(*it, source, "environment_parameters");
  }
  const nlohmann::json& names = require(document, "action_names", source);
  detail::expect_array(names, source, "action_names");
  for (std::size_t i = 0; i < names.size(); ++i) {
    plan.action_names.push_back(detail::expect_string(names[i], source, detail::indexed("action_names", i)));
  }
  if (plan.continuous()) {
    parse_continuous_plan(document, source, plan);
  } else {
    parse_discrete_plan(document, source, plan);
  }
  const nlohmann::json& demo = require(document, "demo", source);
  detail::expect_object(demo, source, "demo");
  detail::expect_known_fields(demo, {"origin", "source", "sha256"}, source, "demo");
  const std::string origin = detail::expect_string(require(demo, "origin", source, "demo"), source, "demo.origin");
  if (origin == "committed") {
    plan.demo_origin = DemoOrigin::committed;
  } else if (origin == "file") {
    plan.demo_origin = DemoOrigin::file;
  } else if (origin == "recorded") {
    plan.demo_origin = DemoOrigin::recorded;
  } else {
    throw InputError(at(source, "demo.origin") + " is " + detail::quoted(origin) + "; it is committed, file or recorded");
  }
  plan.demo_source = detail::expect_string(require(demo, "source", source, "demo"), source, "demo.source");
  plan.demo_sha256 = detail::expect_string(require(demo, "sha256", source, "demo"), source, "demo.sha256");
  if (plan.demo_sha256.size() != 64 || plan.demo_sha256.find_first_not_of("0123456789abcdef") != std::string::npos) {
    throw InputError(at(source, "demo.sha256") + " is not 64 lowercase hex digits");
  }
  plan.agent_spec = detail::expect_string(require(document, "agent", source), source, "agent");
  if (auto it = document.find("agent_parameters"); it != document.end()) {
    plan.agent_parameters = parse_values(*it, source, "agent_parameters");
  }
  plan.seed = detail::expect_unsigned(require(document, "seed", source), source, "seed");
  plan.episodes = detail::expect_unsigned(require(document, "episodes", source), source, "episodes");
  plan.plots_version = detail::expect_string(require(document, "plots_version", source), source, "plots_version");
  plan.git_commit = detail::expect_string(require(document, "git_commit", source), source, "git_commit");
  return plan;
}

namespace {

// Whether the value a file holds is the declared one. JSON gives a
// non-negative whole number as unsigned whatever the declared type, and a
// real written as a whole number (2.0 dumps as 2.0, but a hand-edited 2)
// as an integer.
bool same_value(const ParameterValue& declared, const ParameterValue& stored) {
  if (declared.index() == stored.index()) return declared == stored;
  if (const auto* integer = std::get_if<std::int64_t>(&declared)) {
    const auto* unsigned_stored = std::get_if<std::uint64_t>(&stored);
    return unsigned_stored && *integer >= 0 && static_cast<std::uint64_t>(*integer) == *unsigned_stored;
  }
  if (const auto* real = std::get_if<double>(&declared)) {
    if (const auto* u = std::get_if<std::uint64_t>(&stored)) return static_cast<double>(*u) == *real;
    if (const auto* i = std::get_if<std::int64_t>(&stored)) return static_cast<double>(*i) == *real;
  }
  return false;
}

// Refuses a `field` whose values are not exactly `parameters` (every value
// of the entry `owner`, as the spec in the file chooses it).
void check_values(const std::map<std::string, ParameterValue>& stored, const Parameters& parameters,
                  const std::string& source, const std::string& field, const std::string& owner) {
  for (const auto& [key, value] : stored) {
    auto declared = parameters.values().find(key);
    if (declared == parameters.values().end()) {
      std::string takes;
      for (const auto& [name, unused] : parameters.values()) takes += (takes.empty() ? "" : ", ") + name;
      throw InputError(detail::at(source, field + "." + key) + ": " + owner + " has no parameter " +
                       detail::quoted(key) + (takes.empty() ? "; it takes none" : "; its parameters: " + takes));
    }
    if (!same_value(declared->second, value)) {
      throw InputError(detail::at(source, field + "." + key) + " is " + detail::quoted(format_value(value)) + ", but " +
                       owner + " has " + key + " = " + format_value(declared->second) +
                       "; the file was edited, or saved by another version");
    }
  }
  for (const auto& [key, value] : parameters.values()) {
    if (!stored.count(key)) {
      throw InputError(detail::at(source, field) + " lacks " + detail::quoted(key) + " (" + owner + " has " + key +
                       " = " + format_value(value) + ")");
    }
  }
}

}  // namespace

void check_plan_action_names(const PlanFile& plan, const std::vector<std::string>& action_names, const std::string& source) {
  const std::string owner = "environment " + detail::quoted(plan.environment_spec);
  const char* noun = plan.continuous() ? " action components" : " actions";
  const char* names_one = plan.continuous() ? " calls action component " : " calls action ";
  if (action_names.size() != plan.action_names.size()) {
    throw InputError(detail::at(source, "action_names") + " lists " + std::to_string(plan.action_names.size()) + noun +
                     " but " + owner + " has " + std::to_string(action_names.size()) +
                     " now; the environment changed since the plan was saved");
  }
  for (std::size_t a = 0; a < action_names.size(); ++a) {
    if (action_names[a] != plan.action_names[a]) {
      throw InputError(detail::at(source, detail::indexed("action_names", a)) + " is " +
                       detail::quoted(plan.action_names[a]) + " but " + owner + names_one + std::to_string(a) + " " +
                       detail::quoted(action_names[a]) + " now; the environment changed since the plan was saved");
    }
  }
}

void check_plan_environment(const PlanFile& plan, const Parameters& parameters, const Environment& environment,
                            const std::string& source) {
  std::vector<std::string> names;
  for (Action a = 0; a < environment.num_actions(); ++a) names.push_back(environment.action_name(a));
  check_plan_environment(plan, parameters, names, source);
}

void check_plan_environment(const PlanFile& plan, const Parameters& parameters,
                            const std::vector<std::string>& action_names, const std::string& source) {
  const std::string owner = "environment " + detail::quoted(plan.environment_spec);
  check_values(plan.environment_parameters, parameters, source, "environment_parameters", owner);
  check_plan_action_names(plan, action_names, source);
}

void check_plan_demo(const PlanFile& plan, DemoOrigin origin, const std::string& demo_source, std::size_t demo_horizon,
                     const std::string& demo_sha256, const std::string& environment_spec, const std::string& source) {
  if (demo_sha256 == plan.demo_sha256) return;
  if (origin != DemoOrigin::file) {
    // The demonstration comes from the environment itself: the environment changed.
    throw InputError(source + ": environment " + detail::quoted(environment_spec) + " has changed since the plan was " +
                     "saved: its " + (origin == DemoOrigin::committed ? "committed demonstration " : "") +
                     (origin == DemoOrigin::recorded ? "demonstration recorded from its expert plan " : "") + "(" +
                     demo_source + ", H = " + std::to_string(demo_horizon) + ") is not the one the plan was learned on (" +
                     std::to_string(plan.length()) + " actions; SHA-256 " + plan.demo_sha256 + " then, " + demo_sha256 +
                     " now)");
  }
  throw InputError(source + ": the plan was learned on a demonstration with SHA-256 " + plan.demo_sha256 + ", but " +
                   demo_source + " has SHA-256 " + demo_sha256 + "; the demonstration is not the same");
}

void check_plan_agent(const PlanFile& plan, const Parameters& parameters, const std::string& source) {
  check_values(plan.agent_parameters, parameters, source, "agent_parameters", "agent " + detail::quoted(plan.agent_spec));
}

PlanFile plan_file_fields(const RunReport& report, DemoOrigin origin) {
  PlanFile plan;
  plan.environment_spec = report.environment_parameters.spec(report.environment);
  plan.environment_parameters = report.environment_parameters.values();
  plan.demo_origin = origin;
  plan.demo_source = report.demo_source;
  plan.demo_sha256 = report.demo_sha256;
  plan.agent_spec = report.agent_parameters.spec(report.agent);
  plan.agent_parameters = report.agent_parameters.values();
  plan.seed = report.seed;
  plan.episodes = report.episodes;
  plan.plots_version = version();
  plan.git_commit = git_commit();
  return plan;
}

PlanFile plan_file_of(const LearnResult& result, DemoOrigin origin) {
  PlanFile plan = plan_file_fields(result, origin);
  plan.kind = kDiscretePlan;
  plan.action_names = result.action_names;
  plan.plan = result.plan;
  return plan;
}

PlanFile load_plan_file(const std::string& path) { return parse_plan_file(read_text_file(path), path); }

void save_plan_file(const PlanFile& plan, const std::string& path) {
  write_text_file_atomically(path, plan_file_json(plan));
}

std::string replay_text(const ReplayCounts& counts, const std::string& expected, const std::string& reached,
                        const std::string& action, const std::string& detail) {
  if (!counts.reset_matches) {
    return "diverges at reset: the environment starts at " + reached + ", the demonstration at " + expected + detail;
  }
  if (counts.reproduced) {
    return "reproduces the demonstration: " + std::to_string(counts.matched) + " of " + std::to_string(counts.horizon) +
           " steps";
  }
  if (counts.matched < counts.plan_length && counts.matched < counts.horizon) {
    return "diverges at step " + std::to_string(counts.matched) + (action.empty() ? "" : " (" + action + ")") +
           " after " + std::to_string(counts.matched) + " matching steps: expected " + expected + ", reached " +
           reached + detail;
  }
  return "matches " + std::to_string(counts.matched) + " steps but the plan has " + std::to_string(counts.plan_length) +
         " actions and the demonstration " + std::to_string(counts.horizon);
}

std::string ReplayReport::text(const std::vector<std::string>& plan_names) const {
  auto values = [](const Observation& observation) { return nlohmann::json(observation).dump(); };
  const std::string action = matched < plan_names.size() ? "'" + plan_names[matched] + "'" : "";
  return replay_text(*this, values(expected), values(reached), action);
}

ReplayReport replay_plan(const PlanFile& plan, Environment& environment, const Demonstration& demo) {
  if (plan.continuous()) {
    throw InputError("the plan file holds a continuous plan; environment '" + plan.environment_spec +
                     "' is replayed by the continuous module (replay_continuous_plan)");
  }
  std::vector<std::string> names;
  for (Action a = 0; a < environment.num_actions(); ++a) names.push_back(environment.action_name(a));
  check_plan_action_names(plan, names, "the plan file");
  ReplayReport report;
  report.horizon = demo.horizon();
  report.plan_length = plan.plan.size();
  const Observation initial = environment.reset();
  if (initial != demo.observations[0]) {
    report.reset_matches = false;
    report.expected = demo.observations[0];
    report.reached = initial;
    return report;
  }
  for (std::size_t t = 0; t < plan.plan.size() && t < demo.horizon(); ++t) {
    const Observation next = environment.step(plan.plan[t]);
    if (next != demo.observations[t + 1]) {
      report.expected = demo.observations[t + 1];
      report.reached = next;
      return report;
    }
    ++report.matched;
  }
  report.reproduced = report.matched == demo.horizon() && plan.plan.size() == demo.horizon();
  return report;
}

}  // namespace plots

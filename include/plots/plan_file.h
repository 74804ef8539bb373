// Plan files: a learned plan saved with everything needed to replay and
// check it later (`plots-run --save-plan FILE`, `plots-run --replay FILE`).
// The file is JSON: a format version; the environment's spec and parameters
// and its action names, so the plan reads as names and indices; the plan;
// the demonstration's origin, source and SHA-256 content hash (check it with
// `sha256sum`); the agent, its parameters and the seed that learned it; the
// plots version and commit. Replaying runs the plan on a fresh environment
// and compares every observation with the demonstration, saying where it
// diverges.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "plots/demonstration.h"
#include "plots/environment.h"
#include "plots/episode_runner.h"
#include "plots/export.h"
#include "plots/parameters.h"

namespace plots {

inline constexpr int kPlanFileFormatVersion = 1;

struct PLOTS_API PlanFile {
  int format_version = kPlanFileFormatVersion;
  std::string environment_spec;  // NAME or NAME(key=value,...): what a replay chooses
  std::map<std::string, ParameterValue> environment_parameters;  // every value, for people
  std::vector<std::string> action_names;  // the environment's, index = action
  std::vector<Action> plan;
  DemoOrigin demo_origin = DemoOrigin::committed;
  std::string demo_source;  // the file (or how it was recorded)
  std::string demo_sha256;
  std::string agent_spec;
  std::map<std::string, ParameterValue> agent_parameters;
  std::uint64_t seed = 0;
  std::uint64_t episodes = 0;  // what learning it cost
  std::string plots_version;
  std::string git_commit;

  // The plan's action names, from action_names.
  std::vector<std::string> plan_names() const;
};

// The plan file of a learned result (its parameters set by whoever chose the
// environment and agent by spec); `origin` says where its demo came from.
PLOTS_API PlanFile plan_file_of(const LearnResult& result, DemoOrigin origin);

// The stored JSON text.
PLOTS_API std::string plan_file_json(const PlanFile& plan);

// Parses and checks a plan file; throws InputError naming the file and the
// field for malformed JSON, a missing or mistyped field, an unknown format
// version, or an action out of the range of the action names.
PLOTS_API PlanFile parse_plan_file(const std::string& json_text, const std::string& source);
// (plan_names, when present, must be the names of the plan's actions.)

// Checks the fields that describe the environment against the one
// `plan.environment_spec` chooses today, with its `parameters` (every value)
// and a fresh instance: `environment_parameters` must hold exactly those
// values (no key missing, none extra, none changed) and `action_names` the
// environment's names. Throws InputError naming `source`, the field, and
// the environment, so a changed environment is reported by name before any
// hash is compared.
PLOTS_API void check_plan_environment(const PlanFile& plan, const Parameters& parameters, const Environment& environment,
                            const std::string& source);

// Checks `agent_parameters` against `parameters`, every value of the agent
// `plan.agent_spec` chooses (when that agent is registered).
PLOTS_API void check_plan_agent(const PlanFile& plan, const Parameters& parameters, const std::string& source);
PLOTS_API PlanFile load_plan_file(const std::string& path);

// Writes plan_file_json(plan) atomically.
PLOTS_API void save_plan_file(const PlanFile& plan, const std::string& path);

// What replaying a plan showed.
struct PLOTS_API ReplayReport {
  std::size_t horizon = 0;        // the demonstration's
  std::size_t plan_length = 0;
  std::size_t matched = 0;        // leading steps whose observation equals the demo's
  bool reset_matches = true;      // reset() gives the demo's first observation
  bool reproduced = false;        // every step matched and the plan is the demo's length
  Observation expected;           // at the first divergence: the demo's observation ...
  Observation reached;            // ... and the environment's

  // "reproduces the demonstration: 67 of 67 steps" or where it diverges.
  std::string text(const std::vector<std::string>& plan_names) const;
};

// Replays `plan` on `environment` (freshly built) against `demo`, step by
// step. Throws InputError if the environment's action names are not the
// plan file's (it was saved for another version of the environment).
PLOTS_API ReplayReport replay_plan(const PlanFile& plan, Environment& environment, const Demonstration& demo);

}  // namespace plots

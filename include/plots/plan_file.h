// Plan files: a learned plan saved with everything needed to replay and
// check it later (`plots-run --save-plan FILE`, `plots-run --replay FILE`).
// The file is JSON: a format version and the kind of plan (discrete or
// continuous); the environment's spec and parameters and its action names
// (a discrete environment's actions, so the plan reads as names and indices;
// a continuous one's action components); the plan (action indices, or real
// vectors printed so that they read back exactly) and, for a continuous
// plan, the tolerance its steps matched within; the demonstration's origin,
// source and SHA-256 content hash (check it with `sha256sum`); the agent,
// its parameters and the seed that learned it; the plots version and
// commit. Replaying runs the plan on a fresh environment and compares every
// observation with the demonstration, saying where it diverges. One codec
// reads and checks both kinds; the continuous module replays its own
// (plots/continuous/plan_file.h).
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
#include "plots/run_report.h"

namespace plots {

// Version 2 added the kind, continuous plans and their tolerance; a version 1
// file (no "kind") is a discrete plan and is still read.
inline constexpr int kPlanFileFormatVersion = 2;

// The kinds of plan a file holds, by the registry's names for the kinds of
// environment ("discrete", "continuous").
inline constexpr const char* kDiscretePlan = "discrete";
inline constexpr const char* kContinuousPlan = "continuous";

struct PLOTS_API PlanFile {
  int format_version = kPlanFileFormatVersion;  // the file's, when read; written as kPlanFileFormatVersion
  std::string kind = kDiscretePlan;  // kDiscretePlan or kContinuousPlan
  std::string environment_spec;  // NAME or NAME(key=value,...): what a replay chooses
  std::map<std::string, ParameterValue> environment_parameters;  // every value, for people
  // A discrete environment's action names (index = action), or a continuous
  // one's action component names (index = component).
  std::vector<std::string> action_names;
  std::vector<Action> plan;  // a discrete plan
  // A continuous plan: one vector of action_names.size() finite values per
  // step, stored with the shortest decimal form that reads back to the same
  // double.
  std::vector<std::vector<double>> continuous_plan;
  // A continuous plan's tolerance (l2 distance within which a replayed
  // observation matches the demonstration's): the one it was learned with.
  // Zero, and absent from the file, for a discrete plan.
  double tolerance = 0.0;
  DemoOrigin demo_origin = DemoOrigin::committed;
  std::string demo_source;  // the file (or how it was recorded)
  std::string demo_sha256;
  std::string agent_spec;
  std::map<std::string, ParameterValue> agent_parameters;
  std::uint64_t seed = 0;
  std::uint64_t episodes = 0;  // what learning it cost
  std::string plots_version;
  std::string git_commit;

  // The plan's action names, from action_names (a discrete plan's).
  std::vector<std::string> plan_names() const;
  bool continuous() const { return kind == kContinuousPlan; }
  // The plan's length, of either kind.
  std::size_t length() const { return continuous() ? continuous_plan.size() : plan.size(); }
};

// The fields every kind of plan file takes from a learning run: the
// environment's spec and parameters, the demo, the agent, seed and episodes,
// the versions; the kind's own plan_file_of adds the plan.
PLOTS_API PlanFile plan_file_fields(const RunReport& report, DemoOrigin origin);

// The plan file of a learned result (its parameters set by whoever chose the
// environment and agent by spec); `origin` says where its demo came from.
PLOTS_API PlanFile plan_file_of(const LearnResult& result, DemoOrigin origin);

// The stored JSON text.
PLOTS_API std::string plan_file_json(const PlanFile& plan);

// Parses and checks a plan file; throws InputError naming the file and the
// field for malformed JSON, a missing or mistyped field, an unknown format
// version or kind, a field of the other kind, a discrete action out of the
// range of the action names, a continuous action of the wrong length or
// with a value that is not a finite number, or a tolerance that is not
// positive and finite.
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

// The same with the environment's action names given (a continuous
// environment's action component names).
PLOTS_API void check_plan_environment(const PlanFile& plan, const Parameters& parameters,
                                      const std::vector<std::string>& action_names, const std::string& source);

// The action names part alone, for a replay that has the environment but
// not its parameters: `action_names` (the environment's, index = action or
// component) against the plan's, naming `source` and the field.
PLOTS_API void check_plan_action_names(const PlanFile& plan, const std::vector<std::string>& action_names,
                                       const std::string& source);

// Checks the demonstration a replay chose (by the environment's spec, or a
// file) against the one the plan was learned on, by content hash. Throws
// InputError naming `source`: for a demo the environment gives (`origin`
// committed or recorded), that the environment changed since the plan was
// saved; for a file, that the file is another demonstration.
PLOTS_API void check_plan_demo(const PlanFile& plan, DemoOrigin origin, const std::string& demo_source,
                               std::size_t demo_horizon, const std::string& demo_sha256,
                               const std::string& environment_spec, const std::string& source);

// Checks `agent_parameters` against `parameters`, every value of the agent
// `plan.agent_spec` chooses (when that agent is registered).
PLOTS_API void check_plan_agent(const PlanFile& plan, const Parameters& parameters, const std::string& source);
PLOTS_API PlanFile load_plan_file(const std::string& path);

// Writes plan_file_json(plan) atomically.
PLOTS_API void save_plan_file(const PlanFile& plan, const std::string& path);

// What replaying a plan of either kind showed, as counts.
struct PLOTS_API ReplayCounts {
  std::size_t horizon = 0;        // the demonstration's
  std::size_t plan_length = 0;
  std::size_t matched = 0;        // leading steps whose observation matches the demo's
  bool reset_matches = true;      // reset() gives (matches) the demo's first observation
  bool reproduced = false;        // every step matched and the plan is the demo's length
};

// "reproduces the demonstration: 67 of 67 steps", or where it diverges:
// "diverges at step 5 (`action`) after 5 matching steps: expected
// `expected`, reached `reached``detail`". `action` (the divergent step's
// action, for people) may be empty; `detail` follows the observations.
PLOTS_API std::string replay_text(const ReplayCounts& counts, const std::string& expected, const std::string& reached,
                                  const std::string& action, const std::string& detail = "");

// What replaying a discrete plan showed.
struct PLOTS_API ReplayReport : ReplayCounts {
  Observation expected;           // at the first divergence: the demo's observation ...
  Observation reached;            // ... and the environment's

  // replay_text with the observations and the divergent action's name.
  std::string text(const std::vector<std::string>& plan_names) const;
};

// Replays `plan` on `environment` (freshly built) against `demo`, step by
// step. Throws InputError if the environment's action names are not the
// plan file's (it was saved for another version of the environment).
PLOTS_API ReplayReport replay_plan(const PlanFile& plan, Environment& environment, const Demonstration& demo);

}  // namespace plots

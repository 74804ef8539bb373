// The thing a person showed once: the observation sequence of a procedure,
// never its actions, plus optional structure a teacher may add: a sketch
// (the sequence of subtask labels) and an oracle alignment (where each sketch
// element starts). Demonstrations are stored as JSON in data/demos/; the
// format is documented in docs/demo-format.md.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "plots/environment.h"

namespace plots {

// Subtask structure shared by discrete and continuous demonstrations.
// Plan positions are 0-based action indices: alignment[j] is the index of the
// first action of sketch element j. A valid alignment starts at 0, is
// strictly increasing and stays below the horizon, so every element covers at
// least one action.
struct SketchAnnotation {
  std::optional<std::vector<std::string>> sketch;
  std::optional<std::vector<std::size_t>> alignment;

  // Throws InputError (prefixed with `where`) unless the annotation is
  // consistent with a procedure of `horizon` actions: alignment needs a
  // sketch of the same length, the sketch is not longer than the procedure,
  // labels are non-empty.
  void validate(std::size_t horizon, const std::string& where) const;
};

struct Demonstration {
  // Registered name of the environment the demonstration was recorded in.
  std::string environment;

  // The observations, *including* the initial one: observations[0] is what
  // the environment's reset() returns and observations[t + 1] follows the
  // t-th action. So the procedure has horizon() = observations.size() - 1
  // actions.
  std::vector<Observation> observations;

  SketchAnnotation structure;

  // Where the demonstration came from (a file path, or "<generated>"), used
  // in error messages.
  std::string source = "<memory>";

  std::size_t horizon() const { return observations.empty() ? 0 : observations.size() - 1; }
  const std::optional<std::vector<std::string>>& sketch() const { return structure.sketch; }
  const std::optional<std::vector<std::size_t>>& alignment() const { return structure.alignment; }
};

// Reads and validates a demonstration file. Throws InputError naming the
// file, the field and the position for malformed JSON, missing or mistyped
// fields, an empty or ragged observation sequence, or an invalid sketch or
// alignment.
Demonstration load_demonstration(const std::string& path);

// Parses a demonstration from JSON text; `source` names it in errors.
Demonstration parse_demonstration(const std::string& json_text, const std::string& source);

// The JSON text of a demonstration, in the stored format (stable key order,
// one observation per line so diffs stay readable).
std::string demonstration_to_json(const Demonstration& demo);

// Writes demonstration_to_json(demo) to `path`, atomically (a temporary file
// renamed into place) so a failed write never destroys an existing demo.
void save_demonstration(const Demonstration& demo, const std::string& path);

// Throws InputError unless `demo` fits `environment`: every observation has
// the environment's observation_size() and observations[0] equals reset().
void check_fits(const Demonstration& demo, Environment& environment);

// Records a demonstration by running an expert plan. The expert's actions
// are used here only; the result holds observations alone.
Demonstration record_demonstration(const std::string& environment_name, Environment& environment,
                                   const std::vector<Action>& expert_plan, SketchAnnotation structure);

}  // namespace plots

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
#include "plots/export.h"

namespace plots {

// Subtask structure shared by discrete and continuous demonstrations.
// Plan positions are 0-based action indices: alignment[j] is the index of the
// first action of sketch element j. A valid alignment starts at 0, is
// strictly increasing and stays below the horizon, so every element covers at
// least one action.
struct PLOTS_API SketchAnnotation {
  std::optional<std::vector<std::string>> sketch;
  std::optional<std::vector<std::size_t>> alignment;

  // Throws InputError (prefixed with `where`) unless the annotation is
  // consistent with a procedure of `horizon` actions: alignment needs a
  // sketch of the same length, the sketch is not longer than the procedure,
  // labels are non-empty.
  void validate(std::size_t horizon, const std::string& where) const;
};

struct PLOTS_API Demonstration {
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

  // SHA-256 (hex) of the bytes it was parsed from; empty for a demonstration
  // made in memory. See demonstration_sha256().
  std::string content_sha256;

  std::size_t horizon() const { return observations.empty() ? 0 : observations.size() - 1; }
  const std::optional<std::vector<std::string>>& sketch() const { return structure.sketch; }
  const std::optional<std::vector<std::size_t>>& alignment() const { return structure.alignment; }
};

// Where a demonstration a run used came from, so that a replay can find it
// again.
enum class DemoOrigin {
  committed,  // the registered environment's committed demo
  file,       // a file the user gave (--demo)
  recorded,   // recorded from the environment's expert plan (for its parameters)
};

PLOTS_API std::string describe(DemoOrigin origin);  // "committed", "file", "recorded"

// Reads and validates a demonstration file. Throws InputError naming the
// file, the field and the position for malformed JSON, missing or mistyped
// fields, an empty or ragged observation sequence, or an invalid sketch or
// alignment.
PLOTS_API Demonstration load_demonstration(const std::string& path);

// Parses a demonstration from JSON text; `source` names it in errors.
PLOTS_API Demonstration parse_demonstration(const std::string& json_text, const std::string& source);

// The JSON text of a demonstration, in the stored format (stable key order,
// one observation per line so diffs stay readable).
PLOTS_API std::string demonstration_to_json(const Demonstration& demo);

// Writes demonstration_to_json(demo) to `path`, atomically (a temporary file
// renamed into place) so a failed write never destroys an existing demo.
PLOTS_API void save_demonstration(const Demonstration& demo, const std::string& path);

// The content hash results and plan files record: the SHA-256 of the file
// the demo was read from (what `sha256sum FILE` prints), or for a demo made
// in memory, of demonstration_to_json(demo) (what saving it would write).
PLOTS_API std::string demonstration_sha256(const Demonstration& demo);

// Throws InputError (naming demo.source and the field) unless `demo` is a
// demonstration at all: an initial observation and at least one more, and a
// sketch annotation that fits its horizon (SketchAnnotation::validate). The
// one check for demos from files and demos made in memory alike.
PLOTS_API void check_well_formed(const Demonstration& demo);

// Throws InputError unless `demo` is well formed (check_well_formed) and
// fits `environment`: every observation has the environment's
// observation_size() and observations[0] equals reset().
PLOTS_API void check_fits(const Demonstration& demo, Environment& environment);

// Records a demonstration by running an expert plan. The expert's actions
// are used here only; the result holds observations alone.
PLOTS_API Demonstration record_demonstration(const std::string& environment_name, Environment& environment,
                                   const std::vector<Action>& expert_plan, SketchAnnotation structure);

// One labelled block of an expert plan: a subtask and its actions (of
// either kind of environment).
template <class ActionType>
struct BasicExpertBlock {
  std::string label;
  std::vector<ActionType> actions;
};
using ExpertBlock = BasicExpertBlock<Action>;

// Records a demonstration from labelled blocks, which gives the sketch (the
// labels) and the alignment (where each block starts) with the
// observations. Throws InputError for an empty block or label.
PLOTS_API Demonstration record_demonstration(const std::string& environment_name, Environment& environment,
                                   const std::vector<ExpertBlock>& blocks);

// The plan that `blocks` spell, with their labels as the sketch and their
// starts as the alignment in `structure`. Throws InputError naming `who` for
// an empty block or label.
template <class ActionType>
std::vector<ActionType> concatenate_blocks(const std::vector<BasicExpertBlock<ActionType>>& blocks,
                                           SketchAnnotation& structure, const std::string& who);

// The 0-based steps whose observation equals the one before: an observer
// cannot tell from the demonstration what such a step did, so any action
// that leaves the observation unchanged reproduces it (plots-demos --write
// warns about them).
PLOTS_API std::vector<std::size_t> unchanged_observation_steps(const Demonstration& demo);

// --- implementation ---

// Throws InputError naming `who` and block `index` for an empty label or block.
PLOTS_API void check_expert_block(const std::string& label, std::size_t actions, std::size_t index, const std::string& who);

template <class ActionType>
std::vector<ActionType> concatenate_blocks(const std::vector<BasicExpertBlock<ActionType>>& blocks,
                                           SketchAnnotation& structure, const std::string& who) {
  std::vector<ActionType> plan;
  std::vector<std::string> sketch;
  std::vector<std::size_t> alignment;
  for (std::size_t j = 0; j < blocks.size(); ++j) {
    check_expert_block(blocks[j].label, blocks[j].actions.size(), j, who);
    sketch.push_back(blocks[j].label);
    alignment.push_back(plan.size());
    plan.insert(plan.end(), blocks[j].actions.begin(), blocks[j].actions.end());
  }
  structure.sketch = std::move(sketch);
  structure.alignment = std::move(alignment);
  return plan;
}

}  // namespace plots

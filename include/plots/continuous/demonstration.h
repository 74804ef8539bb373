// A continuous demonstration: the real-vector observations of a procedure
// shown once (the initial one included, as in the discrete case), the
// tolerance epsilon within which an observation counts as reproduced (l2
// distance), and the same optional sketch and alignment as a discrete demo.
// Stored as JSON in data/demos/ with the discrete format's conventions (see
// docs/continuous.md); reading refuses ragged or wrongly sized observations,
// NaN or infinite values and a non-positive tolerance, naming the file, the
// field and the position.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "plots/continuous/environment.h"
#include "plots/demonstration.h"
#include "plots/export.h"

namespace plots {

struct PLOTS_API ContinuousDemonstration {
  // Registered name of the environment the demonstration was recorded in.
  std::string environment;

  // observations[0] is what reset() returns; observations[t + 1] follows the
  // t-th action, so horizon() = observations.size() - 1.
  std::vector<ContinuousObservation> observations;

  // A step is reproduced when ||reached - observations[t + 1]||_2 <= tolerance.
  // The file carries a default; plots-run --tolerance overrides it.
  double tolerance = 0.0;

  SketchAnnotation structure;

  // Where the demonstration came from, for error messages.
  std::string source = "<memory>";

  // SHA-256 (hex) of the bytes it was parsed from; empty when made in memory.
  std::string content_sha256;

  std::size_t horizon() const { return observations.empty() ? 0 : observations.size() - 1; }

  // Throws InputError (prefixed with `source`) unless the demonstration is
  // well formed: at least two observations, all of one positive length,
  // every value finite, tolerance positive and finite, a valid sketch and
  // alignment.
  void validate() const;
};

// The smallest tolerance a demonstration may have. Observations are
// doubles a simulator computes (Box2D's arm in single precision, about 1e-7
// relative), so two runs of the same actions agree to rounding, not to the
// bit; at the arm's scale (metres, values near 1) a distance below 1e-9 is
// rounding noise, and a tolerance beneath it (5e-324, say) asks for a match
// no simulator delivers: the agent gives up, never learning.
inline constexpr double kSmallestTolerance = 1e-9;

// Throws InputError naming `where` unless `tolerance` is finite and at
// least kSmallestTolerance.
PLOTS_API void check_tolerance(double tolerance, const std::string& where);

// Reads and validates a continuous demonstration file.
PLOTS_API ContinuousDemonstration load_continuous_demonstration(const std::string& path);

// Parses a continuous demonstration from JSON text; `source` names it in errors.
PLOTS_API ContinuousDemonstration parse_continuous_demonstration(const std::string& json_text, const std::string& source);

// The stored JSON text: stable key order, one observation per line, every
// number printed with the shortest decimal form that reads back to the same
// double, so save-then-load is bit-exact.
PLOTS_API std::string continuous_demonstration_to_json(const ContinuousDemonstration& demo);

// Writes the JSON text to `path` atomically (temporary file renamed into place).
PLOTS_API void save_continuous_demonstration(const ContinuousDemonstration& demo, const std::string& path);

// The content hash results record: of the file read, or of the stored JSON
// for a demo made in memory (as demonstration_sha256 for discrete demos).
PLOTS_API std::string continuous_demonstration_sha256(const ContinuousDemonstration& demo);

// Throws InputError unless `demo` fits `environment`: every observation has
// the environment's observation_dimension() and the environment's reset()
// observation is within the demo's tolerance of observations[0].
PLOTS_API void check_fits(const ContinuousDemonstration& demo, ContinuousEnvironment& environment);

// Records a demonstration by running an expert plan; only the observations
// are kept.
PLOTS_API ContinuousDemonstration record_continuous_demonstration(const std::string& environment_name,
                                                        ContinuousEnvironment& environment,
                                                        const std::vector<ContinuousAction>& expert_plan,
                                                        double tolerance, SketchAnnotation structure);

using ContinuousExpertBlock = BasicExpertBlock<ContinuousAction>;

// Records a demonstration from labelled blocks: their labels are the sketch
// and their starts the alignment.
PLOTS_API ContinuousDemonstration record_continuous_demonstration(const std::string& environment_name,
                                                        ContinuousEnvironment& environment,
                                                        const std::vector<ContinuousExpertBlock>& blocks,
                                                        double tolerance);

}  // namespace plots

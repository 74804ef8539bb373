#include "plots/continuous/demonstration.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "detail/demonstration_json.h"
#include "detail/json_fields.h"
#include "detail/message_number.h"
#include "detail/observation_distance.h"
#include "detail/sha256.h"
#include "plots/data_files.h"

namespace plots {

namespace {

// nlohmann::json prints a double in the shortest form that parses back to
// the same double, which is what makes save-then-load bit-exact.
std::string json_number(double value) { return nlohmann::json(value).dump(); }

std::string json_vector(const Eigen::VectorXd& values) {
  std::string text = "[";
  for (Eigen::Index i = 0; i < values.size(); ++i) text += (i ? ", " : "") + json_number(values[i]);
  return text + "]";
}

void check_finite(double value, const std::string& source, const std::string& field) {
  if (!std::isfinite(value)) {
    throw InputError(detail::at(source, field) + " is " + detail::message_number(value) + "; observation values must be finite numbers");
  }
}

}  // namespace

void check_tolerance(double tolerance, const std::string& where) {
  if (!std::isfinite(tolerance) || tolerance <= 0.0) {
    throw InputError(where + " is " + detail::message_number(tolerance) +
                     "; the tolerance (an l2 distance) must be a positive finite number");
  }
  if (tolerance < kSmallestTolerance) {
    throw InputError(where + " is " + detail::message_number(tolerance) + ", below the smallest tolerance, 1e-9" +
                     ": a distance that small is lost in a simulator's rounding, so no step would ever match");
  }
}

void ContinuousDemonstration::validate() const {
  if (observations.empty()) {
    throw InputError(detail::at(source, "observations") + " is empty; it must hold at least the initial observation and one more");
  }
  if (observations.size() < 2) {
    throw InputError(detail::at(source, "observations") + " holds only the initial observation; a procedure needs at least one action");
  }
  const Eigen::Index dimension = observations[0].size();
  for (std::size_t t = 0; t < observations.size(); ++t) {
    const std::string field = detail::indexed("observations", t);
    if (observations[t].size() == 0) throw InputError(detail::at(source, field) + " is an empty observation");
    if (observations[t].size() != dimension) {
      throw InputError(detail::at(source, field) + " has " + std::to_string(observations[t].size()) +
                       " values but observations[0] has " + std::to_string(dimension));
    }
    for (Eigen::Index i = 0; i < dimension; ++i) {
      check_finite(observations[t][i], source, detail::indexed(field, static_cast<std::size_t>(i)));
    }
  }
  check_tolerance(tolerance, detail::at(source, "tolerance"));
  structure.validate(horizon(), source);
}

ContinuousDemonstration parse_continuous_demonstration(const std::string& json_text, const std::string& source) {
  const detail::JsonDocument parsed = detail::parse_json(json_text, source);
  const nlohmann::json& document = parsed.value();
  detail::expect_object(document, source, "(top level)");
  detail::expect_known_fields(document, {"environment", "tolerance", "observations", "sketch", "alignment"}, source, "");

  ContinuousDemonstration demo;
  demo.source = source;
  demo.content_sha256 = detail::sha256_hex(json_text);
  demo.environment = detail::expect_string(detail::require(document, "environment", source), source, "environment");
  demo.tolerance = detail::expect_number(detail::require(document, "tolerance", source), source, "tolerance");
  check_tolerance(demo.tolerance, detail::at(source, "tolerance"));

  const nlohmann::json& observations = detail::require(document, "observations", source);
  detail::expect_array(observations, source, "observations");
  for (std::size_t t = 0; t < observations.size(); ++t) {
    const std::string field = detail::check_observation_row(observations, t, source);
    const nlohmann::json& row = observations[t];
    ContinuousObservation observation(static_cast<Eigen::Index>(row.size()));
    for (std::size_t i = 0; i < row.size(); ++i) {
      const std::string cell = detail::indexed(field, i);
      observation[static_cast<Eigen::Index>(i)] = detail::expect_number(row[i], source, cell);
      check_finite(observation[static_cast<Eigen::Index>(i)], source, cell);
    }
    demo.observations.push_back(std::move(observation));
  }

  demo.structure = detail::parse_sketch_annotation(document, source);
  demo.validate();
  return demo;
}

ContinuousDemonstration load_continuous_demonstration(const std::string& path) {
  return parse_continuous_demonstration(read_text_file(path), path);
}

std::string continuous_demonstration_to_json(const ContinuousDemonstration& demo) {
  std::string text = "{\n";
  text += "  \"environment\": " + nlohmann::json(demo.environment).dump() + ",\n";
  text += "  \"tolerance\": " + json_number(demo.tolerance) + ",\n";
  text += detail::sketch_annotation_lines(demo.structure);
  text += detail::observation_lines(demo.observations, json_vector);
  return text + "}\n";
}

void save_continuous_demonstration(const ContinuousDemonstration& demo, const std::string& path) {
  demo.validate();  // never write a file that would be refused on reading
  write_text_file_atomically(path, continuous_demonstration_to_json(demo));
}

std::string continuous_demonstration_sha256(const ContinuousDemonstration& demo) {
  return demo.content_sha256.empty() ? detail::sha256_hex(continuous_demonstration_to_json(demo)) : demo.content_sha256;
}

void check_fits(const ContinuousDemonstration& demo, ContinuousEnvironment& environment) {
  const std::size_t dimension = environment.observation_dimension();
  detail::check_observation_sizes(demo.observations, dimension, demo.source, demo.environment);
  const ContinuousObservation initial = environment.reset();
  if (static_cast<std::size_t>(initial.size()) != dimension) {
    throw EnvironmentContractError("environment " + detail::quoted(demo.environment) + ": reset() returned " +
                                   std::to_string(initial.size()) + " values but observation_dimension() is " +
                                   std::to_string(dimension));
  }
  const double distance = detail::observation_distance(initial, demo.observations[0]);
  if (!(distance <= demo.tolerance)) {
    throw InputError(detail::at(demo.source, "observations[0]") + " is " + detail::message_number(distance) +
                     " away from the initial observation of environment " + detail::quoted(demo.environment) +
                     " (tolerance " + detail::message_number(demo.tolerance) + "): the demonstration must start where reset() starts");
  }
}

ContinuousDemonstration record_continuous_demonstration(const std::string& environment_name,
                                                        ContinuousEnvironment& environment,
                                                        const std::vector<ContinuousAction>& expert_plan,
                                                        double tolerance, SketchAnnotation structure) {
  ContinuousDemonstration demo;
  demo.environment = environment_name;
  demo.source = "<recorded " + environment_name + " expert>";
  demo.tolerance = tolerance;
  demo.observations = continuous_rollout(environment, expert_plan);
  demo.structure = std::move(structure);
  demo.validate();
  return demo;
}

ContinuousDemonstration record_continuous_demonstration(const std::string& environment_name,
                                                        ContinuousEnvironment& environment,
                                                        const std::vector<ContinuousExpertBlock>& blocks,
                                                        double tolerance) {
  SketchAnnotation structure;
  const std::vector<ContinuousAction> plan =
      concatenate_blocks(blocks, structure, "recording " + detail::quoted(environment_name));
  return record_continuous_demonstration(environment_name, environment, plan, tolerance, std::move(structure));
}

}  // namespace plots

#include "plots/demonstration.h"

#include <limits>

#include "detail/demonstration_json.h"
#include "detail/json_fields.h"
#include "detail/sha256.h"
#include "plots/data_files.h"

namespace plots {

std::string describe(DemoOrigin origin) {
  switch (origin) {
    case DemoOrigin::committed: return "committed";
    case DemoOrigin::file: return "file";
    case DemoOrigin::recorded: return "recorded";
  }
  return "unknown";
}

void SketchAnnotation::validate(std::size_t horizon, const std::string& where) const {
  if (sketch) {
    if (sketch->empty()) throw InputError(detail::at(where, "sketch") + " is empty; omit it instead");
    if (sketch->size() > horizon) {
      throw InputError(detail::at(where, "sketch") + " has " + std::to_string(sketch->size()) +
                       " elements but the procedure has only " + std::to_string(horizon) +
                       " actions; every sketch element needs at least one action");
    }
    for (std::size_t j = 0; j < sketch->size(); ++j) {
      if ((*sketch)[j].empty()) throw InputError(detail::at(where, detail::indexed("sketch", j)) + " is an empty label");
    }
  }
  if (alignment) {
    if (!sketch) throw InputError(detail::at(where, "alignment") + " is given without a sketch");
    if (alignment->size() != sketch->size()) {
      throw InputError(detail::at(where, "alignment") + " has " + std::to_string(alignment->size()) +
                       " entries but the sketch has " + std::to_string(sketch->size()));
    }
    for (std::size_t j = 0; j < alignment->size(); ++j) {
      const std::size_t start = (*alignment)[j];
      const std::string field = detail::indexed("alignment", j);
      if (j == 0 && start != 0) {
        throw InputError(detail::at(where, field) + " is " + std::to_string(start) +
                         "; the first sketch element must start at action 0");
      }
      if (j > 0 && start <= (*alignment)[j - 1]) {
        throw InputError(detail::at(where, field) + " is " + std::to_string(start) +
                         ", not greater than the previous start " + std::to_string((*alignment)[j - 1]) +
                         "; starts must be strictly increasing");
      }
      if (start >= horizon) {
        throw InputError(detail::at(where, field) + " is " + std::to_string(start) +
                         ", out of range for a procedure of " + std::to_string(horizon) + " actions");
      }
    }
  }
}

Demonstration parse_demonstration(const std::string& json_text, const std::string& source) {
  const detail::JsonDocument parsed = detail::parse_json(json_text, source);
  const nlohmann::json& document = parsed.value();
  detail::expect_object(document, source, "(top level)");
  detail::expect_known_fields(document, {"environment", "observations", "sketch", "alignment"}, source, "");

  Demonstration demo;
  demo.source = source;
  demo.content_sha256 = detail::sha256_hex(json_text);
  demo.environment = detail::expect_string(detail::require(document, "environment", source), source, "environment");

  const nlohmann::json& observations = detail::require(document, "observations", source);
  detail::expect_array(observations, source, "observations");

  for (std::size_t t = 0; t < observations.size(); ++t) {
    const std::string field = detail::check_observation_row(observations, t, source);
    const nlohmann::json& row = observations[t];
    Observation observation;
    observation.reserve(row.size());
    for (std::size_t i = 0; i < row.size(); ++i) {
      const std::string cell = detail::indexed(field, i);
      // Observation values are 32-bit (Observation's element type).
      const long long value = detail::expect_integer(row[i], source, cell, std::numeric_limits<std::int32_t>::min(),
                                                     std::numeric_limits<std::int32_t>::max());
      observation.push_back(static_cast<std::int32_t>(value));
    }
    demo.observations.push_back(std::move(observation));
  }

  demo.structure = detail::parse_sketch_annotation(document, source);
  check_well_formed(demo);
  return demo;
}

Demonstration load_demonstration(const std::string& path) {
  return parse_demonstration(read_text_file(path), path);
}

std::string demonstration_to_json(const Demonstration& demo) {
  std::string text = "{\n";
  text += "  \"environment\": " + nlohmann::json(demo.environment).dump() + ",\n";
  text += detail::sketch_annotation_lines(demo.structure);
  text += detail::observation_lines(demo.observations,
                                    [](const Observation& observation) { return nlohmann::json(observation).dump(); });
  return text + "}\n";
}

void save_demonstration(const Demonstration& demo, const std::string& path) {
  write_text_file_atomically(path, demonstration_to_json(demo));
}

std::string demonstration_sha256(const Demonstration& demo) {
  return demo.content_sha256.empty() ? detail::sha256_hex(demonstration_to_json(demo)) : demo.content_sha256;
}

void check_well_formed(const Demonstration& demo) {
  if (demo.observations.empty()) {
    throw InputError(detail::at(demo.source, "observations") +
                     " is empty; it must hold at least the initial observation and one more");
  }
  if (demo.observations.size() < 2) {
    throw InputError(detail::at(demo.source, "observations") +
                     " holds only the initial observation; a procedure needs at least one action");
  }
  demo.structure.validate(demo.horizon(), demo.source);
}

void check_fits(const Demonstration& demo, Environment& environment) {
  check_well_formed(demo);
  detail::check_observation_sizes(demo.observations, environment.observation_size(), demo.source, demo.environment);
  if (environment.reset() != demo.observations[0]) {
    throw InputError(detail::at(demo.source, "observations[0]") +
                     " is not the initial observation of environment '" + demo.environment +
                     "': the demonstration must start where reset() starts");
  }
}

Demonstration record_demonstration(const std::string& environment_name, Environment& environment,
                                   const std::vector<Action>& expert_plan, SketchAnnotation structure) {
  Demonstration demo;
  demo.environment = environment_name;
  demo.source = "<recorded " + environment_name + " expert>";
  demo.observations = rollout(environment, expert_plan);
  demo.structure = std::move(structure);
  demo.structure.validate(demo.horizon(), demo.source);
  return demo;
}

void check_expert_block(const std::string& label, std::size_t actions, std::size_t index, const std::string& who) {
  const std::string block = who + ": expert block " + std::to_string(index);
  if (label.empty()) throw InputError(block + " has an empty label");
  if (actions == 0) throw InputError(block + " (" + detail::quoted(label) + ") has no actions; every sketch element needs one");
}

Demonstration record_demonstration(const std::string& environment_name, Environment& environment,
                                   const std::vector<ExpertBlock>& blocks) {
  SketchAnnotation structure;
  const std::vector<Action> plan = concatenate_blocks(blocks, structure, "recording " + detail::quoted(environment_name));
  return record_demonstration(environment_name, environment, plan, std::move(structure));
}

std::vector<std::size_t> unchanged_observation_steps(const Demonstration& demo) {
  std::vector<std::size_t> steps;
  for (std::size_t t = 0; t + 1 < demo.observations.size(); ++t) {
    if (demo.observations[t + 1] == demo.observations[t]) steps.push_back(t);
  }
  return steps;
}

}  // namespace plots

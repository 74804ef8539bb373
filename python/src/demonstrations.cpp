// Demonstrations from Python: plots.Demonstration and
// plots.ContinuousDemonstration (the stored JSON format, docs/demo-format.md),
// recording one from an expert plan, and choosing the demo a run uses.
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace plots::python {

Demonstration resolve_demo(const ResolvedEnvironment& environment, const nb::handle& demo) {
  Demonstration chosen;
  if (demo.is_none()) {
    if (!environment.registered) {
      throw InputError("demo: an environment written in Python has no registered demonstration; pass demo= (a "
                       "plots.Demonstration or a file)");
    }
    chosen = environment.registered->demo();
  } else if (nb::isinstance<Demonstration>(demo)) {
    chosen = nb::cast<Demonstration>(demo);
  } else if (nb::isinstance<nb::str>(demo) || nb::hasattr(demo, "__fspath__")) {
    chosen = load_demonstration(nb::cast<std::string>(nb::str(demo)));
  } else {
    throw InputError("demo: expected a plots.Demonstration or a file path, got " +
                     nb::cast<std::string>(nb::repr(demo)));
  }
  if (environment.registered && chosen.environment != environment.registered->name) {
    throw InputError(chosen.source + ": field 'environment' is '" + chosen.environment + "' but the environment is '" +
                     environment.registered->name + "'");
  }
  return chosen;
}

namespace {

// Records a demonstration by running `plan` (or labelled `blocks`, which
// give the sketch and the alignment) on the environment.
Demonstration record(const nb::handle& environment, std::optional<std::vector<Action>> plan,
                     std::optional<std::vector<std::pair<std::string, std::vector<Action>>>> blocks,
                     std::optional<std::string> name, std::optional<std::vector<std::string>> sketch,
                     std::optional<std::vector<std::size_t>> alignment) {
  if (plan.has_value() == blocks.has_value()) throw InputError("record_demonstration: give exactly one of plan= and blocks=");
  const ResolvedEnvironment resolved = resolve_environment(environment);
  std::string environment_name;
  if (name) {
    environment_name = *name;
  } else if (resolved.registered) {
    environment_name = resolved.registered->name;
  } else {
    throw InputError("record_demonstration: name the environment (environment_name=) of a Python environment");
  }
  auto instance = resolved.make();
  if (blocks) {
    if (sketch || alignment) throw InputError("record_demonstration: blocks= give the sketch and alignment themselves");
    std::vector<ExpertBlock> expert;
    for (auto& [label, actions] : *blocks) expert.push_back({label, actions});
    return record_demonstration(environment_name, *instance, expert);
  }
  SketchAnnotation structure;
  structure.sketch = sketch;
  structure.alignment = alignment;
  return record_demonstration(environment_name, *instance, *plan, structure);
}

// A demonstration built from Python values, checked as a file would be.
Demonstration make_demonstration(const std::string& environment, const std::vector<std::vector<std::int32_t>>& observations,
                                 std::optional<std::vector<std::string>> sketch,
                                 std::optional<std::vector<std::size_t>> alignment, const std::string& source) {
  Demonstration demo;
  demo.environment = environment;
  for (const auto& observation : observations) demo.observations.push_back(observation);
  demo.structure.sketch = std::move(sketch);
  demo.structure.alignment = std::move(alignment);
  // Through the stored format, so the checks are the file reader's.
  Demonstration checked = parse_demonstration(demonstration_to_json(demo), source);
  checked.content_sha256.clear();
  checked.source = source;
  return checked;
}

}  // namespace

void init_demonstrations(nb::module_& m) {
  nb::class_<Demonstration>(m, "Demonstration",
                            "A demonstrated observation sequence (no actions), with an optional sketch and "
                            "alignment; stored as JSON (docs/demo-format.md).")
      .def(nb::new_(&make_demonstration), "environment"_a, "observations"_a, "sketch"_a = nb::none(),
           "alignment"_a = nb::none(), "source"_a = "<python>",
           "A demonstration from its observations (the initial one first), checked as a file would be.")
      .def_ro("environment", &Demonstration::environment)
      .def_prop_ro("observations", [](const Demonstration& demo) { return demo.observations; })
      .def_prop_ro("sketch", [](const Demonstration& demo) { return demo.structure.sketch; })
      .def_prop_ro("alignment", [](const Demonstration& demo) { return demo.structure.alignment; })
      .def_ro("source", &Demonstration::source)
      .def_prop_ro("horizon", &Demonstration::horizon, "Number of actions in the procedure.")
      .def_prop_ro("sha256", [](const Demonstration& demo) { return demonstration_sha256(demo); },
                   "The content hash results record (of the file read, or of the stored JSON).")
      .def("to_json", [](const Demonstration& demo) { return demonstration_to_json(demo); })
      .def("save", [](const Demonstration& demo, const std::string& path) { save_demonstration(demo, path); }, "path"_a,
           "Writes the stored JSON format, atomically.")
      .def_static("load", &load_demonstration, "path"_a, "Reads and checks a demonstration file.")
      .def_static("from_json", &parse_demonstration, "text"_a, "source"_a = "<python>")
      .def("__len__", [](const Demonstration& demo) { return demo.observations.size(); })
      .def("__repr__", [](const Demonstration& demo) {
        return "<plots.Demonstration of '" + demo.environment + "', H = " + std::to_string(demo.horizon()) + ", from " +
               demo.source + ">";
      });
  m.def("load_demonstration", &load_demonstration, "path"_a, "Reads and checks a demonstration file.");
  m.def("save_demonstration", &save_demonstration, "demo"_a, "path"_a, "Writes a demonstration file atomically.");
  m.def("record_demonstration", &record, "environment"_a, "plan"_a = nb::none(), "blocks"_a = nb::none(),
        "environment_name"_a = nb::none(), "sketch"_a = nb::none(), "alignment"_a = nb::none(),
        "Records a demonstration by running an expert plan (or labelled blocks of one, which give the sketch and "
        "the alignment) on an environment: a registered spec or one written in Python. Only the observations are "
        "kept.");
  m.def(
      "demonstration",
      [](const std::string& spec) { return module_registry().choose_environment(spec).demo(); }, "spec"_a,
      "The demonstration a registered environment's runs use: the committed one, or for parameters the one "
      "recorded from the domain's expert plan.");

  nb::class_<ContinuousDemonstration>(m, "ContinuousDemonstration",
                                      "A demonstrated sequence of real observations with the tolerance within which "
                                      "a step counts as reproduced (l2 distance).")
      .def_ro("environment", &ContinuousDemonstration::environment)
      .def_prop_ro("observations", [](const ContinuousDemonstration& demo) { return to_rows(demo.observations); })
      .def_rw("tolerance", &ContinuousDemonstration::tolerance)
      .def_prop_ro("sketch", [](const ContinuousDemonstration& demo) { return demo.structure.sketch; })
      .def_prop_ro("alignment", [](const ContinuousDemonstration& demo) { return demo.structure.alignment; })
      .def_ro("source", &ContinuousDemonstration::source)
      .def_prop_ro("horizon", &ContinuousDemonstration::horizon)
      .def("to_json", [](const ContinuousDemonstration& demo) { return continuous_demonstration_to_json(demo); })
      .def("save", [](const ContinuousDemonstration& demo, const std::string& path) {
        save_continuous_demonstration(demo, path);
      }, "path"_a)
      .def_static("load", &load_continuous_demonstration, "path"_a);
}

}  // namespace plots::python

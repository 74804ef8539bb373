// Demonstrations from Python: plots.Demonstration and
// plots.ContinuousDemonstration (the stored JSON format, docs/demo-format.md),
// recording one from an expert plan, and choosing the demo a run uses.
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <optional>
#include <string>
#include <tuple>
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
  if (environment.python_source && chosen.environment != environment.name) {
    throw InputError(chosen.source + ": field 'environment' is '" + chosen.environment + "' but the environment is '" +
                     environment.name + "' (a Python environment's name is its `name`, else its class's name; "
                     "pass environment_name= if the demonstration was recorded in this environment)");
  }
  return chosen;
}

namespace {

// The first place two recordings of the same plan differ, as a sentence
// naming the step and the action; empty when they agree.
std::string first_divergence(const Demonstration& first, const Demonstration& again, const std::vector<Action>& plan) {
  auto values = [](const Observation& observation) {
    std::string text = "[";
    for (std::size_t i = 0; i < observation.size(); ++i) text += (i ? ", " : "") + std::to_string(observation[i]);
    return text + "]";
  };
  for (std::size_t t = 0; t < first.observations.size() && t < again.observations.size(); ++t) {
    if (first.observations[t] == again.observations[t]) continue;
    const std::string where = t == 0 ? "reset()" : "step " + std::to_string(t - 1) + " (action " +
                                                       std::to_string(plan[t - 1]) + ")";
    return where + " gave " + values(first.observations[t]) + " the first time and " + values(again.observations[t]) +
           " the second";
  }
  return {};
}

// Records a demonstration by running `plan` (or labelled `blocks`, which
// give the sketch and the alignment) on the environment. On a Python
// environment the plan is recorded twice (on a fresh instance, or after
// reset() on a shared one) and the recordings must agree: a demo of a
// nondeterministic environment is refused, naming the step that diverged.
Demonstration record(const nb::handle& environment, std::optional<std::vector<Action>> plan,
                     std::optional<std::vector<std::pair<std::string, std::vector<Action>>>> blocks,
                     std::optional<std::string> name, std::optional<std::vector<std::string>> sketch,
                     std::optional<std::vector<std::size_t>> alignment) {
  if (plan.has_value() == blocks.has_value()) throw InputError("record_demonstration: give exactly one of plan= and blocks=");
  if (plan && plan->empty()) throw InputError("record_demonstration: plan= is empty; a demonstration needs an action");
  if (blocks && blocks->empty()) throw InputError("record_demonstration: blocks= is empty; a demonstration needs an action");
  const ResolvedEnvironment resolved = resolve_environment(environment, name);
  std::vector<ExpertBlock> expert;
  SketchAnnotation structure;
  if (blocks) {
    if (sketch || alignment) throw InputError("record_demonstration: blocks= give the sketch and alignment themselves");
    for (auto& [label, actions] : *blocks) expert.push_back({label, actions});
  } else {
    structure.sketch = sketch;
    structure.alignment = alignment;
  }
  auto record_once = [&] {
    auto instance = resolved.make();
    return blocks ? record_demonstration(resolved.name, *instance, expert)
                  : record_demonstration(resolved.name, *instance, *plan, structure);
  };
  Demonstration recorded = record_once();
  if (resolved.python_source) {
    SketchAnnotation spelled;
    const std::vector<Action> actions = blocks ? concatenate_blocks(expert, spelled, "record_demonstration") : *plan;
    const std::string divergence = first_divergence(recorded, record_once(), actions);
    if (!divergence.empty()) {
      throw EnvironmentContractError(
          "python environment " + resolved.python_source->label() + " is not deterministic: recording the plan " +
          "twice" + (resolved.python_source->shares_instance() ? ", from reset() on the one instance," : " on fresh instances") +
          ", " + divergence + (resolved.python_source->shares_instance() ? " (or reset() does not restore all of its state)" : ""));
    }
  }
  return recorded;
}

// What a pickled demonstration holds: every field, the source and the
// hash of the file it was read from included, so that it comes back as it
// went.
using DemonstrationState =
    std::tuple<std::string, std::vector<Observation>, std::optional<std::vector<std::string>>,
               std::optional<std::vector<std::size_t>>, std::string, std::string>;
using ContinuousDemonstrationState =
    std::tuple<std::string, std::vector<std::vector<double>>, double, std::optional<std::vector<std::string>>,
               std::optional<std::vector<std::size_t>>, std::string, std::string>;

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
      .def("__eq__", [](const Demonstration& a, const Demonstration& b) {
        return a.environment == b.environment && a.observations == b.observations && a.structure.sketch == b.structure.sketch &&
               a.structure.alignment == b.structure.alignment;
      }, "Equal environment, observations, sketch and alignment (wherever each came from).")
      .def("__getstate__", [](const Demonstration& demo) {
        return std::make_tuple(demo.environment, demo.observations, demo.structure.sketch, demo.structure.alignment,
                               demo.source, demo.content_sha256);
      })
      .def("__setstate__", [](Demonstration& demo, const DemonstrationState& state) {
        new (&demo) Demonstration();
        std::tie(demo.environment, demo.observations, demo.structure.sketch, demo.structure.alignment, demo.source,
                 demo.content_sha256) = state;
      })
      .def("__repr__", [](const Demonstration& demo) {
        return "<plots.Demonstration of '" + demo.environment + "', H = " + std::to_string(demo.horizon()) + ", from " +
               demo.source + ">";
      });
  m.def("load_demonstration", &load_demonstration, "path"_a, "Reads and checks a demonstration file.");
  m.def("save_demonstration", &save_demonstration, "demo"_a, "path"_a, "Writes a demonstration file atomically.");
  m.def("record_demonstration", &record, "environment"_a, "plan"_a = nb::none(), "blocks"_a = nb::none(),
        "environment_name"_a = nb::none(), "sketch"_a = nb::none(), "alignment"_a = nb::none(),
        "Records a demonstration by running an expert plan (or labelled blocks of one, which give the sketch and "
        "the alignment) on an environment: a registered spec or one written in Python (recorded twice: the "
        "recordings must agree). Only the observations are kept. The engine under plots.record_demonstration.");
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
      .def_static("load", &load_continuous_demonstration, "path"_a)
      .def("__getstate__", [](const ContinuousDemonstration& demo) {
        return std::make_tuple(demo.environment, to_rows(demo.observations), demo.tolerance, demo.structure.sketch,
                               demo.structure.alignment, demo.source, demo.content_sha256);
      })
      .def("__setstate__", [](ContinuousDemonstration& demo, const ContinuousDemonstrationState& state) {
        new (&demo) ContinuousDemonstration();
        std::vector<std::vector<double>> rows;
        std::tie(demo.environment, rows, demo.tolerance, demo.structure.sketch, demo.structure.alignment, demo.source,
                 demo.content_sha256) = state;
        for (const auto& row : rows) demo.observations.push_back(to_eigen(row));
      })
      .def("__repr__", [](const ContinuousDemonstration& demo) {
        return "<plots.ContinuousDemonstration of '" + demo.environment + "', H = " + std::to_string(demo.horizon()) +
               ", from " + demo.source + ">";
      });
}

}  // namespace plots::python

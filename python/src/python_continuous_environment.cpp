#include "python_continuous_environment.h"

#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <utility>
#include <vector>

#include "bindings.h"
#include "python_environment.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace plots::python {

namespace {

std::string python_repr(const nb::handle& value) { return nb::cast<std::string>(nb::repr(value)); }

// A Python sequence of real numbers as a vector; `what` names it in the
// EnvironmentContractError for a bad element or length (`expected` 0: any).
Eigen::VectorXd reals_from_python(const nb::handle& sequence, std::size_t expected, const std::string& what) {
  if (!PySequence_Check(sequence.ptr()) || PyUnicode_Check(sequence.ptr()) || PyBytes_Check(sequence.ptr())) {
    // numpy arrays are sequences; anything else with tolist() (a numpy
    // scalar array) is read through it.
    if (nb::hasattr(sequence, "tolist")) return reals_from_python(sequence.attr("tolist")(), expected, what);
    throw EnvironmentContractError(what + " returned " + python_repr(sequence) + ", not a sequence of numbers");
  }
  std::vector<double> values;
  for (nb::handle element : nb::iter(sequence)) {
    if (PyBool_Check(element.ptr()) || !PyNumber_Check(element.ptr()) || PySequence_Check(element.ptr())) {
      throw EnvironmentContractError(what + " returned a value whose element " + std::to_string(values.size()) +
                                     " is " + python_repr(element) + ", not a number");
    }
    const double value = PyFloat_AsDouble(element.ptr());
    if (value == -1.0 && PyErr_Occurred()) throw nb::python_error();
    values.push_back(value);
  }
  if (expected != 0 && values.size() != expected) {
    throw EnvironmentContractError(what + " returned " + std::to_string(values.size()) + " values; expected " +
                                   std::to_string(expected));
  }
  return to_eigen(values);
}

nb::list reals_to_python(const Eigen::VectorXd& values) {
  nb::list list;
  for (Eigen::Index i = 0; i < values.size(); ++i) list.append(values[i]);
  return list;
}

nb::object attribute_value(const nb::handle& object, const char* name, const std::string& label) {
  if (!nb::hasattr(object, name)) {
    throw EnvironmentContractError("python continuous environment " + label + " has no attribute '" + name +
                                   "' (a continuous environment has action_lower, action_upper, reset() and step())");
  }
  nb::object value = object.attr(name);
  if (PyCallable_Check(value.ptr())) value = value();
  return value;
}

}  // namespace

PythonContinuousSource::PythonContinuousSource(nb::object object) : object_(std::move(object)) {
  shared_instance_ = PythonEnvironmentSource::is_environment(object_);
  if (!shared_instance_ && !PyCallable_Check(object_.ptr())) {
    throw EnvironmentContractError("python continuous environment " + python_repr(object_) +
                                   ": neither an environment (with reset() and step()) nor a class or callable that "
                                   "makes one");
  }
  nb::object probe = make_instance();
  set_name(python_name(probe));
  bounds_.lower = reals_from_python(attribute_value(probe, "action_lower", label_), 0,
                                    "python continuous environment " + label_ + ": action_lower");
  bounds_.upper = reals_from_python(attribute_value(probe, "action_upper", label_), 0,
                                    "python continuous environment " + label_ + ": action_upper");
  check_action_bounds(bounds_, "python continuous environment " + label_);
  if (nb::hasattr(probe, "observation_dimension")) {
    nb::object size = attribute_value(probe, "observation_dimension", label_);
    if (!PyLong_Check(size.ptr()) || PyBool_Check(size.ptr()) || nb::cast<long long>(size) < 1) {
      throw EnvironmentContractError("python continuous environment " + label_ + ": observation_dimension is " +
                                     python_repr(size) + ", not an integer >= 1");
    }
    observation_dimension_ = nb::cast<std::size_t>(size);
  } else {
    const Eigen::VectorXd first =
        reals_from_python(probe.attr("reset")(), 0, "python continuous environment " + label_ + ": reset()");
    if (first.size() == 0) {
      throw EnvironmentContractError("python continuous environment " + label_ + ": reset() returned no values");
    }
    observation_dimension_ = static_cast<std::size_t>(first.size());
  }
}

PythonContinuousSource::~PythonContinuousSource() {
  nb::gil_scoped_acquire gil;
  object_.reset();
}

void PythonContinuousSource::set_name(std::string name) {
  name_ = std::move(name);
  label_ = "'" + name_ + "'";
}

nb::object PythonContinuousSource::make_instance() const {
  if (!object_.is_valid()) throw Error("python continuous environment " + label_ + " was released at interpreter exit");
  if (shared_instance_) return object_;
  nb::object instance = object_();
  if (!PythonEnvironmentSource::is_environment(instance)) {
    throw EnvironmentContractError("python continuous environment: calling " + python_repr(object_) + " gave " +
                                   python_repr(instance) + ", which has no reset() and step()");
  }
  return instance;
}

ContinuousEnvironmentFactory PythonContinuousSource::factory(std::shared_ptr<PythonContinuousSource> source) {
  return [source]() -> std::unique_ptr<ContinuousEnvironment> {
    return std::make_unique<PythonContinuousEnvironment>(source);
  };
}

PythonContinuousEnvironment::PythonContinuousEnvironment(std::shared_ptr<PythonContinuousSource> source)
    : source_(std::move(source)) {
  nb::gil_scoped_acquire gil;
  instance_ = keeping_python_error([&] { return source_->make_instance(); });
}

PythonContinuousEnvironment::~PythonContinuousEnvironment() {
  nb::gil_scoped_acquire gil;
  instance_.reset();
}

std::string PythonContinuousEnvironment::action_component_name(std::size_t index) const {
  nb::gil_scoped_acquire gil;
  if (!nb::hasattr(instance_, "action_names")) return ContinuousEnvironment::action_component_name(index);
  nb::object names = instance_.attr("action_names");
  if (PyCallable_Check(names.ptr())) names = names();
  if (!PySequence_Check(names.ptr()) || nb::len(names) != action_bounds().lower.size()) {
    throw EnvironmentContractError("python continuous environment " + source_->label() +
                                   ": action_names must be a sequence of one name per action component");
  }
  return nb::cast<std::string>(nb::str(names[index]));
}

ContinuousObservation PythonContinuousEnvironment::reset() {
  nb::gil_scoped_acquire gil;
  steps_since_reset_ = 0;
  return keeping_python_error([&] {
    return reals_from_python(instance_.attr("reset")(), observation_dimension(),
                             "python continuous environment " + source_->label() + ": reset()");
  });
}

ContinuousObservation PythonContinuousEnvironment::apply(const ContinuousAction& action) {
  nb::gil_scoped_acquire gil;
  const std::size_t step = steps_since_reset_++;
  return keeping_python_error([&] {
    return reals_from_python(instance_.attr("step")(reals_to_python(action)), observation_dimension(),
                             "python continuous environment " + source_->label() + ": step() at step " +
                                 std::to_string(step) + " after reset()");
  });
}

ResolvedContinuousEnvironment resolve_continuous_environment(const nb::handle& environment,
                                                             const std::optional<std::string>& name) {
  if (name && name->empty()) throw InputError("environment_name: empty; name the environment or leave it out");
  ResolvedContinuousEnvironment resolved;
  if (nb::isinstance<nb::str>(environment)) {
    resolved.registered = continuous_choice(nb::cast<std::string>(environment));
    resolved.make = resolved.registered->make;
    resolved.name = name ? *name : resolved.registered->name;
    return resolved;
  }
  resolved.python_source = std::make_shared<PythonContinuousSource>(nb::borrow<nb::object>(environment));
  if (name) resolved.python_source->set_name(*name);
  resolved.name = resolved.python_source->name();
  resolved.make = PythonContinuousSource::factory(resolved.python_source);
  return resolved;
}

ContinuousDemonstration resolve_continuous_demo(const ResolvedContinuousEnvironment& environment,
                                                const nb::handle& demo) {
  ContinuousDemonstration chosen;
  if (demo.is_none()) {
    if (!environment.registered) {
      throw InputError("demo: an environment written in Python has no registered demonstration; pass demo= (a "
                       "plots.ContinuousDemonstration or a file)");
    }
    chosen = environment.registered->demo();
  } else if (nb::isinstance<ContinuousDemonstration>(demo)) {
    chosen = nb::cast<ContinuousDemonstration>(demo);
  } else if (nb::isinstance<nb::str>(demo) || nb::hasattr(demo, "__fspath__")) {
    chosen = load_continuous_demonstration(nb::cast<std::string>(nb::str(demo)));
  } else {
    throw InputError("demo: expected a plots.ContinuousDemonstration or a file path, got " + python_repr(demo));
  }
  if (chosen.environment != environment.name) {
    throw InputError(chosen.source + ": field 'environment' is '" + chosen.environment + "' but the environment is '" +
                     environment.name + "'" +
                     (environment.python_source ? " (pass environment_name= if the demonstration was recorded in "
                                                  "this environment)"
                                                : ""));
  }
  return chosen;
}

namespace {

std::string values_text(const ContinuousObservation& values) {
  std::string text = "[";
  for (Eigen::Index i = 0; i < values.size(); ++i) text += (i ? ", " : "") + std::to_string(values[i]);
  return text + "]";
}

using Rows = std::vector<std::vector<double>>;

// Records a continuous demonstration by running `plan` (or labelled
// `blocks`, which give the sketch and the alignment). On a Python
// environment the plan is recorded twice and the recordings must agree bit
// for bit, as the runner's replay check asks: otherwise ContractError names
// the step that diverged.
ContinuousDemonstration record(const nb::handle& environment, std::optional<Rows> plan,
                               std::optional<std::vector<std::pair<std::string, Rows>>> blocks, double tolerance,
                               std::optional<std::string> name, std::optional<std::vector<std::string>> sketch,
                               std::optional<std::vector<std::size_t>> alignment) {
  if (plan.has_value() == blocks.has_value()) throw InputError("record_demonstration: give exactly one of plan= and blocks=");
  if (plan && plan->empty()) throw InputError("record_demonstration: plan= is empty; a demonstration needs an action");
  if (blocks && blocks->empty()) throw InputError("record_demonstration: blocks= is empty; a demonstration needs an action");
  check_tolerance(tolerance, "tolerance");
  const ResolvedContinuousEnvironment resolved = resolve_continuous_environment(environment, name);
  std::vector<ContinuousExpertBlock> expert;
  std::vector<ContinuousAction> actions;
  if (blocks) {
    if (sketch || alignment) throw InputError("record_demonstration: blocks= give the sketch and alignment themselves");
    for (const auto& [label, rows] : *blocks) {
      ContinuousExpertBlock block{label, {}};
      for (const auto& row : rows) block.actions.push_back(to_eigen(row));
      actions.insert(actions.end(), block.actions.begin(), block.actions.end());
      expert.push_back(std::move(block));
    }
  } else {
    for (const auto& row : *plan) actions.push_back(to_eigen(row));
  }
  SketchAnnotation structure;
  structure.sketch = sketch;
  structure.alignment = alignment;
  auto record_once = [&] {
    auto instance = resolved.make();
    return blocks ? record_continuous_demonstration(resolved.name, *instance, expert, tolerance)
                  : record_continuous_demonstration(resolved.name, *instance, actions, tolerance, structure);
  };
  ContinuousDemonstration recorded = record_once();
  if (resolved.python_source) {
    const ContinuousDemonstration again = record_once();
    for (std::size_t t = 0; t < recorded.observations.size(); ++t) {
      if (recorded.observations[t] == again.observations[t]) continue;
      const std::string where = t == 0 ? "reset()" : "step " + std::to_string(t - 1) + " (action " +
                                                         values_text(actions[t - 1]) + ")";
      throw EnvironmentContractError("python continuous environment " + resolved.python_source->label() +
                                     " is not deterministic: recording the plan twice" +
                                     (resolved.python_source->shares_instance() ? ", from reset() on the one instance,"
                                                                               : " on fresh instances,") +
                                     " " + where + " gave " + values_text(recorded.observations[t]) +
                                     " the first time and " + values_text(again.observations[t]) + " the second");
    }
  }
  return recorded;
}

}  // namespace

void init_python_continuous(nb::module_& m) {
  m.def("record_continuous_demonstration", &record, "environment"_a, "plan"_a.none(), "blocks"_a.none(),
        "tolerance"_a, "environment_name"_a.none(), "sketch"_a.none(), "alignment"_a.none(),
        "Records a continuous demonstration by running an expert plan (or labelled blocks of one) on a registered "
        "continuous environment or one written in Python (recorded twice: the recordings must agree). The engine "
        "under plots.record_demonstration for Box actions.");
}

}  // namespace plots::python

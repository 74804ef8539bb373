#include "python_environment.h"

#include <cstring>
#include <limits>
#include <utility>

namespace nb = nanobind;

namespace plots::python {

namespace {

std::string python_repr(const nb::handle& value) {
  return nb::cast<std::string>(nb::repr(value));
}

// An integer attribute, or EnvironmentContractError naming the environment.
long long integer_attribute(const nb::handle& object, const char* name, const std::string& label) {
  if (!nb::hasattr(object, name)) {
    throw EnvironmentContractError("python environment " + label + " has no attribute '" + name + "'");
  }
  nb::object value = object.attr(name);
  if (PyCallable_Check(value.ptr())) value = value();
  if (!PyLong_Check(value.ptr()) || PyBool_Check(value.ptr())) {
    throw EnvironmentContractError("python environment " + label + ": '" + name + "' is " + python_repr(value) +
                                   ", not an integer");
  }
  return nb::cast<long long>(value);
}

// What take_raised_python_error() hands over: a copy of the exception a
// Python call raised, kept while the original travels through the runner.
thread_local std::optional<nb::python_error> raised_python_error;

}  // namespace

std::string python_name(const nb::handle& instance) {
  if (nb::hasattr(instance, "name")) {
    nb::object name = instance.attr("name");
    if (nb::isinstance<nb::str>(name) && nb::len(name) > 0) return nb::cast<std::string>(name);
  }
  return nb::cast<std::string>(nb::handle(instance.type()).attr("__name__"));
}

void keep_python_error(const nb::python_error& error) { raised_python_error.emplace(error); }

std::optional<nb::python_error> take_raised_python_error() {
  if (!raised_python_error) return std::nullopt;
  std::optional<nb::python_error> raised(std::move(*raised_python_error));
  raised_python_error.reset();
  return raised;
}

Observation observation_from_python(const nb::handle& sequence, std::size_t expected_size, const std::string& what) {
  if (!PySequence_Check(sequence.ptr()) || PyUnicode_Check(sequence.ptr()) || PyBytes_Check(sequence.ptr())) {
    throw EnvironmentContractError(what + " returned " + python_repr(sequence) +
                                   ", not a sequence of integers");
  }
  Observation observation;
  std::size_t position = 0;
  for (nb::handle element : nb::iter(sequence)) {
    // numpy integers are not PyLong but implement __index__.
    if (PyBool_Check(element.ptr()) || !PyIndex_Check(element.ptr())) {
      throw EnvironmentContractError(what + " returned an observation whose element " + std::to_string(position) +
                                     " is " + python_repr(element) + ", not an integer");
    }
    nb::object index = nb::steal(PyNumber_Index(element.ptr()));
    if (!index.is_valid()) throw nb::python_error();
    int overflow = 0;
    const long long value = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
    if (overflow != 0 || value < std::numeric_limits<std::int32_t>::min() ||
        value > std::numeric_limits<std::int32_t>::max()) {
      throw EnvironmentContractError(what + " returned an observation whose element " + std::to_string(position) +
                                     " is " + python_repr(element) + ", outside the 32-bit range observations hold");
    }
    observation.push_back(static_cast<std::int32_t>(value));
    ++position;
  }
  if (expected_size != 0 && observation.size() != expected_size) {
    throw EnvironmentContractError(what + " returned an observation of length " + std::to_string(observation.size()) +
                                   "; the environment's observation_size is " + std::to_string(expected_size));
  }
  return observation;
}

bool PythonEnvironmentSource::is_environment(const nb::handle& object) {
  return !PyType_Check(object.ptr()) && nb::hasattr(object, "reset") && nb::hasattr(object, "step");
}

PythonEnvironmentSource::PythonEnvironmentSource(nb::object object, std::string label)
    : object_(std::move(object)), label_(std::move(label)) {
  shared_instance_ = is_environment(object_);
  if (!shared_instance_ && !PyCallable_Check(object_.ptr())) {
    throw EnvironmentContractError("python environment " + label_ + " is " + python_repr(object_) +
                                   ": neither an environment (with reset() and step()) nor a class or callable "
                                   "that makes one");
  }
  nb::object probe = make_instance();
  name_ = python_name(probe);
  label_ = "'" + name_ + "'";
  const long long actions = integer_attribute(probe, "num_actions", label_);
  if (actions < 1 || actions > std::numeric_limits<int>::max()) {
    throw EnvironmentContractError("python environment " + label_ + ": num_actions is " + std::to_string(actions) +
                                   "; it must be at least 1");
  }
  num_actions_ = static_cast<int>(actions);
  snapshots_ = nb::hasattr(probe, "snapshot") && nb::hasattr(probe, "restore") &&
               PyCallable_Check(probe.attr("snapshot").ptr()) && PyCallable_Check(probe.attr("restore").ptr());
  if (nb::hasattr(probe, "observation_size")) {
    const long long size = integer_attribute(probe, "observation_size", label_);
    if (size < 1) {
      throw EnvironmentContractError("python environment " + label_ + ": observation_size is " +
                                     std::to_string(size) + "; it must be at least 1");
    }
    observation_size_ = static_cast<std::size_t>(size);
  } else {
    const Observation first = observation_from_python(probe.attr("reset")(), 0, "python environment " + label_ + ": reset()");
    if (first.empty()) {
      throw EnvironmentContractError("python environment " + label_ + ": reset() returned an empty observation");
    }
    observation_size_ = first.size();
  }
}

void PythonEnvironmentSource::set_name(std::string name) {
  name_ = std::move(name);
  label_ = "'" + name_ + "'";
}

PythonEnvironmentSource::~PythonEnvironmentSource() {
  nb::gil_scoped_acquire gil;
  object_.reset();
}

nb::object PythonEnvironmentSource::make_instance() const {
  if (!object_.is_valid()) {
    throw EnvironmentContractError("python environment " + label_ + " was released at interpreter exit");
  }
  if (shared_instance_) return object_;
  nb::object instance = object_();
  if (!is_environment(instance)) {
    throw EnvironmentContractError("python environment " + label_ + ": calling it gave " + python_repr(instance) +
                                   ", which has no reset() and step()");
  }
  return instance;
}

EnvironmentFactory PythonEnvironmentSource::factory(std::shared_ptr<PythonEnvironmentSource> source) {
  return [source]() -> std::unique_ptr<Environment> { return std::make_unique<PythonEnvironment>(source); };
}

PythonEnvironment::PythonEnvironment(std::shared_ptr<PythonEnvironmentSource> source) : source_(std::move(source)) {
  nb::gil_scoped_acquire gil;
  instance_ = source_->make_instance();
}

PythonEnvironment::~PythonEnvironment() {
  nb::gil_scoped_acquire gil;
  instance_.reset();
}

std::string PythonEnvironment::action_name(Action action) const {
  nb::gil_scoped_acquire gil;
  if (nb::hasattr(instance_, "action_names")) {
    nb::object names = instance_.attr("action_names");
    if (PyCallable_Check(names.ptr())) names = names();
    if (!PySequence_Check(names.ptr()) || static_cast<long long>(nb::len(names)) != num_actions()) {
      throw EnvironmentContractError("python environment " + source_->label() + ": action_names must be a sequence of " +
                                     std::to_string(num_actions()) + " names");
    }
    return nb::cast<std::string>(nb::str(names[static_cast<std::size_t>(action)]));
  }
  if (nb::hasattr(instance_, "action_name")) return nb::cast<std::string>(nb::str(instance_.attr("action_name")(action)));
  return std::to_string(action);
}

Observation PythonEnvironment::reset() {
  nb::gil_scoped_acquire gil;
  steps_since_reset_ = 0;
  return keeping_python_error([&] {
    return observation_from_python(instance_.attr("reset")(), observation_size(),
                                   "python environment " + source_->label() + ": reset()");
  });
}

Observation PythonEnvironment::apply(Action action) {
  nb::gil_scoped_acquire gil;
  const std::size_t step = steps_since_reset_++;
  return keeping_python_error([&] {
    return observation_from_python(instance_.attr("step")(action), observation_size(),
                                   "python environment " + source_->label() + ": step(" + std::to_string(action) +
                                       ") at step " + std::to_string(step) + " after reset()");
  });
}

void PythonEnvironment::save_state(std::vector<std::int64_t>& words) const {
  nb::gil_scoped_acquire gil;
  keeping_python_error([&] {
    nb::object snapshot = instance_.attr("snapshot")();
    nb::bytes pickled = nb::cast<nb::bytes>(nb::module_::import_("pickle").attr("dumps")(snapshot));
    const std::size_t size = pickled.size();
    const std::size_t start = words.size();
    words.push_back(static_cast<std::int64_t>(size));
    words.resize(start + 1 + (size + sizeof(std::int64_t) - 1) / sizeof(std::int64_t), 0);
    std::memcpy(words.data() + start + 1, pickled.c_str(), size);
  });
}

void PythonEnvironment::restore_state(const std::int64_t* words, std::size_t count) {
  nb::gil_scoped_acquire gil;
  const auto size = count > 0 ? static_cast<std::size_t>(words[0]) : 0;
  if (count == 0 || (count - 1) * sizeof(std::int64_t) < size) {
    throw EnvironmentContractError("python environment " + source_->label() + ": a snapshot of " +
                                   std::to_string(count) + " words is cut short");
  }
  keeping_python_error([&] {
    nb::bytes pickled(reinterpret_cast<const char*>(words + 1), size);
    instance_.attr("restore")(nb::module_::import_("pickle").attr("loads")(pickled));
  });
}

std::string PythonEnvironment::render() const {
  nb::gil_scoped_acquire gil;
  if (!nb::hasattr(instance_, "render")) return kNoRendering;
  return nb::cast<std::string>(nb::str(instance_.attr("render")()));
}

}  // namespace plots::python

// An environment written in Python, seen by the C++ runner as a
// plots::Environment: the trampoline that lets EpisodeRunner, the
// conformance checks and the demo recorder drive a Python object with
// `num_actions`, `reset()` and `step(action)` returning a sequence of
// integers (optionally `name`, `observation_size`, `action_names`,
// `render()`, and snapshots: `snapshot()` and `restore(value)`).
// Every call takes the GIL itself, so the runner may run with the GIL
// released. What the Python object returns is checked here, where the type
// is known: a non-integer element, a value outside int32, or an observation
// whose length is not observation_size is an EnvironmentContractError
// naming the method, the step and the position. An exception the Python
// code raises is kept (take_raised_python_error) while the runner reports
// it as an environment failure with its episode, step and actions; the
// binding then raises the Python exception itself, that context added as a
// note, so the caller sees their own ZeroDivisionError, not a ContractError.
#pragma once

#include <nanobind/nanobind.h>

#include <memory>
#include <optional>
#include <string>

#include "plots/environment.h"

namespace plots::python {

// An instance's `name` when it is a non-empty str, else its class's name:
// what a demonstration recorded on a Python environment carries.
std::string python_name(const nanobind::handle& instance);

// The exception the last Python environment (or agent) call on this thread
// raised, if any, handed over (and forgotten) once. Needs the GIL.
std::optional<nanobind::python_error> take_raised_python_error();

// Keeps a copy of `error` for take_raised_python_error().
void keep_python_error(const nanobind::python_error& error);

// Forgets, when it goes out of scope, the exception a Python call kept for
// take_raised_python_error(), for calls whose runs report such an exception
// as a result (a failed check, a benchmark record's error) instead of
// raising it: a copy left in a thread's storage would hold its traceback
// until the thread ends, and a Python thread's end is too late to release
// it (the process aborts). Declare it before releasing the GIL: it is
// destroyed holding it.
class ForgettingKeptPythonError {
 public:
  ForgettingKeptPythonError() = default;
  ForgettingKeptPythonError(const ForgettingKeptPythonError&) = delete;
  ForgettingKeptPythonError& operator=(const ForgettingKeptPythonError&) = delete;
  ~ForgettingKeptPythonError() { take_raised_python_error(); }
};

// Calls `call` (which calls into Python), keeping a copy of the exception
// it raises before letting it go on.
template <class Call>
auto keeping_python_error(Call call) {
  try {
    return call();
  } catch (nanobind::python_error& error) {
    keep_python_error(error);
    throw;
  }
}

// How a Python environment is made. A class (or any callable that is not an
// environment itself) is called for each fresh instance, as the runner's
// factory contract asks; an instance is shared by every "instance" the
// runner makes, which then relies on reset() alone.
class PythonEnvironmentSource {
 public:
  // Reads num_actions and the observation size (observation_size, or the
  // length of a first reset()). Throws EnvironmentContractError naming
  // `label` when the object lacks them. Needs the GIL.
  PythonEnvironmentSource(nanobind::object object, std::string label);
  // Drops the Python reference under the GIL, wherever it is destroyed.
  ~PythonEnvironmentSource();
  PythonEnvironmentSource(const PythonEnvironmentSource&) = delete;
  PythonEnvironmentSource& operator=(const PythonEnvironmentSource&) = delete;

  // A factory for the runner; holds a shared reference to this source.
  static EnvironmentFactory factory(std::shared_ptr<PythonEnvironmentSource> source);

  // True for an object with reset and step; false for a class or callable
  // that makes one.
  static bool is_environment(const nanobind::handle& object);

  // How errors name it: the quoted name.
  const std::string& label() const { return label_; }
  // The environment's name, which a demonstration recorded on it carries:
  // an instance's `name` (a str), else its class's name. set_name gives
  // another (the caller's environment_name=).
  const std::string& name() const { return name_; }
  void set_name(std::string name);
  // True when every "instance" is the one object given (it relies on reset()).
  bool shares_instance() const { return shared_instance_; }
  // True when the environment offers snapshots: methods snapshot() (any
  // picklable value that captures the state) and restore(value).
  bool offers_snapshots() const { return snapshots_; }
  int num_actions() const { return num_actions_; }
  std::size_t observation_size() const { return observation_size_; }
  // Drops the Python object (needs the GIL); instances made after it throw
  // EnvironmentContractError. For a registry entry at interpreter exit.
  void release() { object_.reset(); }

 private:
  friend class PythonEnvironment;
  nanobind::object make_instance() const;  // needs the GIL

  nanobind::object object_;
  bool shared_instance_ = false;
  bool snapshots_ = false;
  std::string label_;
  std::string name_;
  int num_actions_ = 0;
  std::size_t observation_size_ = 0;
};

// One instance as a plots::Environment.
class PythonEnvironment final : public Environment {
 public:
  explicit PythonEnvironment(std::shared_ptr<PythonEnvironmentSource> source);
  ~PythonEnvironment() override;

  int num_actions() const override { return source_->num_actions(); }
  std::string action_name(Action action) const override;
  std::size_t observation_size() const override { return source_->observation_size(); }
  Observation reset() override;
  std::string render() const override;
  // snapshot()'s value, pickled into the runner's words (its length first),
  // so that any instance can restore it and nothing is kept on the side.
  bool supports_snapshots() const override { return source_->offers_snapshots(); }
  void save_state(std::vector<std::int64_t>& words) const override;
  void restore_state(const std::int64_t* words, std::size_t count) override;

 protected:
  Observation apply(Action action) override;

 private:
  std::shared_ptr<PythonEnvironmentSource> source_;
  nanobind::object instance_;
  std::size_t steps_since_reset_ = 0;
};

// A Python sequence of integers as an observation; `what` ("step(2) after 3
// steps") names it in the EnvironmentContractError for a bad element or
// length (`expected_size` 0: any length).
Observation observation_from_python(const nanobind::handle& sequence, std::size_t expected_size,
                                    const std::string& what);

}  // namespace plots::python

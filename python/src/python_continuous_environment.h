// A continuous environment written in Python, seen by the C++
// ContinuousEpisodeRunner as a plots::ContinuousEnvironment: the
// counterpart of python_environment.h for real actions in a box and real
// observations. The Python object has
//   action_lower, action_upper   sequences of floats, the action box
//   reset() -> sequence of floats
//   step(action) -> sequence of floats   action: a list of floats in the box
// and optionally `name`, `observation_dimension` and `action_names`
// (plots.GymnasiumEnvironment gives a Gymnasium environment with a Box
// action space this shape). As for discrete ones, a class or factory is
// called for each fresh instance and an instance is shared, relying on
// reset(); every call takes the GIL; what Python returns is checked here (a
// non-number, a length other than the observation dimension is an
// EnvironmentContractError naming the call and the step); an exception the
// Python code raises is kept for take_raised_python_error().
#pragma once

#include <nanobind/nanobind.h>

#include <memory>
#include <optional>
#include <string>

#include "plots/continuous/registry.h"

namespace plots::python {

class PythonContinuousSource {
 public:
  // Reads the action box and the observation dimension (observation_dimension,
  // or the length of a first reset()). Throws EnvironmentContractError naming
  // the environment when they are missing or malformed. Needs the GIL.
  explicit PythonContinuousSource(nanobind::object object);
  ~PythonContinuousSource();
  PythonContinuousSource(const PythonContinuousSource&) = delete;
  PythonContinuousSource& operator=(const PythonContinuousSource&) = delete;

  static ContinuousEnvironmentFactory factory(std::shared_ptr<PythonContinuousSource> source);

  // The name a demonstration recorded on it carries: `name` (a str), else
  // its class's; set_name gives another (the caller's environment_name=).
  const std::string& name() const { return name_; }
  void set_name(std::string name);
  const std::string& label() const { return label_; }
  bool shares_instance() const { return shared_instance_; }
  const ActionBounds& bounds() const { return bounds_; }
  std::size_t observation_dimension() const { return observation_dimension_; }
  // Drops the Python object (at interpreter exit, for an entry registered by
  // name); an instance made after it is an Error saying so. Needs the GIL.
  void release() { object_.reset(); }

 private:
  friend class PythonContinuousEnvironment;
  nanobind::object make_instance() const;  // needs the GIL

  nanobind::object object_;
  bool shared_instance_ = false;
  std::string name_;
  std::string label_;
  ActionBounds bounds_;
  std::size_t observation_dimension_ = 0;
};

class PythonContinuousEnvironment final : public ContinuousEnvironment {
 public:
  explicit PythonContinuousEnvironment(std::shared_ptr<PythonContinuousSource> source);
  ~PythonContinuousEnvironment() override;

  ActionBounds action_bounds() const override { return source_->bounds(); }
  std::string action_component_name(std::size_t index) const override;
  std::size_t observation_dimension() const override { return source_->observation_dimension(); }
  ContinuousObservation reset() override;

 protected:
  ContinuousObservation apply(const ContinuousAction& action) override;

 private:
  std::shared_ptr<PythonContinuousSource> source_;
  nanobind::object instance_;
  std::size_t steps_since_reset_ = 0;
};

// The continuous environment a Python argument names: a registered spec
// (str), or an environment written in Python (an instance, a class or a
// factory of the shape above).
struct ResolvedContinuousEnvironment {
  std::optional<ContinuousEnvironmentChoice> registered;  // empty for a Python environment
  std::shared_ptr<PythonContinuousSource> python_source;
  ContinuousEnvironmentFactory make;
  std::string name;  // what a demonstration for it carries
};

ResolvedContinuousEnvironment resolve_continuous_environment(const nanobind::handle& environment,
                                                             const std::optional<std::string>& name = std::nullopt);

// The demonstration a continuous run uses: `demo` (a
// ContinuousDemonstration, or a file path), or the registered environment's
// own; one recorded in another environment is refused, naming both.
ContinuousDemonstration resolve_continuous_demo(const ResolvedContinuousEnvironment& environment,
                                                const nanobind::handle& demo);

}  // namespace plots::python

// Environments from Python: the registered ones to step by hand
// (plots.Environment, plots.ContinuousEnvironment; the Gymnasium
// environments wrap them), and how the argument of learn(), check() and
// record_demonstration() chooses the environment a run uses.
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace plots::python {

RegisteredEnvironment::RegisteredEnvironment(const std::string& spec)
    : choice_(module_registry().choose_environment(spec)), environment_(choice_.make()) {}

std::vector<std::string> RegisteredEnvironment::action_names() const {
  std::vector<std::string> names;
  for (Action a = 0; a < environment_->num_actions(); ++a) names.push_back(environment_->action_name(a));
  return names;
}

std::vector<double> to_vector(const Eigen::VectorXd& values) { return {values.data(), values.data() + values.size()}; }

Eigen::VectorXd to_eigen(const std::vector<double>& values) {
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

ContinuousEnvironmentChoice continuous_choice(const std::string& spec) {
  return continuous_section(module_registry()).choose_environment(spec);
}

std::optional<std::string> spec_of(const nb::handle& environment) {
  if (nb::isinstance<nb::str>(environment)) return nb::cast<std::string>(environment);
  if (nb::isinstance<RegisteredEnvironment>(environment)) return nb::cast<RegisteredEnvironment&>(environment).spec();
  if (nb::hasattr(environment, "plots_spec")) return nb::cast<std::string>(environment.attr("plots_spec"));
  return std::nullopt;
}

namespace {

// How errors name a Python environment before an instance is made: its
// `name` (a str), else its class's name.
std::string python_label(const nb::handle& environment) {
  if (nb::hasattr(environment, "name")) {
    nb::object name = environment.attr("name");
    if (nb::isinstance<nb::str>(name) && nb::len(name) > 0) return "'" + nb::cast<std::string>(name) + "'";
  }
  nb::handle type = PyType_Check(environment.ptr()) ? environment : nb::handle(environment.type());
  if (nb::hasattr(type, "__name__")) return "'" + nb::cast<std::string>(type.attr("__name__")) + "'";
  return "'" + nb::cast<std::string>(nb::repr(environment)) + "'";
}

class RegisteredContinuousEnvironment {
 public:
  explicit RegisteredContinuousEnvironment(const std::string& spec)
      : choice_(continuous_choice(spec)), environment_(choice_.make()) {}

  const std::string& name() const { return choice_.name; }
  std::string spec() const { return choice_.spec(); }
  std::vector<double> action_lower() const { return to_vector(environment_->action_bounds().lower); }
  std::vector<double> action_upper() const { return to_vector(environment_->action_bounds().upper); }
  std::vector<std::string> action_names() const {
    std::vector<std::string> names;
    for (std::size_t i = 0; i < environment_->action_dimension(); ++i) names.push_back(environment_->action_component_name(i));
    return names;
  }
  std::size_t observation_dimension() const { return environment_->observation_dimension(); }
  std::vector<double> reset() { return to_vector(environment_->reset()); }
  std::vector<double> step(const std::vector<double>& action) { return to_vector(environment_->step(to_eigen(action))); }
  std::string render() const { return environment_->render(); }
  ContinuousDemonstration demonstration() const { return choice_.demo(); }

 private:
  ContinuousEnvironmentChoice choice_;
  std::unique_ptr<ContinuousEnvironment> environment_;
};

}  // namespace

ResolvedEnvironment resolve_environment(const nb::handle& environment, const std::optional<std::string>& name) {
  if (name && name->empty()) throw InputError("environment_name: empty; name the environment or leave it out");
  ResolvedEnvironment resolved;
  if (auto spec = spec_of(environment)) {
    resolved.registered = module_registry().choose_environment(*spec);
    resolved.make = resolved.registered->make;
    resolved.name = name ? *name : resolved.registered->name;
    return resolved;
  }
  resolved.python_source =
      std::make_shared<PythonEnvironmentSource>(nb::borrow<nb::object>(environment), python_label(environment));
  if (name) resolved.python_source->set_name(*name);
  resolved.name = resolved.python_source->name();
  resolved.make = PythonEnvironmentSource::factory(resolved.python_source);
  return resolved;
}

void init_environments(nb::module_& m) {
  nb::class_<RegisteredEnvironment>(m, "Environment",
                                    "A registered discrete environment, chosen by a spec NAME or "
                                    "NAME(key=value,...). Stepping it is not a learning run.")
      .def(nb::init<const std::string&>(), "spec"_a)
      .def_prop_ro("name", &RegisteredEnvironment::name)
      .def_prop_ro("spec", &RegisteredEnvironment::spec, "The canonical spec.")
      .def_prop_ro("num_actions", &RegisteredEnvironment::num_actions)
      .def_prop_ro("observation_size", &RegisteredEnvironment::observation_size)
      .def_prop_ro("action_names", &RegisteredEnvironment::action_names)
      .def("reset", &RegisteredEnvironment::reset, "Restores the initial state; returns the initial observation.")
      .def("step", &RegisteredEnvironment::step, "action"_a,
           "Applies one action; returns the next observation. Raises ActionOutOfRange outside 0..num_actions-1.")
      .def("render", &RegisteredEnvironment::render, "A text picture of the current state.")
      .def("demonstration", &RegisteredEnvironment::demonstration, "The demonstration runs on this spec use.");

  nb::class_<RegisteredContinuousEnvironment>(m, "ContinuousEnvironment",
                                              "A registered continuous environment (real actions in a box), chosen "
                                              "by a spec NAME or NAME(key=value,...).")
      .def(nb::init<const std::string&>(), "name"_a)
      .def_prop_ro("name", &RegisteredContinuousEnvironment::name)
      .def_prop_ro("spec", &RegisteredContinuousEnvironment::spec)
      .def_prop_ro("action_lower", &RegisteredContinuousEnvironment::action_lower)
      .def_prop_ro("action_upper", &RegisteredContinuousEnvironment::action_upper)
      .def_prop_ro("action_names", &RegisteredContinuousEnvironment::action_names)
      .def_prop_ro("observation_dimension", &RegisteredContinuousEnvironment::observation_dimension)
      .def("reset", &RegisteredContinuousEnvironment::reset)
      .def("step", &RegisteredContinuousEnvironment::step, "action"_a,
           "Applies one action (a point of the box); raises ActionOutOfRange outside it.")
      .def("render", &RegisteredContinuousEnvironment::render)
      .def("demonstration", &RegisteredContinuousEnvironment::demonstration, "The demonstration runs on this spec use.");
}

}  // namespace plots::python

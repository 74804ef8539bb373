// What the topic files of plots._core share. The module is bound one topic
// per file, each with its init_* function that module.cpp calls in order:
//   errors.cpp          plots.Error and its kinds, the exception translator
//   registry.cpp        the registry and plugins (environments(), agent_info() ...)
//   environments.cpp    plots.Environment, plots.ContinuousEnvironment, and
//                       how a Python argument chooses an environment
//   demonstrations.cpp  plots.Demonstration, recording, the demo a run uses
//   conformance.cpp     plots.check and the environment contract's reports
//   learning.cpp        plots.learn, StopToken, the results
//   benchmark.cpp       the engine under plots.bench
//   python_continuous_environment.cpp
//                       continuous environments written in Python (Gymnasium
//                       Box actions), recording a demonstration on one
//   agent_testing.cpp   plots.testing: the agent contract and learning targets
// Conventions kept from the library: errors arrive as the library's
// exception types; learning runs with the GIL released; episodes and steps
// are counted by the C++ EpisodeRunner alone, also for an environment
// written in Python.
#pragma once

#include <nanobind/nanobind.h>

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "plots/continuous/registry.h"
#include "plots/demonstration.h"
#include "plots/parameters.h"
#include "plots/registry.h"
#include "python_environment.h"

namespace plots::python {

void init_errors(nanobind::module_& m);
void init_registry(nanobind::module_& m);
void init_environments(nanobind::module_& m);
void init_demonstrations(nanobind::module_& m);
void init_conformance(nanobind::module_& m);
void init_learning(nanobind::module_& m);
void init_benchmark(nanobind::module_& m);
void init_python_continuous(nanobind::module_& m);
void init_agent_testing(nanobind::module_& m);

// --- registry.cpp ---

// The module's registry: the built-in entries of both libraries, plus every
// plugin load_plugin() added. Plugins are loaded under the GIL; runs read it.
Registry& module_registry();
nanobind::dict parameters_to_python(const Parameters& parameters);
// An AgentFamily by its Python name ('plan_search', 'model_based',
// 'policy_gradient', 'other'); InputError naming `what` otherwise.
AgentFamily agent_family_of(const std::string& text, const std::string& what);
// True for an environment plots.register_environment registered (written
// in Python): the contract asks no rendering of it, as of any Python one.
bool registered_from_python(const std::string& environment);
// True when the spec names a registered continuous environment.
bool is_continuous_environment(const std::string& spec);

// --- environments.cpp ---

// A registered discrete environment, for Python to step (the Gymnasium
// environments wrap it). Steps here are the user's, not a learning run's.
class RegisteredEnvironment {
 public:
  explicit RegisteredEnvironment(const std::string& spec);

  const std::string& name() const { return choice_.name; }
  std::string spec() const { return choice_.spec(); }
  int num_actions() const { return environment_->num_actions(); }
  std::size_t observation_size() const { return environment_->observation_size(); }
  std::vector<std::string> action_names() const;
  Observation reset() { return environment_->reset(); }
  Observation step(Action action) { return environment_->step(action); }
  std::string render() const { return environment_->render(); }
  Demonstration demonstration() const { return choice_.demo(); }
  const EnvironmentChoice& choice() const { return choice_; }

 private:
  EnvironmentChoice choice_;
  std::unique_ptr<Environment> environment_;
};

// The environment a Python argument names: a spec string, a
// RegisteredEnvironment, an object carrying `plots_spec` (the Gymnasium
// environments), or an environment written in Python.
struct ResolvedEnvironment {
  std::optional<EnvironmentChoice> registered;  // empty for a Python environment
  std::shared_ptr<PythonEnvironmentSource> python_source;
  EnvironmentFactory make;
  // The name a demonstration for it carries: the registered name, or the
  // Python environment's (PythonEnvironmentSource::name), or the caller's
  // environment_name.
  std::string name;
};

// The registered spec a Python argument stands for, if it stands for one.
std::optional<std::string> spec_of(const nanobind::handle& environment);
// `name`: the caller's environment_name= (refused empty), in place of the
// environment's own name.
ResolvedEnvironment resolve_environment(const nanobind::handle& environment,
                                        const std::optional<std::string>& name = std::nullopt);

// The registered continuous environment a spec NAME or NAME(key=value,...)
// chooses (ContinuousSection::choose_environment).
ContinuousEnvironmentChoice continuous_choice(const std::string& spec);

std::vector<double> to_vector(const Eigen::VectorXd& values);
Eigen::VectorXd to_eigen(const std::vector<double>& values);

// A list of real vectors (a continuous demo's observations, a plan) as rows.
template <class Vectors>
std::vector<std::vector<double>> to_rows(const Vectors& vectors) {
  std::vector<std::vector<double>> rows;
  for (const auto& vector : vectors) rows.push_back(to_vector(vector));
  return rows;
}

// --- demonstrations.cpp ---

// The demonstration a run uses: `demo` (a Demonstration, or a file path), or
// the registered environment's own. A demo recorded in another environment
// (its field 'environment' is not the environment's name) is refused, as
// plots-run refuses it.
Demonstration resolve_demo(const ResolvedEnvironment& environment, const nanobind::handle& demo);

// --- conformance.cpp ---

// Raises ContractError naming the failed check when a Python environment
// breaks the contract the runner relies on: first that the same actions give
// the same observations (the error names the step that diverged and calls it
// nondeterminism), then the library's checks (a reset that restores the
// state, observation lengths, the demo fits). An exception the Python code
// raises is raised as itself.
void check_python_environment(const ResolvedEnvironment& environment, const Demonstration& demo);

}  // namespace plots::python

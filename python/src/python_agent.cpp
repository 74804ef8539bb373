#include "python_agent.h"

#include <nanobind/stl/map.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <utility>

#include "python_environment.h"

namespace nb = nanobind;

namespace plots::python {

namespace {

nb::list observation_list(const Observation& observation) {
  nb::list list;
  for (std::int32_t value : observation) list.append(value);
  return list;
}

}  // namespace

PythonAgent::PythonAgent(nb::object agent) : agent_(std::move(agent)) {
  if (PyType_Check(agent_.ptr()) || !nb::hasattr(agent_, "propose")) {
    if (!PyCallable_Check(agent_.ptr())) {
      throw InputError("agent: " + nb::cast<std::string>(nb::repr(agent_)) +
                       " is neither an agent spec, an agent (with start, begin_episode, propose, observe) nor a "
                       "class or callable that makes one");
    }
    agent_ = agent_();
  }
  for (const char* method : {"start", "begin_episode", "propose", "observe"}) {
    if (!nb::hasattr(agent_, method)) {
      throw InputError("agent: " + nb::cast<std::string>(nb::repr(agent_)) + " has no method " + method +
                       "(); a Python agent has start, begin_episode, propose and observe");
    }
  }
  nb::object name = nb::getattr(agent_, "name", nb::none());
  name_ = nb::isinstance<nb::str>(name) && nb::len(name) > 0
              ? nb::cast<std::string>(name)
              : nb::cast<std::string>(nb::handle(agent_.type()).attr("__name__"));
}

PythonAgent::~PythonAgent() {
  nb::gil_scoped_acquire gil;
  agent_.reset();
  random_.reset();
}

void PythonAgent::start(const Task& task) {
  nb::gil_scoped_acquire gil;
  keeping_python_error([&] {
    nb::dict info;
    info["num_actions"] = task.num_actions;
    info["action_names"] = task.action_names;
    info["horizon"] = task.horizon;
    info["sketch"] = task.structure.sketch;
    info["alignment"] = task.structure.alignment;
    info["environment"] = task.environment;
    nb::list demonstration;
    for (const Observation& observation : task.demonstration) demonstration.append(observation_list(observation));
    info["demonstration"] = demonstration;
    agent_.attr("start")(info);
  });
}

bool PythonAgent::begin_episode() {
  nb::gil_scoped_acquire gil;
  return keeping_python_error([&] { return nb::cast<bool>(agent_.attr("begin_episode")()); });
}

Action PythonAgent::propose(std::size_t step, const Observation& observation, Rng& rng) {
  nb::gil_scoped_acquire gil;
  return keeping_python_error([&] {
    if (!random_.is_valid()) random_ = nb::module_::import_("random").attr("Random")(rng());
    nb::object action = agent_.attr("propose")(step, observation_list(observation), random_);
    if (PyBool_Check(action.ptr()) || !PyIndex_Check(action.ptr())) {
      throw EnvironmentContractError("python agent '" + name_ + "': propose() at step " + std::to_string(step) +
                                     " returned " + nb::cast<std::string>(nb::repr(action)) + ", not an action");
    }
    return nb::cast<Action>(nb::steal(PyNumber_Index(action.ptr())));
  });
}

void PythonAgent::observe(std::size_t step, Action action, const Observation& next, bool matched) {
  nb::gil_scoped_acquire gil;
  keeping_python_error([&] { agent_.attr("observe")(step, action, observation_list(next), matched); });
}

std::size_t PythonAgent::repeated_steps() {
  nb::gil_scoped_acquire gil;
  if (!nb::hasattr(agent_, "repeated_steps")) return 0;
  return keeping_python_error([&] { return nb::cast<std::size_t>(agent_.attr("repeated_steps")()); });
}

AgentStats PythonAgent::stats() const {
  nb::gil_scoped_acquire gil;
  if (!nb::hasattr(agent_, "stats")) return {};
  return nb::cast<AgentStats>(agent_.attr("stats")());
}

}  // namespace plots::python

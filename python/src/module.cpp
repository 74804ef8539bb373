// plots._core: the C++ library bound to Python with nanobind, one topic per
// file (bindings.h lists them). The Python package (python/plots/__init__.py)
// re-exports it and adds what is Python's own (the Gymnasium environments,
// sweeps over a concurrent.futures executor).
#include <nanobind/nanobind.h>
#include <nanobind/stl/string.h>

#include "bindings.h"
#include "plots/version.h"

NB_MODULE(_core, m) {
  using namespace plots::python;
  m.doc() = "The plots C++ library (procedure learning from observation) bound with nanobind.";
  m.attr("__version__") = plots::version();
  m.attr("git_commit") = plots::git_commit();

  init_errors(m);
  init_registry(m);
  init_demonstrations(m);
  init_environments(m);
  init_learning(m);
  init_conformance(m);
  init_benchmark(m);
  init_python_continuous(m);
  init_agent_testing(m);
}

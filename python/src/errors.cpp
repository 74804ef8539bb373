// plots.Error and its kinds: each is a plots.Error and the Python built-in
// its kind of failure is (plots.InputError is also a ValueError,
// plots.ActionOutOfRange an IndexError), and the translator that raises them
// for the library's exceptions.
#include <string>
#include <vector>

#include "bindings.h"
#include "plots/errors.h"

namespace nb = nanobind;

namespace plots::python {

namespace {

// Exception types, made once at import.
PyObject* g_error = nullptr;
PyObject* g_input_error = nullptr;
PyObject* g_contract_error = nullptr;
PyObject* g_action_out_of_range = nullptr;

PyObject* new_exception(nb::module_& module, const char* name, std::vector<PyObject*> bases, const char* doc) {
  nb::list base_list;
  for (PyObject* base : bases) base_list.append(nb::handle(base));
  const std::string qualified = std::string("plots.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, nb::tuple(base_list).ptr(), nullptr);
  if (!type) throw nb::python_error();
  module.attr(name) = nb::handle(type);
  return type;
}

}  // namespace

void init_errors(nb::module_& m) {
  g_error = new_exception(m, "Error", {PyExc_RuntimeError}, "Base of every plots exception.");
  g_input_error = new_exception(m, "InputError", {g_error, PyExc_ValueError},
                                "Bad input: a malformed file, a demonstration that does not fit, an unknown name.");
  g_contract_error = new_exception(m, "ContractError", {g_error},
                                   "An environment broke its contract (not deterministic, a reset that leaks state, "
                                   "an observation of the wrong length).");
  g_action_out_of_range = new_exception(m, "ActionOutOfRange", {g_error, PyExc_IndexError},
                                        "An action outside the environment's range.");
  nb::register_exception_translator([](const std::exception_ptr& exception, void*) {
    try {
      std::rethrow_exception(exception);
    } catch (const InputError& error) {
      PyErr_SetString(g_input_error, error.what());
    } catch (const EnvironmentContractError& error) {
      PyErr_SetString(g_contract_error, error.what());
    } catch (const ActionOutOfRange& error) {
      PyErr_SetString(g_action_out_of_range, error.what());
    } catch (const Error& error) {
      PyErr_SetString(g_error, error.what());
    }
  });
}

}  // namespace plots::python

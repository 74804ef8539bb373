# The extension module plots._core: nanobind bindings over the same
# libraries the tools use. scikit-build-core builds it for `pip install .`
# (pyproject.toml at the repository root); the pure-Python part of the
# package (the Gymnasium environments, plots.bench over an executor) is in
# python/plots/.
find_package(Python 3.9 COMPONENTS Interpreter Development.Module QUIET)
if(NOT Python_FOUND)
  message(FATAL_ERROR "the Python package needs Python 3.9 or later with its headers, which CMake did not find.\n"
    "Install the Debian package python3-dev:\n  sudo apt-get install python3-dev\n"
    "or run scripts/setup.sh.")
endif()
# A build requirement of pyproject.toml: pip installs it (scripts/setup_python.sh
# puts it in .venv for builds without build isolation).
find_package(nanobind CONFIG REQUIRED)

nanobind_add_module(plots_python NB_STATIC
  src/module.cpp
  src/errors.cpp
  src/registry.cpp
  src/environments.cpp
  src/demonstrations.cpp
  src/conformance.cpp
  src/learning.cpp
  src/benchmark.cpp
  src/python_environment.cpp
  src/python_agent.cpp
  src/python_continuous_environment.cpp
  src/agent_testing.cpp)
set_target_properties(plots_python PROPERTIES OUTPUT_NAME _core)
target_include_directories(plots_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(plots_python PRIVATE plots::plots plots::continuous plots::testing)
# The libraries sit beside the module in site-packages/plots/.
set_target_properties(plots_python PROPERTIES INSTALL_RPATH "$ORIGIN")
install(TARGETS plots_python LIBRARY DESTINATION plots)

# Type stubs for editors, generated from the built module so that they
# always match it (docstrings and signatures included).
nanobind_add_stub(plots_python_stub
  MODULE _core
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/_core.pyi
  PYTHON_PATH $<TARGET_FILE_DIR:plots_python>
  DEPENDS plots_python)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_core.pyi DESTINATION plots)

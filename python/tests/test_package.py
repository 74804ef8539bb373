"""What the installed package holds besides the module: type stubs that
match it, the py.typed marker, docstrings; and what building it needs."""

import inspect
import pathlib
import re
import shutil
import subprocess
import typing

import pytest

import plots
from conftest import REPOSITORY

try:
    import tomllib
except ImportError:  # Python < 3.11
    tomllib = pytest.importorskip("tomli")


def test_type_stubs_are_installed_beside_the_module_and_cover_its_api():
    package = pathlib.Path(plots._core.__file__).parent
    assert (package / "py.typed").exists()
    stubs = (package / "_core.pyi").read_text()
    for name in ("learn", "bench_jobs", "record_demonstration", "load_demonstration", "check"):
        assert re.search(rf"^def {name}\(", stubs, re.MULTILINE), name
    for name in ("LearnResult", "Demonstration", "Environment", "StopToken", "ContinuousLearnResult"):
        assert re.search(rf"^class {name}\b", stubs, re.MULTILINE), name
    # The engine returns what its kind gives, not `object`.
    assert re.search(r"^def learn\(.*\) -> LearnResult:", stubs, re.MULTILINE)
    assert re.search(r"^def learn_continuous\(.*\) -> ContinuousLearnResult:", stubs, re.MULTILINE)


def test_the_public_functions_say_their_defaults_and_types():
    learn = inspect.signature(plots.learn)
    assert learn.parameters["agent"].default is None and "plots.default_agent(demo)" in plots.learn.__doc__
    assert learn.parameters["seed"].default == 1 and learn.parameters["max_episodes"].default == 100000
    assert typing.get_type_hints(plots.check)["return"] is plots.ConformanceReport
    # The overloads: a continuous environment gives a ContinuousLearnResult,
    # any other a LearnResult; the continuous names are the registry's.
    overloads = typing.get_overloads(plots._api.learn) if hasattr(typing, "get_overloads") else []
    if overloads:
        returns = [typing.get_type_hints(o)["return"] for o in overloads]
        assert returns == [plots.ContinuousLearnResult] * 3 + [plots.LearnResult]
        literal = typing.get_type_hints(overloads[0])["environment"]
        # (Built in: another test module of the session may have registered
        # a continuous environment from Python, which no annotation names.)
        from_python = {entry[1] for entry in plots.registration.registrations()}
        assert list(typing.get_args(literal)) == [name for name in plots.continuous_environments()
                                                  if name not in from_python]
        # The third: a continuous demonstration (a Gymnasium environment
        # with Box actions, or a Python one with real actions).
        assert typing.get_type_hints(overloads[2])["demo"] is plots.ContinuousDemonstration
        # A demonstration recorded with tolerance= is a continuous one.
        records = typing.get_overloads(plots._api.record_demonstration)
        assert [typing.get_type_hints(o)["return"] for o in records] == [plots.Demonstration,
                                                                         plots.ContinuousDemonstration]
    assert isinstance(plots.__version__, str) and plots.__version__ == plots._core.__version__
    for name in ("Error", "InputError", "ContractError", "ActionOutOfRange"):
        assert name in plots.__all__ and issubclass(getattr(plots, name), Exception)


def test_every_public_name_has_a_docstring():
    missing = [name for name in plots.__all__
               if not isinstance(getattr(plots, name), (str, int)) and not (getattr(plots, name).__doc__ or "").strip()]
    assert missing == []


def configure(tmp_path, *options):
    """Configures this CMake project in a scratch tree with the wheel's
    options (pyproject.toml's) and `options`; the run, output merged."""
    cmake = shutil.which("cmake")
    if cmake is None:
        pytest.skip("cmake is not on PATH")
    wheel_options = [f"-D{name}={value}" for name, value in
                     tomllib.loads((REPOSITORY / "pyproject.toml").read_text())["tool"]["scikit-build"]["cmake"]
                     ["define"].items() if name != "PLOTS_BUILD_PYTHON"]
    return subprocess.run([cmake, "-S", str(REPOSITORY), "-B", str(tmp_path / "tree"), *wheel_options, *options],
                          capture_output=True, text=True)


def test_the_wheels_build_needs_no_tool_dependency(tmp_path):
    # As if CLI11 and Google Benchmark were not installed: the libraries the
    # wheel holds still configure.
    run = configure(tmp_path, "-DCMAKE_DISABLE_FIND_PACKAGE_CLI11=ON", "-DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON",
                    "-DCMAKE_DISABLE_FIND_PACKAGE_Catch2=ON")
    assert run.returncode == 0, run.stdout + run.stderr


def test_a_missing_library_names_its_debian_package_and_the_setup_script(tmp_path):
    run = configure(tmp_path, "-DCMAKE_DISABLE_FIND_PACKAGE_NLopt=ON")
    assert run.returncode != 0
    message = " ".join((run.stdout + run.stderr).split())
    assert "plots needs NLopt" in message
    assert "sudo apt-get install libnlopt-cxx-dev" in message and "scripts/setup.sh" in message
    # Not CMake's own message about package configuration files.
    assert "NLoptConfig.cmake" not in message

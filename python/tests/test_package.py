"""What the installed package holds besides the module: type stubs that
match it, the py.typed marker, docstrings."""

import inspect
import pathlib
import re
import typing

import plots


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
    assert learn.parameters["agent"].default is None and "None means 'sketch'" in plots.learn.__doc__
    assert learn.parameters["seed"].default == 1 and learn.parameters["max_episodes"].default == 100000
    assert typing.get_type_hints(plots.check)["return"] is plots.ConformanceReport
    # The overloads: a continuous environment gives a ContinuousLearnResult,
    # any other a LearnResult; the continuous names are the registry's.
    overloads = typing.get_overloads(plots._api.learn) if hasattr(typing, "get_overloads") else []
    if overloads:
        returns = [typing.get_type_hints(o)["return"] for o in overloads]
        assert returns == [plots.ContinuousLearnResult] * 3 + [plots.LearnResult]
        literal = typing.get_type_hints(overloads[0])["environment"]
        assert list(typing.get_args(literal)) == plots.continuous_environments()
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

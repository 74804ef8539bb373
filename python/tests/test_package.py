"""What the installed package holds besides the module: type stubs that
match it, the py.typed marker, docstrings."""

import pathlib
import re

import plots


def test_type_stubs_are_installed_beside_the_module_and_cover_its_api():
    package = pathlib.Path(plots._core.__file__).parent
    assert (package / "py.typed").exists()
    stubs = (package / "_core.pyi").read_text()
    for name in ("learn", "bench_jobs", "record_demonstration", "load_demonstration", "check"):
        assert re.search(rf"^def {name}\(", stubs, re.MULTILINE), name
    for name in ("LearnResult", "Demonstration", "Environment", "StopToken", "ContinuousLearnResult"):
        assert re.search(rf"^class {name}\b", stubs, re.MULTILINE), name
    # The signature carries the keyword arguments and their defaults.
    learn = re.search(r"^def learn\((.*?)\) ->", stubs, re.MULTILINE | re.DOTALL).group(1)
    assert "max_episodes: int = 100000" in learn and "seed: int = 1" in learn


def test_every_public_name_has_a_docstring():
    missing = [name for name in plots.__all__
               if not isinstance(getattr(plots, name), (str, int)) and not (getattr(plots, name).__doc__ or "").strip()]
    assert missing == []

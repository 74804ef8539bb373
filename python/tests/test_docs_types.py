"""The Python in docs/python.md type-checks against the installed package's
stubs (mypy, which scripts/setup_python.sh installs into .venv): the
documented calls are the typed API's, e.g. plots.learn(...) -> LearnResult."""

import importlib.util
import re
import subprocess
import sys

import pytest

from conftest import REPOSITORY


def test_the_documented_code_type_checks(tmp_path):
    if importlib.util.find_spec("mypy") is None:
        pytest.skip("mypy is not installed here (scripts/setup_python.sh installs it into .venv)")
    blocks = re.findall(r"```python\n(.*?)```", (REPOSITORY / "docs" / "python.md").read_text(), re.DOTALL)
    assert len(blocks) >= 6
    code = tmp_path / "documented.py"
    code.write_text("\n".join(blocks))
    # Not from the repository: mypy must see the installed package, stubs and all.
    checked = subprocess.run([sys.executable, "-m", "mypy", "--ignore-missing-imports", "--no-incremental",
                              "--cache-dir", str(tmp_path / "cache"), str(code)],
                             capture_output=True, text=True, cwd=tmp_path)
    assert checked.returncode == 0, checked.stdout + checked.stderr


def test_mypy_sees_the_result_types(tmp_path):
    if importlib.util.find_spec("mypy") is None:
        pytest.skip("mypy is not installed here (scripts/setup_python.sh installs it into .venv)")
    code = tmp_path / "wrong.py"
    code.write_text("import plots\n"
                    "names: list[str] = plots.learn('island').plan_names\n"
                    "arm = plots.learn('arm')\n"
                    "reveal_type(arm)\n"
                    "wrong: int = plots.learn('island').plan_names\n")
    checked = subprocess.run([sys.executable, "-m", "mypy", "--no-incremental", "--cache-dir", str(tmp_path / "cache"),
                              str(code)], capture_output=True, text=True, cwd=tmp_path)
    assert "ContinuousLearnResult" in checked.stdout
    errors = [line for line in checked.stdout.splitlines() if ": error:" in line]
    assert len(errors) == 1 and "wrong.py:5:" in errors[0], checked.stdout


def test_mypy_sees_the_types_of_registration_testing_and_continuous_recording(tmp_path):
    if importlib.util.find_spec("mypy") is None:
        pytest.skip("mypy is not installed here (scripts/setup_python.sh installs it into .venv)")
    code = tmp_path / "wrong.py"
    code.write_text("import plots, plots.testing\n"
                    "verdicts: list[plots.testing.Verdict] = plots.testing.learns_within('island', ['other'], 9)\n"
                    "report: plots.ConformanceReport = plots.testing.check_agent('bps')\n"
                    "demo: plots.ContinuousDemonstration = plots.record_demonstration('Pendulum-v1', plan=[[1.0]],\n"
                    "                                                                tolerance=0.1)\n"
                    "table: str = plots.bench_table(plots.bench(['island'], ['bps']))\n"
                    "plots.register_agent('mine', object, reads=3)\n")
    checked = subprocess.run([sys.executable, "-m", "mypy", "--no-incremental", "--cache-dir", str(tmp_path / "cache"),
                              str(code)], capture_output=True, text=True, cwd=tmp_path)
    errors = [line for line in checked.stdout.splitlines() if ": error:" in line]
    assert len(errors) == 1 and "wrong.py:7:" in errors[0] and "reads" in errors[0], checked.stdout

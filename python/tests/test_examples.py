"""The Python examples under examples/python/, run as a user runs them."""

import importlib.util
import json
import subprocess
import sys

import pytest

import plots

from conftest import REPOSITORY


def test_ppo_on_gem_trains_and_reports():
    if importlib.util.find_spec("stable_baselines3") is None or importlib.util.find_spec("torch") is None:
        pytest.skip("Stable-Baselines3 and torch are not installed here: `scripts/setup_python.sh --with-sb3` "
                    "makes .venv-sb3 with them, and scripts/test.sh then runs these tests there too")
    example = REPOSITORY / "examples" / "python" / "ppo_gem.py"
    run = subprocess.run([sys.executable, str(example), "--timesteps", "512"], capture_output=True, text=True,
                         timeout=600)
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    horizon = plots.demonstration("gem").horizon
    assert report["timesteps"] == 512 and report["horizon"] == horizon
    # PPO's 512 steps (two rollouts of n_steps=256) were episodes of the
    # Gymnasium environment, each of 1 to H steps, the last maybe cut short.
    assert 512 / horizon <= report["ppo_episodes"] <= 512 + 1
    assert 0 <= report["ppo_matched_prefix"] <= report["horizon"]
    assert report["ppo_matched_prefix"] == int(report["ppo_matched_prefix"])
    assert 0 <= report["random_mean_matched_prefix"] < report["horizon"]
    assert report["bps_learned"] and report["bps_episodes"] >= 1

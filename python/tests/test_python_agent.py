"""Agents written in Python: the C++ EpisodeRunner drives them and counts
the episodes, as for the built-in agents (examples/python/python_agent.py)."""

import importlib.util
import json
import subprocess
import sys

import pytest

import plots
from conftest import CORRIDOR_BLOCKS, REPOSITORY, Corridor

EXAMPLE = REPOSITORY / "examples" / "python" / "python_agent.py"


def example_module():
    spec = importlib.util.spec_from_file_location("python_agent_example", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class Counting:
    """Wraps an agent, counting the episodes it was asked to begin."""

    def __init__(self, inner):
        self.inner, self.begun = inner, 0

    def __getattr__(self, name):
        return getattr(self.inner, name)

    def begin_episode(self):
        self.begun += 1
        return self.inner.begin_episode()


def test_a_python_agent_learns_island_and_the_runner_counts_its_episodes():
    agent = Counting(example_module().DepthFirst())
    result = plots.learn("island", agent=agent, seed=1)
    assert result.learned and result.agent == "python-dfs"
    assert result.episodes == agent.begun
    # The plan is verified by the runner: it reproduces the demonstration.
    env = plots.Environment("island")
    assert [env.reset()] + [env.step(a) for a in result.plan] == plots.demonstration("island").observations
    # Its randomness comes from the rng the seed seeds.
    again = plots.learn("island", agent=example_module().DepthFirst, seed=1)
    other = [plots.learn("island", agent=example_module().DepthFirst, seed=s).episodes for s in range(2, 6)]
    assert again.episodes == result.episodes and len(set(other + [result.episodes])) > 1


def test_a_python_agent_on_a_python_environment_and_its_no_plan_verdict():
    demo = plots.record_demonstration(Corridor, blocks=CORRIDOR_BLOCKS)
    assert plots.learn(Corridor, agent=example_module().DepthFirst, demo=demo, seed=2).plan == [2, 2, 0, 0, 2]
    impossible = plots.Demonstration("corridor", [[0], [3]])
    result = plots.learn(Corridor, agent=example_module().DepthFirst, demo=impossible, seed=1)
    assert result.outcome == "no_plan_exists" and result.episodes == 3


def test_python_agent_errors():
    class Raising:
        def start(self, task):
            assert task["horizon"] == plots.demonstration("island").horizon and "demonstration" in task

        def begin_episode(self):
            return True

        def propose(self, step, observation, rng):
            raise ZeroDivisionError("the agent divided by zero")

        def observe(self, step, action, next_observation, matched):
            pass

    with pytest.raises(ZeroDivisionError, match="agent divided"):
        plots.learn("island", agent=Raising)

    class Texting(Raising):
        def propose(self, step, observation, rng):
            return "left"

    with pytest.raises(plots.ContractError, match="propose\\(\\) at step 0 returned 'left', not an action"):
        plots.learn("island", agent=Texting)

    class Lazy:
        def propose(self, step, observation, rng):
            return 0

    with pytest.raises(plots.InputError, match="has no method start"):
        plots.learn("island", agent=Lazy)
    with pytest.raises(plots.InputError, match="continuous environment takes a registered agent spec"):
        plots.learn("arm", agent=Lazy)


@pytest.mark.parametrize("processes", [0, 2], ids=["engine", "process-pool"])
def test_the_example_registers_its_agent_and_benchmarks_it_against_bps(processes):
    run = subprocess.run([sys.executable, str(EXAMPLE), "--seeds", "3", "--processes", str(processes)],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    line = json.loads(run.stdout)
    assert line["seeds"] == 3 and line["learned"] == {"python-dfs": 3, "bps": 3}
    # The registered agent's runs are those of the agent given directly, and
    # bps's those of plots.learn, seed by seed (on a process pool too, where
    # each worker re-created the registration).
    dfs = [plots.learn("island", agent=example_module().DepthFirst, seed=seed).episodes for seed in (1, 2, 3)]
    bps = [plots.learn("island", agent="bps", seed=seed).episodes for seed in (1, 2, 3)]
    assert line["mean_episodes"] == {"python-dfs": sum(dfs) / 3, "bps": sum(bps) / 3}

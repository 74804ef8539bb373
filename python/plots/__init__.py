"""plots: procedure learning from observation (PLOTS, Mu, Goel and Brunskill, AAMAS 2019).

The C++ library bound to Python (plots._core), with what is Python's own:

- ``plots.learn(env, agent=None, demo=..., seed=..., max_episodes=...)``
  learns a plan that reproduces a demonstration, on a registered environment
  (by spec, ``"island"`` or ``"chain(horizon=9,actions=3)"``), on any
  Gymnasium environment with Discrete actions, or Box actions for the
  continuous agents (an id, an instance or a factory: ``plots.gymnasium_env``), or on an environment written in Python
  (``num_actions``, ``reset()``, ``step(a)`` returning a sequence of
  integers), which the C++ runner drives and checks. With no agent named it
  uses plots-run's default for the demo, ``plots.default_agent(demo)``.
- ``plots.record_demonstration(env, plan=... | blocks=... | policy=...)``
  records one, from an expert's actions or an expert callable.
- ``agent=`` takes a registered agent spec or an agent written in Python
  (start, begin_episode, propose, observe), run by the same C++ runner.
- Gymnasium environments ``plots/Island-v0`` and the others, registered on
  import when gymnasium is installed (``plots.gym``).
- ``plots.bench(...)`` runs the library's benchmark engine, on its own
  threads or on any ``concurrent.futures.Executor`` (``plots.sweep``).
- ``plots.register_agent(name, factory, reads=...)`` and
  ``plots.register_environment(name, factory, demo=...)`` give a Python
  component a name every engine knows (``plots.registration``).
- ``plots.testing``: the agent contract checks and learning targets of the
  C++ test kit, for agents written in Python.

docs/python.md describes the whole API.
"""

import importlib.util
from typing import TYPE_CHECKING

from . import _core, testing
from ._api import check, learn, record_demonstration
from ._core import (
    ConformanceCheck,
    ConformanceReport,
    ContinuousDemonstration,
    ContinuousEnvironment,
    ContinuousLearnResult,
    Demonstration,
    Environment,
    LearnResult,
    StopToken,
    agent_info,
    agents,
    continuous_agents,
    continuous_environments,
    default_agent,
    demonstration,
    environment_info,
    environments,
    git_commit,
    load_demonstration,
    loaded_plugins,
    save_demonstration,
)
from .gymnasium_env import GymnasiumEnvironment
from .registration import register_agent, register_environment
from .sweep import BenchInterrupted, bench, bench_table

# The exception types are made by the extension module at import (each a
# plots.Error and the built-in its kind of failure is); these declarations
# are what type checkers see of them.
if TYPE_CHECKING:
    class Error(RuntimeError):
        """Base of every plots exception."""

    class InputError(Error, ValueError):
        """Bad input: a malformed file, a demonstration that does not fit, an unknown name, a bad argument."""

    class ContractError(Error):
        """An environment broke its contract (not deterministic, a reset that leaks state, an observation of
        the wrong length)."""

    class ActionOutOfRange(Error, IndexError):
        """An action outside the environment's range."""
else:
    from ._core import ActionOutOfRange, ContractError, Error, InputError

__version__: str = _core.__version__

__all__ = [
    "ActionOutOfRange",
    "BenchInterrupted",
    "ConformanceCheck",
    "ConformanceReport",
    "ContinuousDemonstration",
    "ContinuousEnvironment",
    "ContinuousLearnResult",
    "ContractError",
    "Demonstration",
    "Environment",
    "Error",
    "GymnasiumEnvironment",
    "InputError",
    "LearnResult",
    "StopToken",
    "__version__",
    "agent_info",
    "agents",
    "bench",
    "bench_table",
    "check",
    "continuous_agents",
    "continuous_environments",
    "default_agent",
    "demonstration",
    "environment_info",
    "environments",
    "git_commit",
    "learn",
    "load_demonstration",
    "load_plugin",
    "loaded_plugins",
    "record_demonstration",
    "register_agent",
    "register_environment",
    "save_demonstration",
    "testing",
]


def load_plugin(path: str) -> str:
    """Loads a plots plugin (a shared library built with PLOTS_PLUGIN) and
    registers its environments, with Gymnasium too when it is installed.
    Returns the path loaded. Raises InputError for a file that is not a
    plugin of this ABI version or a name that is already taken."""
    loaded = _core.load_plugin(str(path))
    if _gym is not None:
        _gym.register_environments()
    return loaded


# Gymnasium is optional: without it plots has no Gymnasium environments.
if importlib.util.find_spec("gymnasium") is not None:
    from . import gym as _gym

    _gym.register_environments()
else:
    _gym = None

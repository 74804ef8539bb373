"""plots: procedure learning from observation (PLOTS, Mu, Goel and Brunskill, AAMAS 2019).

The C++ library bound to Python (plots._core), with what is Python's own:

- ``plots.learn(env, agent="sketch", demo=..., seed=..., max_episodes=...)``
  learns a plan that reproduces a demonstration, on a registered environment
  (by spec, ``"island"`` or ``"chain(horizon=9,actions=3)"``) or on an
  environment written in Python (``num_actions``, ``reset()``, ``step(a)``
  returning a sequence of integers), which the C++ runner drives and checks.
- Gymnasium environments ``plots/Island-v0`` and the others, registered on
  import when gymnasium is installed (``plots.gym``).
- ``plots.bench(...)`` runs the library's benchmark engine, on its own
  threads or on any ``concurrent.futures.Executor`` (``plots.sweep``).

docs/python.md describes the whole API.
"""

import importlib.util

from . import _core
from ._core import (
    ActionOutOfRange,
    ConformanceCheck,
    ConformanceReport,
    ContinuousDemonstration,
    ContinuousEnvironment,
    ContinuousLearnResult,
    ContractError,
    Demonstration,
    Environment,
    Error,
    InputError,
    LearnResult,
    StopToken,
    __version__,
    agent_info,
    agents,
    check,
    continuous_agents,
    continuous_environments,
    demonstration,
    environment_info,
    environments,
    git_commit,
    learn,
    load_demonstration,
    loaded_plugins,
    record_demonstration,
    save_demonstration,
)
from .sweep import bench

__all__ = [
    "ActionOutOfRange",
    "ConformanceCheck",
    "ConformanceReport",
    "ContinuousDemonstration",
    "ContinuousEnvironment",
    "ContinuousLearnResult",
    "ContractError",
    "Demonstration",
    "Environment",
    "Error",
    "InputError",
    "LearnResult",
    "StopToken",
    "agent_info",
    "agents",
    "bench",
    "check",
    "continuous_agents",
    "continuous_environments",
    "demonstration",
    "environment_info",
    "environments",
    "git_commit",
    "learn",
    "load_demonstration",
    "load_plugin",
    "loaded_plugins",
    "record_demonstration",
    "save_demonstration",
]


def load_plugin(path):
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

"""Components written in Python, registered by name.

``plots.register_agent(name, factory, reads=...)`` and
``plots.register_environment(name, factory, demo=...)`` add entries to the
registry every engine of plots reads, so the name then works wherever a
built-in one does: ``plots.learn(env, agent=name)``, ``plots.bench`` (its
threads and every executor), ``gymnasium.make("plots/Name-v0")`` and
``plots.check(name)``.

The rule for executors: a worker in another process re-creates the
registration from (name, factory, reads or demo), which plots.bench sends it
with every job; the factory travels by pickle, so for a process pool or MPI
it must be importable by name (a class or function defined at the top level
of a module, not a lambda or a function defined inside another; Dask's
cloudpickle also takes those). plots.bench refuses a factory that does not
pickle, before anything runs, naming it.
"""

import atexit
import importlib.util
import pickle
from typing import Any, Callable, List, Tuple, Union

from . import _core

# The information levels an agent may read, each adding to the one before
# (the registry's DemonstrationUse, whose names the engine checks).
READS = ("observations", "sketch", "alignment")

# The registry outlives the interpreter: the Python objects its entries
# hold are released while the interpreter still runs.
atexit.register(_core.release_python_entries)

# What was registered in this process, in order: (kind, name, factory,
# reads or demo, description), what a worker needs to register the same.
_registrations: List[Tuple[str, str, Any, Any, str]] = []


def _check_description(description):
    if not isinstance(description, str):
        raise _core.InputError(f"description: {description!r} is not a string")


def register_agent(name: str, factory: Callable[[], Any], reads: str = "observations", *,
                   family: str = "other", description: str = "") -> None:
    """Registers an agent written in Python (the protocol of plots.learn's
    `agent=`: start, begin_episode, propose, observe) as `name`. `factory`
    makes a fresh agent for each run (a class, or a function). `reads` is
    what the agent reads of the demonstration: 'observations' (every agent
    sees them), 'sketch' or 'alignment'; benchmarks compare agents of one
    level, and a demonstration without the sketch (alignment) it reads makes
    the pair not applicable. `family`: the kind of learner it is
    ('plan_search', 'model_based', 'policy_gradient' or 'other'), which
    plots.testing.learns_within holds to a family's budgets. Raises
    plots.InputError for a name that is taken or is not a spec name, a reads
    that is not a level, a family that is not one, or a factory that is not
    callable."""
    if not isinstance(name, str):
        raise _core.InputError(f"name: {name!r} is not a string")
    _check_description(description)
    _core.register_agent(name, factory, reads, family, description)
    _registrations.append(("agent", name, factory, (reads, family), description))


def register_environment(name: str, factory: Any,
                         demo: Union[_core.Demonstration, _core.ContinuousDemonstration, str], *,
                         description: str = "") -> None:
    """Registers an environment written in Python (num_actions, reset(),
    step(action); or a Gymnasium environment: an id, a factory, a
    plots.GymnasiumEnvironment) as `name`, with `demo` (a plots.Demonstration or a
    file) as its demonstration, whose `environment` must be `name` (record
    it with environment_name=name). A continuous one (action_lower,
    action_upper, reset(), step(action) over floats; or a Gymnasium
    environment with Box actions) takes a plots.ContinuousDemonstration (or
    its file) and is then a continuous environment by name: plots.learn with
    'cobyla' or 'cobyla-sketch' and plots.continuous_environments() list it.
    `factory` makes a fresh instance for each
    run (an instance is shared and relies on reset()). The environment must
    fit the demonstration (checked now). With gymnasium installed,
    plots/Name-v0 is registered too. Raises plots.InputError for a name that
    is taken or is not a spec name, or a demo of another environment or of
    the other kind."""
    if not isinstance(name, str):
        raise _core.InputError(f"name: {name!r} is not a string")
    _check_description(description)
    from ._api import _choose  # the environment argument's rule, Gymnasium environments included
    chosen = _choose(factory)
    if isinstance(chosen.core, str):
        raise _core.InputError(f"environment '{name}': register_environment takes an environment written in Python; "
                               f"'{chosen.core}' is registered already")
    kind, demo_type, load = (("continuous", _core.ContinuousDemonstration, _core.ContinuousDemonstration.load)
                             if chosen.continuous else ("discrete", _core.Demonstration, _core.load_demonstration))
    if isinstance(demo, demo_type):
        loaded = demo
    elif isinstance(demo, (_core.Demonstration, _core.ContinuousDemonstration)):
        raise _core.InputError(f"demo: a {type(demo).__name__} for the {kind} environment '{name}', which takes a "
                               f"plots.{demo_type.__name__}")
    elif isinstance(demo, str) or hasattr(demo, "__fspath__"):
        loaded = load(str(demo))
    else:
        raise _core.InputError(f"demo: expected a plots.{demo_type.__name__} or a file path, got {demo!r}")
    if chosen.continuous:
        _core.register_continuous_environment(name, chosen.core, loaded, description)
    else:
        _core.register_environment(name, chosen.core, loaded, description)
    _registrations.append(("environment", name, factory, loaded, description))
    if importlib.util.find_spec("gymnasium") is not None:
        from . import gym
        gym.register_environments()


def registrations() -> Tuple[Tuple[str, str, Any, Any, str], ...]:
    """Everything registered from Python in this process, in order."""
    return tuple(_registrations)


def ensure_registered(entries) -> None:
    """In a worker: registers each of `entries` (what registrations() gave
    in the process that sent the job) that this process does not have."""
    for kind, name, factory, extra, description in entries:
        if kind == "agent":
            if name not in _core.agents():
                reads, family = extra
                register_agent(name, factory, reads, family=family, description=description)
        elif name not in _core.environments() and name not in _core.continuous_environments():
            register_environment(name, factory, extra, description=description)


def check_picklable(entries) -> None:
    """Raises InputError naming the first registered factory that does not
    pickle: a worker of a process pool could not re-create it."""
    for kind, name, factory, _, _ in entries:
        try:
            pickle.dumps(factory)
        except Exception as error:  # noqa: BLE001 - any pickling failure means the same
            raise _core.InputError(
                f"{kind} '{name}': its factory {factory!r} does not pickle ({error}), so a worker process cannot "
                "re-create it: register a class or function defined at the top level of an importable module") \
                from None

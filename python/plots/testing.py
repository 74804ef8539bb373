"""The checks plots holds its own agents to, for agents written in Python.

The C++ test kit (plots/testing.h, plots::testing) from Python:

- ``check_agent(agent, environment="island", ...)``: the agent contract,
  what every agent must do whatever it learns: the same seed gives the same
  run; telling the runner which steps it repeats changes no count; it reads
  the demonstrated observations only if it refuses to run without them; it
  refuses a demonstration that lacks what it needs; it never reports that no
  plan exists for a demonstration that has one. Returns a
  plots.ConformanceReport (each check named, like plots.check's).
- ``learns_within(environment, families, budget, ...)``: a learning target:
  every registered agent of the families (a Python agent registered with
  ``plots.register_agent(..., family=...)`` included) learns the
  environment within the budget on each seed, its plan verified by the
  runner. Returns one plots.testing.Verdict per run.

In a pytest test: ``assert report.passed, report.text()`` and
``assert all(v.passed for v in verdicts), [v.description for v in verdicts]``.
"""

from typing import Any, List, NamedTuple, Optional, Sequence

from . import _core
from ._api import DemoArgument, EnvironmentArgument, _check_count, _choose, _demo_argument
from ._core import ConformanceReport, LearnResult
from .registration import READS

__all__ = ["Verdict", "agent_contract_check_names", "check_agent", "learns_within", "FAMILIES"]

# The kinds of learner a target holds to a budget (the registry's AgentFamily).
FAMILIES = ("plan_search", "model_based", "policy_gradient", "other")


class Verdict(NamedTuple):
    """One run a learning target made: whether it learned within the budget,
    why not (`problem`), and the run's result."""

    environment: str
    agent: str
    seed: int
    passed: bool
    problem: str
    description: str
    result: LearnResult


def agent_contract_check_names() -> List[str]:
    """The names of the agent contract checks, in the order check_agent
    reports them."""
    return list(_core.agent_contract_check_names())


def check_agent(agent: Any, environment: EnvironmentArgument = "island", demo: DemoArgument = None, *,
                reads: Optional[str] = None, seed: int = 1, max_episodes: int = 2000) -> ConformanceReport:
    """Runs the agent contract checks of `agent` on `environment` (anything
    plots.learn takes; the demonstration must be one the environment
    reproduces: its registered one by default, or `demo`).

    agent: a registered agent's spec (its entry says what it needs), or an
    agent written in Python as its class or a factory (each check runs a
    fresh one); `reads` then says what it needs of the demonstration
    ('observations', the default, 'sketch' or 'alignment'), as
    plots.register_agent's. seed, max_episodes: each run's (the checks
    compare runs with each other, so the agent need not learn within it).
    Never raises for a misbehaving agent: an exception is the failed check,
    named."""
    _check_count("seed", seed, 0)
    _check_count("max_episodes", max_episodes, 1)
    if isinstance(agent, str):
        if reads is not None:
            raise _core.InputError("reads: a registered agent's entry says what it reads; give reads= only for an "
                                   "agent written in Python")
        if not agent.strip():
            raise _core.InputError(f"agent: {agent!r} is not an agent spec")
    level = "observations" if reads is None else reads
    if level not in READS:
        raise _core.InputError(f"reads: {reads!r} is not one of {', '.join(map(repr, READS))}")
    chosen = _choose(environment)
    if chosen.continuous:
        raise _core.InputError("check_agent: holds discrete agents to their contract; the environment is continuous")
    return _core.check_agent(agent, chosen.core, _demo_argument(demo, chosen), level != "observations",
                             level == "alignment", seed, max_episodes)


def learns_within(environment: str, families: Sequence[str], budget: int, *, seeds: Sequence[int] = (1, 2, 3),
                  exclude: Sequence[str] = ()) -> List[Verdict]:
    """Runs every registered discrete agent of one of `families` whose needs
    the environment's demonstration meets, on each seed, and says of each run
    whether it learned `environment` (a registered spec) within `budget`
    episodes. `exclude`: agents of those families left out (say why beside
    the call). Raises plots.InputError for an unknown environment or family,
    or a target that matches no agent."""
    if not isinstance(environment, str):
        raise _core.InputError(f"environment: {environment!r} is not a registered spec (register a Python "
                               "environment with plots.register_environment first)")
    if isinstance(families, str):
        families = [families]
    for family in families:
        if family not in FAMILIES:
            raise _core.InputError(f"families: {family!r} is not one of {', '.join(map(repr, FAMILIES))}")
    _check_count("budget", budget, 1)
    for seed in seeds:
        _check_count("seeds", seed, 0)
    if isinstance(exclude, str):
        exclude = [exclude]
    verdicts = _core.learns_within(environment, list(families), budget, list(seeds), list(exclude))
    return [Verdict(**verdict) for verdict in verdicts]

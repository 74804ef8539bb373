"""plots.learn, plots.record_demonstration and plots.check: the arguments
checked (plots.InputError naming the bad one), the environment chosen (a
registered spec, a plots Gymnasium environment, any Gymnasium environment,
or one written in Python), then the C++ engines of plots._core."""

import os
from typing import Any, Callable, Dict, List, Literal, Optional, Sequence, Tuple, Union, overload

from . import _core
from ._core import ConformanceReport, ContinuousDemonstration, ContinuousLearnResult, Demonstration, LearnResult
from .gymnasium_env import GymnasiumEnvironment, is_gymnasium_class, is_gymnasium_environment, is_gymnasium_id

# What `environment` may be: a registered spec or a Gymnasium id (str), a
# plots.Environment, a Gymnasium environment or a factory of one, or an
# environment written in Python (a class, a factory or an instance).
EnvironmentArgument = Any
DemoArgument = Union[Demonstration, str, "os.PathLike[str]", None]

# A continuous run's agent when none is named, as plots-run's. A discrete
# run with none named gets the C++ default for its demo (plots.default_agent,
# the function plots-run calls), which the engine chooses once the demo is
# read.


def _check_count(name, value, least):
    if isinstance(value, bool) or not isinstance(value, int):
        raise _core.InputError(f"{name}: {value!r} is not an integer")
    if value < least:
        raise _core.InputError(f"{name}: {value} is less than {least}")
    if value >= 2**64:
        raise _core.InputError(f"{name}: {value} does not fit in 64 bits")


def _check_name(name, value):
    if value is None:
        return
    if not isinstance(value, str):
        raise _core.InputError(f"{name}: {value!r} is not a string")
    if not value.strip():
        raise _core.InputError(f"{name}: empty; name the environment or leave it out")


def _registered_name(spec):
    return spec.split("(", 1)[0].strip()


def _is_registered(spec):
    name = _registered_name(spec)
    return name in _core.environments() or name in _core.continuous_environments()


class _Chosen:
    """What an `environment` argument chose: `core` is what the engines of
    plots._core take (a spec, or a Python environment or its factory);
    `default_demo` the demonstration a plots Gymnasium environment carries;
    `episode` makes an instance to drive from Python (an expert policy)."""

    def __init__(self, core, continuous=False, default_demo=None, episode=None):
        self.core = core
        self.continuous = continuous
        self.default_demo = default_demo
        self.episode = episode


def _registered(spec, default_demo=None):
    continuous = _core.is_continuous_environment(spec)
    if continuous:
        episode = lambda: _core.ContinuousEnvironment(spec)  # noqa: E731
    else:
        episode = lambda: _core.Environment(spec)  # noqa: E731
    return _Chosen(spec, continuous=continuous, default_demo=default_demo, episode=episode)


def _of_plots_gymnasium(unwrapped):
    """A plots Gymnasium environment runs on its spec, with its demonstration."""
    return _registered(unwrapped.plots_spec, getattr(unwrapped, "demonstration", None))


def _choose(environment):
    if environment is None:
        raise _core.InputError("environment: None; give a registered spec ('island'), a Gymnasium id or "
                               "environment, or an environment written in Python")
    if isinstance(environment, str):
        if not environment.strip():
            raise _core.InputError("environment: an empty spec")
        if not _is_registered(environment) and is_gymnasium_id(environment):
            environment = GymnasiumEnvironment(environment)
        else:
            return _registered(environment)  # an unknown name is the registry's InputError
    if isinstance(environment, (_core.Environment,)):
        return _registered(environment.spec)
    if isinstance(environment, _core.ContinuousEnvironment):
        return _registered(environment.spec)
    if is_gymnasium_environment(environment):
        if hasattr(environment.unwrapped, "plots_spec"):
            return _of_plots_gymnasium(environment.unwrapped)
        environment = GymnasiumEnvironment(environment)
    elif is_gymnasium_class(environment):
        environment = GymnasiumEnvironment(environment)
    elif hasattr(environment, "plots_spec"):
        return _registered(environment.plots_spec, getattr(environment, "demonstration", None))
    if isinstance(environment, GymnasiumEnvironment):
        if hasattr(environment.unwrapped, "plots_spec"):
            return _of_plots_gymnasium(environment.unwrapped)
        return _Chosen(environment.environment(), continuous=environment.continuous, episode=environment.episode)
    is_instance = not isinstance(environment, type) and hasattr(environment, "reset") and hasattr(environment, "step")
    if is_instance:
        return _Chosen(environment, continuous=_has_action_box(environment), episode=lambda: environment)
    if not callable(environment):
        raise _core.InputError(f"environment: {environment!r} is neither a spec, a Gymnasium environment, nor an "
                               "environment written in Python (num_actions, reset(), step(action); or "
                               "action_lower, action_upper, reset(), step(action) for real actions)")
    if isinstance(environment, type):
        # A class: its attributes say the kind, else an instance does.
        declares = hasattr(environment, "num_actions") or _has_action_box(environment)
        probe = environment if declares else environment()
    else:
        probe = environment()
    if not isinstance(environment, type) and is_gymnasium_environment(probe):
        # A factory of Gymnasium environments.
        gymnasium_environment = GymnasiumEnvironment(environment)
        return _Chosen(gymnasium_environment.environment(), continuous=gymnasium_environment.continuous,
                       episode=gymnasium_environment.episode)
    return _Chosen(environment, continuous=_has_action_box(probe), episode=environment)


def _has_action_box(environment):
    """A Python environment with real actions declares their box."""
    return hasattr(environment, "action_lower") and hasattr(environment, "action_upper")


def _demo_argument(demo, chosen):
    if demo is None:
        return chosen.default_demo
    if isinstance(demo, (Demonstration, ContinuousDemonstration, str)):
        return demo
    if isinstance(demo, os.PathLike):
        return os.fspath(demo)
    raise _core.InputError(f"demo: expected a plots.Demonstration or a file path, got {demo!r}")


# The continuous environments by name (a test keeps the list equal to
# plots.continuous_environments()), a continuous demonstration (a Gymnasium
# environment with Box actions, or a Python one with real actions), then
# the rest.
@overload
def learn(environment: Literal["arm"], agent: Optional[str] = None, demo: Union[ContinuousDemonstration, str, None] = None,
          seed: int = 1, max_episodes: int = 100000, check: bool = True, record_curve: bool = False,
          tolerance: Optional[float] = None, stop: Optional[_core.StopToken] = None,
          progress: Optional[Callable[[Dict[str, Any]], Any]] = None,
          environment_name: Optional[str] = None) -> ContinuousLearnResult: ...

@overload
def learn(environment: _core.ContinuousEnvironment, agent: Optional[str] = None,
          demo: Union[ContinuousDemonstration, str, None] = None, seed: int = 1, max_episodes: int = 100000,
          check: bool = True, record_curve: bool = False, tolerance: Optional[float] = None,
          stop: Optional[_core.StopToken] = None, progress: Optional[Callable[[Dict[str, Any]], Any]] = None,
          environment_name: Optional[str] = None) -> ContinuousLearnResult: ...

@overload
def learn(environment: EnvironmentArgument, agent: Optional[str] = None, *, demo: ContinuousDemonstration,
          seed: int = 1, max_episodes: int = 100000, check: bool = True, record_curve: bool = False,
          tolerance: Optional[float] = None, stop: Optional[_core.StopToken] = None,
          progress: Optional[Callable[[Dict[str, Any]], Any]] = None,
          environment_name: Optional[str] = None) -> ContinuousLearnResult: ...

@overload
def learn(environment: EnvironmentArgument, agent: Union[str, object, None] = None, demo: DemoArgument = None,
          seed: int = 1, max_episodes: int = 100000, check: bool = True, record_curve: bool = False,
          tolerance: Optional[float] = None, stop: Optional[_core.StopToken] = None,
          progress: Optional[Callable[[Dict[str, Any]], Any]] = None,
          environment_name: Optional[str] = None) -> LearnResult: ...


def learn(environment, agent=None, demo=None, seed=1, max_episodes=100000, check=True, record_curve=False,
          tolerance=None, stop=None, progress=None, environment_name=None):
    """Learns a plan that reproduces the demonstration; returns the run's
    result (a plots.LearnResult; a plots.ContinuousLearnResult for a
    continuous environment such as 'arm').

    environment: a registered spec ('island', 'chain(horizon=9,actions=3)');
    a plots.Environment; a plots Gymnasium environment, wrapped or not (its
    spec and demonstration are used: the run is the C++ runner's); any
    Gymnasium environment with Discrete actions: an id, an instance (wrapped
    or not), a factory, or a plots.GymnasiumEnvironment (reset seed, encoder,
    keyword arguments for gymnasium.make); or an environment written in
    Python: a class (called for each fresh instance), a factory, or an
    instance with num_actions, reset() and step(action) returning a sequence
    of integers (optionally name, observation_size, action_names, render()).
    Continuous: a Gymnasium environment with a Box action space, or a
    Python environment with action_lower, action_upper (the action box),
    reset() and step(action) over sequences of floats; it learns with a
    continuous agent (by default cobyla-sketch, or cobyla when the demo has
    no sketch with an alignment) from a
    plots.ContinuousDemonstration (plots.record_demonstration with
    tolerance=) and returns a plots.ContinuousLearnResult.
    agent: a registered agent spec; None means the default plots-run uses
    for the demonstration, plots.default_agent(demo): 'sketch' when it has
    a sketch, 'nosketch' when it has observations only (for a continuous
    environment 'cobyla-sketch' with a sketch and its alignment, 'cobyla'
    without); or an agent written in Python (an instance,
    or a class or factory that makes one) with start(task),
    begin_episode() -> bool, propose(step, observation, rng) -> action and
    observe(step, action, next_observation, matched), which the same C++
    runner drives and counts (docs/python.md, "Agents written in Python").
    demo: a plots.Demonstration or a file; by default the registered
    environment's (or a plots Gymnasium environment's own). A demo recorded
    in another environment (its 'environment' is not the environment's
    name) is refused.
    seed: the agent's seed (>= 0). max_episodes: the budget (>= 1).
    check: on an environment written in Python (or a Gymnasium one), first
    check that the same actions give the same observations and the rest of
    the environment contract (ContractError naming what failed).
    record_curve: keep matched_per_episode. tolerance: a continuous demo's,
    overridden. stop: a plots.StopToken another thread may set. progress:
    called about every 100 ms with a dict of episodes, steps,
    longest_matched, horizon, wall_seconds; an exception it raises stops the
    run and is raised. environment_name: the name of a Python environment, in
    place of its own.

    Learning runs with the GIL released; Ctrl-C stops it and raises
    KeyboardInterrupt. An exception the environment's Python code raises
    reaches the caller as itself."""
    chosen = _choose(environment)
    if isinstance(agent, str) and not agent.strip():
        raise _core.InputError(f"agent: {agent!r} is not an agent spec")
    _check_count("seed", seed, 0)
    _check_count("max_episodes", max_episodes, 1)
    _check_name("environment_name", environment_name)
    if stop is not None and not isinstance(stop, _core.StopToken):
        raise _core.InputError(f"stop: {stop!r} is not a plots.StopToken")
    if progress is not None and not callable(progress):
        raise _core.InputError(f"progress: {progress!r} is not callable")
    demo = _demo_argument(demo, chosen)
    if chosen.continuous:
        if agent is not None and not isinstance(agent, str):
            raise _core.InputError(f"agent: {agent!r}: a continuous environment takes a registered agent spec")
        if tolerance is not None and (isinstance(tolerance, bool) or not isinstance(tolerance, (int, float))):
            raise _core.InputError(f"tolerance: {tolerance!r} is not a number")
        return _core.learn_continuous(chosen.core, agent or "", demo,
                                      None if tolerance is None else float(tolerance), seed, max_episodes,
                                      bool(record_curve), stop, progress, environment_name)
    if tolerance is not None:
        raise _core.InputError("tolerance: only continuous environments match within a tolerance")
    return _core.learn(chosen.core, agent, demo, seed, max_episodes, bool(check), bool(record_curve), stop, progress,
                       environment_name)


_Action = int
_Blocks = Sequence[Tuple[str, Sequence[_Action]]]
_Policy = Callable[[Any], Union[_Action, Tuple[str, _Action], None]]
_RealAction = Union[float, Sequence[float]]
_RealBlocks = Sequence[Tuple[str, Sequence[_RealAction]]]
_RealPolicy = Callable[[Any], Union[_RealAction, Tuple[str, _RealAction], None]]

# How long an expert policy may run when nothing ends its episode.
_POLICY_STEP_LIMIT = 100000


def _as_action(value):
    """A discrete action, or None for what is not one."""
    if isinstance(value, bool) or not hasattr(value, "__index__"):
        return None
    return int(value)


def _as_real_action(value):
    """A continuous action as a list of floats (a number is a box of one
    component), or None for what is not one."""
    import numpy as np
    try:
        values = np.asarray(value, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        return None
    if values.size == 0 or isinstance(value, (bool, str, bytes)):
        return None
    return values.tolist()


def _record_continuous(chosen, plan, blocks, policy, max_steps, tolerance, environment_name, sketch, alignment):
    if tolerance is None:
        raise _core.InputError("tolerance: a continuous demonstration needs one: the l2 distance within which a "
                               "step counts as reproduced (give tolerance=)")
    if isinstance(tolerance, bool) or not isinstance(tolerance, (int, float)):
        raise _core.InputError(f"tolerance: {tolerance!r} is not a number")

    def actions_of(what, sequence):
        actions = []
        for t, value in enumerate(sequence):
            action = _as_real_action(value)
            if action is None:
                raise _core.InputError(f"{what}: action {t} is {value!r}, not a vector of numbers")
            actions.append(action)
        return actions

    seen = None
    if policy is not None:
        if not callable(policy):
            raise _core.InputError(f"policy: {policy!r} is not callable")
        actions, blocks, seen = _policy_blocks(chosen, policy, max_steps, _as_real_action)
        if not actions:
            raise _core.InputError("policy: it ended the demonstration before its first action")
        plan = actions if blocks is None else None
    if plan is not None:
        demo = _core.record_continuous_demonstration(chosen.core, actions_of("plan", plan), None, float(tolerance),
                                                     environment_name, None if sketch is None else list(sketch),
                                                     None if alignment is None else list(alignment))
    else:
        demo = _core.record_continuous_demonstration(
            chosen.core, None, [(label, actions_of(f"blocks['{label}']", actions)) for label, actions in blocks],
            float(tolerance), environment_name, None, None)
    if seen is not None:
        _check_policy_run(seen, demo.observations, actions)
    return demo


def _check_policy_run(seen, recorded, actions):
    """A policy's run and the replay of its actions must see the same
    observations: otherwise the environment is not deterministic."""
    for t, (observed, replayed) in enumerate(zip(seen, recorded)):
        if list(observed) != list(replayed):
            where = "reset()" if t == 0 else f"step {t - 1} (action {actions[t - 1]})"
            raise _core.ContractError(f"the environment is not deterministic: {where} gave {list(observed)} while the "
                                      f"policy ran and {list(replayed)} when its actions were replayed")


def _policy_blocks(chosen, policy, max_steps, as_action=_as_action):
    """Runs `policy` from reset() on an instance of the environment and
    returns its actions as labelled blocks (or as one plan, when the policy
    gives bare actions) and the observations it saw, encoded."""
    episode = chosen.episode()
    limit = _POLICY_STEP_LIMIT if max_steps is None else max_steps
    seen = [list(episode.reset())]
    actions, labels = [], []
    labelled = None
    while len(actions) < limit and not getattr(episode, "ended", False):
        observation = getattr(episode, "raw", seen[-1])
        chosen_action = policy(observation)
        if chosen_action is None:
            break
        # (label, action); a continuous action may itself be a tuple.
        is_labelled = isinstance(chosen_action, tuple) and bool(chosen_action) and isinstance(chosen_action[0], str)
        if labelled is None:
            labelled = is_labelled
        if is_labelled != labelled:
            raise _core.InputError(f"policy: at step {len(actions)} it gave {chosen_action!r}; it must give either "
                                   "actions or (label, action) pairs throughout")
        if is_labelled:
            if len(chosen_action) != 2 or not isinstance(chosen_action[0], str):
                raise _core.InputError(f"policy: at step {len(actions)} it gave {chosen_action!r}, not (label, action)")
            label, chosen_action = chosen_action
            labels.append(label)
        action = as_action(chosen_action)
        if action is None:
            raise _core.InputError(f"policy: at step {len(actions)} it gave {chosen_action!r}, not an action")
        actions.append(action)
        seen.append(list(episode.step(actions[-1])))
    if max_steps is None and len(actions) >= limit and not getattr(episode, "ended", False):
        raise _core.InputError(f"policy: {limit} steps and the episode has not ended; give max_steps= or let "
                               "the policy return None to end the demonstration")
    if not labelled:
        return actions, None, seen
    blocks: List[Tuple[str, List[Any]]] = []
    for label, action in zip(labels, actions):
        if blocks and blocks[-1][0] == label:
            blocks[-1][1].append(action)
        else:
            blocks.append((label, [action]))
    return actions, blocks, seen


@overload
def record_demonstration(environment: EnvironmentArgument, plan: Optional[Sequence[_Action]] = None,
                         blocks: Optional[_Blocks] = None, environment_name: Optional[str] = None,
                         sketch: Optional[Sequence[str]] = None, alignment: Optional[Sequence[int]] = None, *,
                         policy: Optional[_Policy] = None, max_steps: Optional[int] = None,
                         tolerance: None = None) -> Demonstration: ...

@overload
def record_demonstration(environment: EnvironmentArgument, plan: Optional[Sequence[_RealAction]] = None,
                         blocks: Optional[_RealBlocks] = None, environment_name: Optional[str] = None,
                         sketch: Optional[Sequence[str]] = None, alignment: Optional[Sequence[int]] = None, *,
                         policy: Optional[_RealPolicy] = None, max_steps: Optional[int] = None,
                         tolerance: float) -> ContinuousDemonstration: ...


def record_demonstration(environment, plan=None, blocks=None, environment_name=None, sketch=None, alignment=None, *,
                         policy=None, max_steps=None, tolerance=None):
    """Records a demonstration on an environment (any that plots.learn
    takes) from exactly one of:

    plan: the expert's actions (with sketch= and alignment= if you have
    them); blocks: labelled pieces of the plan, [(label, actions), ...],
    which give the sketch and the alignment; policy: an expert callable,
    policy(observation) -> action, run from reset() until the episode ends
    (a Gymnasium environment), it returns None, or max_steps actions. It sees
    the environment's own observation (a Gymnasium one before encoding); to
    label blocks for the sketch it returns (label, action) pairs, and
    consecutive steps with the same label form a block.

    On an environment written in Python (Gymnasium ones included) the plan
    is recorded twice, and a policy's run is compared with the recording:
    if they differ, plots.ContractError names the step where the environment
    was not deterministic. Only the observations are kept: agents never see
    the demonstrator's actions. environment_name: the demonstration's
    environment, by default the environment's name (its registered name; a
    Python environment's `name`, else its class's; a Gymnasium environment's
    id).

    On a continuous environment (Box actions, or a Python environment with
    action_lower and action_upper) an action is a vector (a number for a box
    of one component), the result a plots.ContinuousDemonstration, and
    tolerance= (the l2 distance within which a step counts as reproduced)
    is required; the recordings must agree bit for bit."""
    given = [what for what, value in (("plan", plan), ("blocks", blocks), ("policy", policy)) if value is not None]
    if len(given) != 1:
        raise _core.InputError("record_demonstration: give exactly one of plan=, blocks= and policy=" +
                               (f" (got {', '.join(given)})" if given else ""))
    _check_name("environment_name", environment_name)
    if max_steps is not None:
        if policy is None:
            raise _core.InputError("max_steps: only for policy=")
        _check_count("max_steps", max_steps, 1)
    if isinstance(plan, (str, bytes)) or (plan is not None and not hasattr(plan, "__len__")):
        raise _core.InputError(f"plan: {plan!r} is not a sequence of actions")
    chosen = _choose(environment)
    if chosen.continuous:
        return _record_continuous(chosen, plan, blocks, policy, max_steps, tolerance, environment_name, sketch,
                                  alignment)
    if tolerance is not None:
        raise _core.InputError("tolerance: only continuous environments (Box actions) match within a tolerance")
    if policy is not None:
        if not callable(policy):
            raise _core.InputError(f"policy: {policy!r} is not callable")
        actions, policy_blocks, seen = _policy_blocks(chosen, policy, max_steps)
        if not actions:
            raise _core.InputError("policy: it ended the demonstration before its first action")
        if policy_blocks is None:
            demo = _core.record_demonstration(chosen.core, plan=actions, environment_name=environment_name)
        else:
            demo = _core.record_demonstration(chosen.core, blocks=policy_blocks, environment_name=environment_name)
        _check_policy_run(seen, demo.observations, actions)
        return demo
    return _core.record_demonstration(chosen.core, plan=None if plan is None else list(plan),
                                      blocks=None if blocks is None else [(label, list(actions))
                                                                          for label, actions in blocks],
                                      environment_name=environment_name,
                                      sketch=None if sketch is None else list(sketch),
                                      alignment=None if alignment is None else list(alignment))


def check(environment: EnvironmentArgument, demo: DemoArgument = None, random_plans: int = 5, seed: int = 1,
          environment_name: Optional[str] = None, isolate: Optional[bool] = None,
          step_timeout: float = 10.0) -> ConformanceReport:
    """Runs the environment contract's checks (plots-run --check) on any
    environment plots.learn takes; with a demo (a registered environment's
    own by default), also that it fits. Returns a plots.ConformanceReport.

    An environment written in Python is checked in a child process (isolate
    None or True; False checks it in this one): a crash in its C code, an
    abort or a call that runs longer than step_timeout seconds (0: no limit)
    fails the check that was running, naming the signal, the call and the
    actions, and this interpreter goes on. Registered environments are
    checked in this process unless isolate is True."""
    if isinstance(step_timeout, bool) or not isinstance(step_timeout, (int, float)) or not step_timeout >= 0:
        raise _core.InputError(f"step_timeout: {step_timeout!r} is not a number of seconds >= 0")
    _check_count("random_plans", random_plans, 1)
    _check_count("seed", seed, 0)
    _check_name("environment_name", environment_name)
    chosen = _choose(environment)
    if chosen.continuous:
        from .registration import registrations
        from_python = {entry[1] for entry in registrations()}
        if isinstance(chosen.core, str) and _registered_name(chosen.core) not in from_python:
            raise _core.InputError("check: runs the discrete environment contract; plots-run --check --env "
                                   f"{chosen.core} checks a continuous one")
        raise _core.InputError("check: runs the discrete environment contract; a continuous environment written in "
                               "Python is checked when its demonstration is recorded (twice, bit for bit) and when "
                               "a learned plan is replayed")
    return _core.check(chosen.core, _demo_argument(demo, chosen), random_plans, seed, environment_name, isolate,
                       float(step_timeout))

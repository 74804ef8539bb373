"""Gymnasium environments over the registered plots environments.

Importing plots registers ``plots/NAME-v0`` for every registered discrete
environment (plugins too: ``plots.load_plugin`` registers theirs) and for
every continuous one. An episode replays the demonstration's procedure:

- observation: the environment's observation (int32 for a discrete
  environment; float64 for a continuous one);
- actions: ``Discrete(num_actions)``; for a continuous environment a ``Box``
  with the environment's action bounds;
- reward 1 when the step reproduces the demonstrated observation (exactly;
  for a continuous environment within the demonstration's tolerance, l2),
  else 0;
- ``terminated`` on the first step that does not reproduce it, or when the
  whole procedure (H steps) has been reproduced;
- ``truncated`` when ``max_steps`` steps (a constructor argument, at most H;
  H by default, where termination comes first) have been taken;
- ``info``: ``step`` (steps since reset), ``matched_prefix`` (demonstrated
  steps reproduced so far), ``episode_count`` (the episode's number: resets
  since the environment was made or last reset with a seed, since a seed
  starts a new run, and Gymnasium's checker asks that a seeded reset and a
  step give the same info every time) and ``matched`` (whether this step
  reproduced its observation); the attribute ``episodes`` counts every
  reset. (Not ``episode``: Gymnasium's RecordEpisodeStatistics and
  Stable-Baselines3's Monitor put their episode summary there.)
- ``render()`` with ``render_mode="ansi"``: the text picture.

An environment's parameters are keyword arguments:
``gymnasium.make("plots/Chain-v0", horizon=9, actions=3)`` is the spec
``chain(actions=3,horizon=9)``. ``demo=`` (a plots.Demonstration or a file)
replaces the registered demonstration.

These environments are for Gymnasium learners; plots' own learners count
episodes and steps in the C++ runner (``plots.learn(env)`` takes one of
these environments and runs on its spec, not through it).
"""

import re

import gymnasium
import numpy as np
from gymnasium import spaces

from . import _core

_INT32 = np.iinfo(np.int32)


def gymnasium_id(name):
    """The Gymnasium id of a registered environment: island -> plots/Island-v0,
    chain-aliased -> plots/ChainAliased-v0."""
    return "plots/" + "".join(part[:1].upper() + part[1:] for part in re.split(r"[-_]", name) if part) + "-v0"


def _spec(name, parameters):
    if not parameters:
        return name
    def text(value):
        return ("true" if value else "false") if isinstance(value, bool) else str(value)
    return name + "(" + ",".join(f"{key}={text(value)}" for key, value in sorted(parameters.items())) + ")"


def _demonstration(demo, default, kind):
    if demo is None:
        return default()
    if isinstance(demo, kind):
        return demo
    return kind.load(str(demo))


class _ProcedureEnv(gymnasium.Env):
    """What the discrete and the continuous environment share: the episode
    bookkeeping and the reward rule around `_matches`."""

    metadata = {"render_modes": ["ansi"], "render_fps": 4}

    def _start(self, horizon, render_mode, max_steps):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise _core.InputError(f"render_mode: '{render_mode}' is not one of {self.metadata['render_modes']}")
        if max_steps is None:
            max_steps = horizon
        if not 1 <= max_steps <= horizon:
            raise _core.InputError(f"max_steps: {max_steps} is not between 1 and the procedure's length {horizon}")
        self.render_mode = render_mode
        self.horizon = horizon
        self.max_steps = max_steps
        self.episodes = 0
        self._episode = 0
        self._step = 0
        self._matched_prefix = 0
        self._running = False

    def _info(self, matched=None):
        info = {"step": self._step, "matched_prefix": self._matched_prefix, "episode_count": self._episode}
        if matched is not None:
            info["matched"] = matched
        return info

    def reset(self, *, seed=None, options=None):
        # The simulator is deterministic: the seed seeds self.np_random (and
        # through it action_space.sample() users may draw), not the dynamics.
        super().reset(seed=seed)
        observation = self._reset()
        self.episodes += 1
        self._episode = 1 if seed is not None else self._episode + 1
        self._step = 0
        self._matched_prefix = 0
        self._running = True
        return observation, self._info()

    def step(self, action):
        if not self._running:
            raise _core.Error("step() before reset(), or after the episode ended: call reset()")
        observation = self._apply(action)
        self._step += 1
        matched = self._matches(observation, self._step)
        if matched:
            self._matched_prefix = self._step
        terminated = not matched or self._step == self.horizon
        truncated = not terminated and self._step >= self.max_steps
        self._running = not (terminated or truncated)
        return observation, 1.0 if matched else 0.0, terminated, truncated, self._info(matched)

    def render(self):
        if self.render_mode == "ansi":
            return self._environment.render()
        return None


class PlotsEnv(_ProcedureEnv):
    """A registered discrete plots environment as a Gymnasium environment."""

    def __init__(self, spec, demo=None, render_mode=None, max_steps=None, **parameters):
        self._environment = _core.Environment(_spec(spec, parameters))
        self.plots_spec = self._environment.spec
        self.demonstration = _demonstration(demo, self._environment.demonstration, _core.Demonstration)
        if self.demonstration.environment != self._environment.name:
            raise _core.InputError(f"{self.demonstration.source}: field 'environment' is "
                                   f"'{self.demonstration.environment}' but the environment is "
                                   f"'{self._environment.name}'")
        self._targets = [np.asarray(o, dtype=np.int32) for o in self.demonstration.observations]
        self.action_names = self._environment.action_names
        self.action_space = spaces.Discrete(self._environment.num_actions)
        # plots environments declare their observation length, not their
        # values' range: the bounds are int32's, what observations hold.
        self.observation_space = spaces.Box(_INT32.min, _INT32.max, shape=(self._environment.observation_size,),
                                            dtype=np.int32)
        self._start(self.demonstration.horizon, render_mode, max_steps)

    def _reset(self):
        return np.asarray(self._environment.reset(), dtype=np.int32)

    def _apply(self, action):
        return np.asarray(self._environment.step(int(action)), dtype=np.int32)

    def _matches(self, observation, step):
        return bool(np.array_equal(observation, self._targets[step]))


class PlotsContinuousEnv(_ProcedureEnv):
    """A registered continuous plots environment (the arm): Box actions, and a
    step reproduces the demonstration within its tolerance."""

    def __init__(self, spec, demo=None, render_mode=None, max_steps=None, tolerance=None, **parameters):
        self._environment = _core.ContinuousEnvironment(_spec(spec, parameters))
        self.plots_spec = self._environment.spec
        self.demonstration = _demonstration(demo, self._environment.demonstration, _core.ContinuousDemonstration)
        self.tolerance = float(tolerance if tolerance is not None else self.demonstration.tolerance)
        if not (np.isfinite(self.tolerance) and self.tolerance > 0):
            raise _core.InputError(f"tolerance: {self.tolerance} is not positive and finite")
        self._targets = [np.asarray(o, dtype=np.float64) for o in self.demonstration.observations]
        self.action_names = self._environment.action_names
        self.action_space = spaces.Box(np.asarray(self._environment.action_lower, dtype=np.float64),
                                       np.asarray(self._environment.action_upper, dtype=np.float64),
                                       dtype=np.float64)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(self._environment.observation_dimension,),
                                            dtype=np.float64)
        self._start(self.demonstration.horizon, render_mode, max_steps)

    def _reset(self):
        return np.asarray(self._environment.reset(), dtype=np.float64)

    def _apply(self, action):
        return np.asarray(self._environment.step([float(a) for a in np.asarray(action).reshape(-1)]),
                          dtype=np.float64)

    def _matches(self, observation, step):
        return bool(np.linalg.norm(observation - self._targets[step]) <= self.tolerance)


def register_environments():
    """Registers plots/NAME-v0 for every registered environment not yet
    registered with Gymnasium; returns the ids added."""
    added = []
    kinds = [(_core.environments(), "plots.gym:PlotsEnv"),
             (_core.continuous_environments(), "plots.gym:PlotsContinuousEnv")]
    for names, entry_point in kinds:
        for name in names:
            env_id = gymnasium_id(name)
            if env_id in gymnasium.registry:
                continue
            gymnasium.register(id=env_id, entry_point=entry_point, kwargs={"spec": name})
            added.append(env_id)
    return added

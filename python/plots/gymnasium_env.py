"""Any Gymnasium environment as a plots environment.

``plots.GymnasiumEnvironment(env, reset_seed=0, encoder=None, **make_kwargs)``
says how plots drives a Gymnasium environment; ``plots.learn``,
``plots.record_demonstration`` and ``plots.check`` also take the
environment itself (an id, an instance, wrapped or not, or a factory) and
wrap it with the defaults. The C++ runner then drives it through the same
trampoline as any environment written in Python, and counts its episodes.

- ``env``: a Gymnasium id (``"FrozenLake-v1"``; ``make_kwargs`` go to
  ``gymnasium.make``), an instance (every run shares it and relies on its
  ``reset``), or a callable that makes a fresh instance each call (a class,
  ``functools.partial(gymnasium.make, ...)``).
- Actions: ``Discrete(n, start)`` for the discrete agents (plots' action
  ``a`` in ``0 .. n-1`` is the environment's ``start + a``); a ``Box`` with
  finite bounds for the continuous agents (``cobyla``, ``cobyla-sketch``):
  plots' action is the box's values flattened in C order, given to
  ``step()`` in the space's shape and dtype.
- Episodes: every episode starts with ``reset(seed=reset_seed)``, so an
  environment whose randomness comes from its seeded ``np_random`` behaves
  the same in every episode (``reset()`` returning ``(observation, info)``
  or the observation alone are both accepted). Once a step ends the episode
  (terminated or truncated), later steps return its last observation
  without calling ``step()``: an episode that ended stays where it ended.
- Observations, by the observation space (the rule ``encode_observation``
  applies): ``Discrete`` is its value ``[x]``; ``MultiDiscrete``,
  ``MultiBinary`` and a ``Box`` of integers are their values, flattened in
  C order; ``Dict`` is its subspaces' encodings in the space's key order and
  ``Tuple`` in its order, concatenated. Any other space (a ``Box`` of real
  numbers, ``Text``, ``Graph``, ``Sequence``) needs ``encoder``: a callable
  from the environment's observation to a sequence of integers, used in
  place of the rule. With a ``Box`` action space the observation is real:
  every space above, and a ``Box`` of real numbers, is its values as floats
  (flattened, ``Dict`` and ``Tuple`` concatenated), and a step is reproduced
  when it is within the demonstration's tolerance (l2) of the demonstrated
  one; ``encoder`` then gives a sequence of floats.
- The environment's name (what a demonstration recorded on it says, and what
  learning on it checks): ``name=``, else its spec's id, else its class's
  name.
"""

import math

from . import _core

# The placeholder rule of spaces that have no encoding: the discrete agents
# compare observations exactly, so they need integers.
_NEEDS_ENCODER = ("plots compares observations exactly and needs integers: pass "
                  "encoder= (a function from an observation to a sequence of integers)")


def _spaces():
    from gymnasium import spaces
    return spaces


def _is_integer_dtype(dtype):
    import numpy as np
    return np.issubdtype(dtype, np.integer) or np.issubdtype(dtype, np.bool_)


def _encoder_for(space, where="observation space"):
    """The function that encodes an observation of `space` (the module's
    rule), and the length of what it gives. InputError names the part of the
    space that has no encoding."""
    import numpy as np
    spaces = _spaces()
    if isinstance(space, spaces.Discrete):
        return (lambda observation: [int(observation)]), 1
    if isinstance(space, (spaces.MultiDiscrete, spaces.MultiBinary)) or (
            isinstance(space, spaces.Box) and _is_integer_dtype(space.dtype)):
        size = int(math.prod(space.shape))
        return (lambda observation: np.asarray(observation).reshape(-1).astype(np.int64).tolist()), size
    if isinstance(space, spaces.Dict):
        parts = [(key, *_encoder_for(subspace, f"{where}['{key}']")) for key, subspace in space.spaces.items()]

        def encode_dict(observation):
            encoded = []
            for key, encode, _ in parts:
                encoded.extend(encode(observation[key]))
            return encoded
        return encode_dict, sum(size for _, _, size in parts)
    if isinstance(space, spaces.Tuple):
        parts = [_encoder_for(subspace, f"{where}[{i}]") for i, subspace in enumerate(space.spaces)]

        def encode_tuple(observation):
            encoded = []
            for (encode, _), part in zip(parts, observation):
                encoded.extend(encode(part))
            return encoded
        return encode_tuple, sum(size for _, size in parts)
    raise _core.InputError(f"{where} is {space}: {_NEEDS_ENCODER}")


def _real_encoder_for(space, where="observation space"):
    """The function that encodes an observation of `space` as floats for the
    continuous agents: every numeric space's values, flattened, Dict and
    Tuple concatenated. InputError names the part with no encoding."""
    import numpy as np
    spaces = _spaces()
    if isinstance(space, spaces.Discrete):
        return lambda observation: [float(observation)]
    if isinstance(space, (spaces.Box, spaces.MultiDiscrete, spaces.MultiBinary)):
        return lambda observation: np.asarray(observation, dtype=np.float64).reshape(-1).tolist()
    if isinstance(space, spaces.Dict):
        parts = [(key, _real_encoder_for(subspace, f"{where}['{key}']")) for key, subspace in space.spaces.items()]
        return lambda observation: [value for key, encode in parts for value in encode(observation[key])]
    if isinstance(space, spaces.Tuple):
        parts = [_real_encoder_for(subspace, f"{where}[{i}]") for i, subspace in enumerate(space.spaces)]
        return lambda observation: [value for encode, part in zip(parts, observation) for value in encode(part)]
    raise _core.InputError(f"{where} is {space}: the continuous agents need real vectors: pass encoder= (a "
                           "function from an observation to a sequence of floats)")


def encode_observation(space, observation):
    """The observation as plots sees it, by the module's rule for `space`:
    a list of integers."""
    return _encoder_for(space)[0](observation)


def is_gymnasium_environment(value):
    """True for a Gymnasium environment instance (wrapped or not)."""
    try:
        import gymnasium
    except ImportError:
        return False
    return isinstance(value, gymnasium.Env)


def is_gymnasium_class(value):
    try:
        import gymnasium
    except ImportError:
        return False
    return isinstance(value, type) and issubclass(value, gymnasium.Env)


def is_gymnasium_id(text):
    try:
        import gymnasium
    except ImportError:
        return False
    return text in gymnasium.registry


def _observation_of_reset(result, space):
    # Gymnasium's reset() gives (observation, info); older code the
    # observation, which only a Tuple space could mistake for the pair.
    if isinstance(result, tuple) and len(result) == 2 and isinstance(result[1], dict):
        if not (isinstance(space, _spaces().Tuple) and space.contains(result)):
            return result[0]
    return result


def _is_box(space):
    return isinstance(space, _spaces().Box)


class _Episode:
    """One Gymnasium instance seen through plots' Python-environment protocol
    (num_actions, observation_size, reset(), step(a), optionally
    action_names and render()). `raw` is the environment's own last
    observation, which an expert policy reads; `ended` says the episode has
    ended."""

    def __init__(self, env, owner):
        spaces = _spaces()
        space = env.action_space
        if not isinstance(space, spaces.Discrete):
            raise _core.InputError(f"{owner.label}: the action space is {space}; plots takes Discrete actions "
                                   "(the discrete agents) or a Box (the continuous agents)")
        self._env = env
        self._owner = owner
        self._step_action = lambda action: self._start + int(action)
        self._start = int(space.start)
        self.name = owner.name
        self.num_actions = int(space.n)
        if owner.encoder is None:
            self._encode, self.observation_size = _encoder_for(env.observation_space, f"{owner.label}: the observation space")
        else:
            self._encode = owner.encoder
        base = env.unwrapped
        if hasattr(base, "get_action_meanings"):
            self.action_names = [str(meaning) for meaning in base.get_action_meanings()]
        if getattr(env, "render_mode", None) == "ansi":
            self.render = self._render
        if owner.snapshots:
            self.snapshot = self._snapshot
            self.restore = self._restore
        self.raw = None
        self.ended = False
        self._last = None

    def reset(self):
        self.raw = _observation_of_reset(self._env.reset(seed=self._owner.reset_seed), self._env.observation_space)
        self.ended = False
        self._last = self._encode(self.raw)
        return self._last

    def step(self, action):
        if self.ended:
            return self._last
        outcome = self._env.step(self._step_action(action))
        if len(outcome) == 5:
            self.raw, _, terminated, truncated, _ = outcome
            self.ended = bool(terminated or truncated)
        elif len(outcome) == 4:  # the older API: (observation, reward, done, info)
            self.raw, _, done, _ = outcome
            self.ended = bool(done)
        else:
            raise _core.ContractError(f"{self._owner.label}: step({self._step_action(action)!r}) returned "
                                      f"{len(outcome)} values, not (observation, reward, terminated, truncated, info)")
        self._last = self._encode(self.raw)
        return self._last

    def _render(self):
        return str(self._env.render())

    # Snapshots (opt-in): the whole environment, wrappers included, as the
    # trampoline pickles it; restoring puts a fresh copy in its place.
    def _snapshot(self):
        return self._env, self.raw, self.ended, self._last

    def _restore(self, snapshot):
        self._env, self.raw, self.ended, self._last = snapshot


class _ContinuousEpisode(_Episode):
    """One Gymnasium instance with a Box action space, in the protocol of a
    continuous environment written in Python (action_lower, action_upper,
    reset(), step(action) with real vectors)."""

    def __init__(self, env, owner):
        import numpy as np
        space = env.action_space
        low = np.asarray(space.low, dtype=np.float64).reshape(-1)
        high = np.asarray(space.high, dtype=np.float64).reshape(-1)
        if not (np.all(np.isfinite(low)) and np.all(np.isfinite(high))):
            raise _core.InputError(f"{owner.label}: the action space is {space}; the continuous agents search a box "
                                   "with finite bounds")
        self._env = env
        self._owner = owner
        self.name = owner.name
        self.action_lower = low.tolist()
        self.action_upper = high.tolist()
        shape, dtype = space.shape, space.dtype
        self._step_action = lambda action: np.asarray(action, dtype=dtype).reshape(shape)
        self._encode = owner.encoder or _real_encoder_for(env.observation_space,
                                                          f"{owner.label}: the observation space")
        self.raw = None
        self.ended = False
        self._last = None


class GymnasiumEnvironment:
    """A Gymnasium environment as plots drives it: an id (with keyword
    arguments for ``gymnasium.make``), an instance (wrapped or not), or a
    callable that makes one; every episode starts with
    ``reset(seed=reset_seed)``; observations are encoded by the rule of
    plots.gymnasium_env (or by ``encoder``). A ``Box`` action space makes it
    a continuous environment (``continuous`` is True), for the cobyla
    agents. ``snapshots=True`` lets the
    runner start an episode from a pickled copy of the environment after the
    matched prefix instead of replaying it (the environment must pickle).
    Pass it to ``plots.learn``, ``plots.record_demonstration`` or
    ``plots.check``."""

    def __init__(self, env, *, reset_seed=0, encoder=None, name=None, snapshots=False, **make_kwargs):
        if isinstance(reset_seed, bool) or not isinstance(reset_seed, int) or reset_seed < 0:
            raise _core.InputError(f"reset_seed: {reset_seed!r} is not an integer >= 0")
        if encoder is not None and not callable(encoder):
            raise _core.InputError(f"encoder: {encoder!r} is not callable")
        if name is not None and (not isinstance(name, str) or not name):
            raise _core.InputError(f"name: {name!r} is not a non-empty string")
        self.reset_seed = reset_seed
        self.encoder = encoder
        self.snapshots = bool(snapshots)
        self._instance = None
        self._make = None
        if isinstance(env, str):
            if not is_gymnasium_id(env):
                raise _core.InputError(f"environment '{env}' is not a registered Gymnasium id (nor a plots environment)")
            import gymnasium
            self._make = lambda: gymnasium.make(env, **make_kwargs)
            default_name = env
        elif make_kwargs:
            raise _core.InputError(f"{sorted(make_kwargs)}: keyword arguments for gymnasium.make go with an id")
        elif is_gymnasium_environment(env):
            self._instance = env
            default_name = None
        elif callable(env):
            self._make = env
            default_name = env.__name__ if isinstance(env, type) else None
        else:
            raise _core.InputError(f"environment: {env!r} is not a Gymnasium id, environment or factory")
        self._first = None
        if self._instance is None:
            self._first = self._made()  # checked now, not in the middle of a run
            probe = self._first
        else:
            probe = self._instance
        if name is None:
            spec = getattr(probe, "spec", None)
            name = getattr(spec, "id", None) or default_name or type(probe.unwrapped).__name__
        self.name = name
        self.label = f"Gymnasium environment '{name}'"
        self._unwrapped = probe.unwrapped
        # Box actions are for the continuous agents, any other for the
        # discrete ones (whose episode names a space they cannot take).
        self.continuous = _is_box(probe.action_space)
        self._kind = _ContinuousEpisode if self.continuous else _Episode
        self._shared = self._kind(self._instance, self) if self._instance is not None else None
        # Checks the spaces now, where the error names them.
        self._kind(probe, self)

    def _made(self):
        env = self._make()
        if not is_gymnasium_environment(env):
            raise _core.InputError(f"environment: calling {self._make!r} gave {env!r}, not a Gymnasium environment")
        return env

    @property
    def shared(self):
        """True when every run shares one instance (an instance was given)."""
        return self._shared is not None

    @property
    def unwrapped(self):
        """The innermost environment of the first instance."""
        return self._unwrapped

    def episode(self):
        """An instance in plots' protocol: the shared one, or a fresh one."""
        if self._shared is not None:
            return self._shared
        if self._first is not None:  # the probe instance is fresh: use it once
            env, self._first = self._first, None
            return self._kind(env, self)
        return self._kind(self._made(), self)

    def environment(self):
        """What the C++ trampoline drives: the shared instance, or this object
        as the factory of fresh ones."""
        return self._shared if self._shared is not None else self

    def __call__(self):
        return self.episode()

    def __repr__(self):
        return f"<plots.GymnasiumEnvironment '{self.name}', reset(seed={self.reset_seed})>"

"""Any Gymnasium environment in plots: ids, instances (wrapped or not) and
factories; the fixed reset seed; the observation encoding rule; determinism
checked when recording and before learning; demos recorded from an expert
policy, with labelled blocks. Gymnasium's own toy-text environments are
the test bed."""

import collections
import functools

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
from gymnasium import spaces  # noqa: E402

import plots  # noqa: E402
from plots.gymnasium_env import encode_observation  # noqa: E402

TAXI = "Taxi-v4" if "Taxi-v4" in gymnasium.registry else "Taxi-v3"
CLIFF = "CliffWalking-v1" if "CliffWalking-v1" in gymnasium.registry else "CliffWalking-v0"
TOY_TEXT = [("FrozenLake-v1", {"is_slippery": False}), (TAXI, {}), (CLIFF, {})]


def shortest_path_expert(env_id, **kwargs):
    """An expert for a toy-text environment, from its transition table P: the
    first action of a shortest path to the best terminal transition (the goal:
    FrozenLake's gift, Taxi's drop-off, CliffWalking's goal)."""
    table = gymnasium.make(env_id, **kwargs).unwrapped.P
    best = max(reward for s in table for a in table[s] for (_, _, reward, done) in table[s][a] if done)

    def policy(state):
        start = int(state)
        parent = {start: None}
        queue = collections.deque([start])
        while queue:
            s = queue.popleft()
            for action in sorted(table[s]):
                for _, following, reward, done in table[s][action]:
                    if done and reward == best:
                        while parent[s] is not None:
                            s, action = parent[s]
                        return action
                    if not done and following not in parent:
                        parent[following] = (s, action)
                        queue.append(following)
        return None
    return policy


def replay_in_gymnasium(env_id, kwargs, plan, reset_seed=0):
    """The plan run on a plain gymnasium.make instance: what it collects and
    whether it ends the episode."""
    env = gymnasium.make(env_id, **kwargs)
    env.reset(seed=reset_seed)
    total, ended = 0.0, False
    for action in plan:
        assert not ended
        _, reward, terminated, truncated, _ = env.step(action)
        total += reward
        ended = terminated or truncated
    return total, ended


@pytest.mark.parametrize("env_id,kwargs", TOY_TEXT, ids=[env_id for env_id, _ in TOY_TEXT])
@pytest.mark.parametrize("agent", ["bps", "nosketch"])
def test_toy_text_environments_are_learned_from_an_expert_policy(env_id, kwargs, agent):
    env = plots.GymnasiumEnvironment(env_id, **kwargs)
    demo = plots.record_demonstration(env, policy=shortest_path_expert(env_id, **kwargs))
    assert demo.environment == env_id and demo.horizon >= 6
    result = plots.learn(env, agent=agent, demo=demo, seed=1, max_episodes=20000)
    assert result.learned, (agent, result.outcome, result.episodes)
    # The plan is the procedure in Gymnasium itself: it reaches the goal.
    total, ended = replay_in_gymnasium(env_id, kwargs, result.plan)
    assert ended
    expert_total, _ = replay_in_gymnasium(env_id, kwargs, _expert_plan(env_id, kwargs))
    assert total == expert_total


def _expert_plan(env_id, kwargs):
    env = gymnasium.make(env_id, **kwargs)
    observation, _ = env.reset(seed=0)
    policy, plan, ended = shortest_path_expert(env_id, **kwargs), [], False
    while not ended:
        plan.append(policy(observation))
        observation, _, terminated, truncated, _ = env.step(plan[-1])
        ended = terminated or truncated
    return plan


FROZEN = {"is_slippery": False}
FROZEN_PLAN = [1, 1, 2, 2, 1, 2]  # down, down, right, right, down, right: round the holes to the gift


def test_every_way_of_giving_the_environment_gives_the_same_run():
    from gymnasium.envs.toy_text.frozen_lake import FrozenLakeEnv
    demo = plots.record_demonstration(plots.GymnasiumEnvironment("FrozenLake-v1", **FROZEN), plan=FROZEN_PLAN)
    ways = {
        "id with kwargs": plots.GymnasiumEnvironment("FrozenLake-v1", **FROZEN),
        "wrapped instance": gymnasium.make("FrozenLake-v1", **FROZEN),
        "factory": functools.partial(gymnasium.make, "FrozenLake-v1", **FROZEN),
    }
    runs = {way: plots.learn(env, agent="bps", demo=demo, seed=3) for way, env in ways.items()}
    # gymnasium.make gives the innermost environment its spec, so it keeps the
    # id; one made by its class has none and is named by the class.
    runs["unwrapped instance"] = plots.learn(gymnasium.make("FrozenLake-v1", **FROZEN).unwrapped, agent="bps",
                                             demo=demo, seed=3)
    by_class = functools.partial(FrozenLakeEnv, **FROZEN)
    class_demo = plots.record_demonstration(by_class, plan=FROZEN_PLAN)
    assert class_demo.environment == "FrozenLakeEnv" and class_demo.observations == demo.observations
    runs["class"] = plots.learn(by_class, agent="bps", demo=class_demo, seed=3)
    # An id without kwargs is one line too (the slippery lake: seeded, so
    # deterministic from plots' point of view).
    slippery = plots.record_demonstration("FrozenLake-v1", plan=[2, 2])
    assert plots.learn("FrozenLake-v1", agent="bps", demo=slippery, seed=1).learned
    first = runs["id with kwargs"]
    assert first.learned and first.plan == FROZEN_PLAN
    for way, result in runs.items():
        assert (result.episodes, result.steps, result.plan) == (first.episodes, first.steps, first.plan), way


def test_a_plots_gymnasium_environment_wrapped_by_gymnasium_make_learns_on_its_spec():
    wrapped = gymnasium.make("plots/Island-v0")
    assert wrapped is not wrapped.unwrapped  # OrderEnforcing and the checker around it
    by_env = plots.learn(wrapped, agent="sketch", seed=2)
    by_spec = plots.learn("island", agent="sketch", seed=2)
    assert (by_env.episodes, by_env.plan) == (by_spec.episodes, by_spec.plan)
    by_id = plots.learn("plots/Chain-v0", agent="bps", seed=4)
    assert by_id.episodes == plots.learn("chain", agent="bps", seed=4).episodes
    # Its own demonstration (demo= given to gymnasium.make) is the default.
    short = plots.record_demonstration("gem", plan=plots.learn("gem", agent="bps", seed=1).plan[:5])
    env = gymnasium.make("plots/Gem-v0", demo=short)
    assert plots.learn(env, agent="bps", seed=1).horizon == 5


class Counter(gymnasium.Env):
    """A Gymnasium environment whose initial count is drawn from its seeded
    np_random (so the reset seed decides the episode) and whose step adds the
    action; it keeps the seeds reset() was given."""

    observation_space = spaces.Discrete(1000)
    action_space = spaces.Discrete(3)

    def __init__(self):
        self.seeds = []

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.seeds.append(seed)
        self.count = int(self.np_random.integers(0, 100))
        return self.count, {}

    def step(self, action):
        self.count += int(action)
        return self.count, 0.0, self.count >= 120, False, {}


def test_every_episode_starts_with_reset_at_the_fixed_seed():
    env = Counter()
    demo = plots.record_demonstration(env, plan=[2, 2, 1, 0, 2])
    result = plots.learn(env, agent="bps", demo=demo, seed=1)
    assert result.learned and result.plan == [2, 2, 1, 0, 2]
    assert len(env.seeds) > result.episodes and set(env.seeds) == {0}
    seven = plots.GymnasiumEnvironment(Counter(), reset_seed=7)
    demo7 = plots.record_demonstration(seven, plan=[1])
    expected, _ = Counter().reset(seed=7)
    assert demo7.observations[0] == [expected]
    with pytest.raises(plots.InputError, match="reset_seed"):
        plots.GymnasiumEnvironment(Counter(), reset_seed=-1)


class OldApi(Counter):
    """reset() returns the observation alone and step() four values, as
    before Gymnasium 0.26."""

    def reset(self, *, seed=None, options=None):
        return super().reset(seed=seed)[0]

    def step(self, action):
        observation, reward, terminated, _, info = super().step(action)
        return observation, reward, terminated, info


def test_reset_giving_the_observation_alone_and_a_four_value_step_are_accepted():
    demo = plots.record_demonstration(OldApi(), plan=[2, 1])
    assert demo.observations == plots.record_demonstration(Counter(), plan=[2, 1]).observations
    assert plots.learn(OldApi(), agent="bps", demo=demo, seed=1).learned


def test_an_ended_episode_stays_where_it_ended():
    env = Counter()
    chosen = plots.GymnasiumEnvironment(env)
    episode = chosen.episode()
    start = episode.reset()[0]
    steps = (120 - start + 1) // 2
    for _ in range(steps):
        last = episode.step(2)
    assert episode.ended and last[0] >= 120
    count = env.count
    assert episode.step(2) == last and env.count == count  # step() is not called after the end


def test_the_observation_encoding_rule():
    assert encode_observation(spaces.Discrete(5, start=10), np.int64(12)) == [12]
    assert encode_observation(spaces.MultiDiscrete([[2, 3], [4, 5]]), np.array([[1, 2], [3, 4]])) == [1, 2, 3, 4]
    assert encode_observation(spaces.MultiBinary(3), np.array([1, 0, 1], dtype=np.int8)) == [1, 0, 1]
    assert encode_observation(spaces.Box(0, 9, shape=(2, 2), dtype=np.int32), np.array([[1, 2], [3, 4]])) == [1, 2, 3, 4]
    nested = spaces.Dict({"b": spaces.Discrete(3), "a": spaces.Tuple([spaces.Discrete(2), spaces.MultiBinary(2)])})
    order = list(nested.spaces)  # the space's own key order
    observation = {"a": (1, np.array([0, 1])), "b": 2}
    expected = {"a": [1, 0, 1], "b": [2]}
    assert encode_observation(nested, observation) == [v for key in order for v in expected[key]]
    with pytest.raises(plots.InputError, match=r"\['a'\]\[1\].*|Box.*encoder="):
        encode_observation(spaces.Dict({"a": spaces.Box(0, 1, shape=(2,))}), {"a": np.zeros(2)})
    with pytest.raises(plots.InputError, match="encoder="):
        encode_observation(spaces.Box(0.0, 1.0, shape=(2,)), np.zeros(2))


class Thermometer(gymnasium.Env):
    """Real-valued observations: only an encoder makes them integers."""

    observation_space = spaces.Box(-10.0, 10.0, shape=(1,), dtype=np.float32)
    action_space = spaces.Discrete(2, start=-1)  # -1: colder, 0: warmer

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.temperature = 0.0
        return np.array([self.temperature], dtype=np.float32), {}

    def step(self, action):
        self.temperature += 0.5 if action == 0 else -0.5
        return np.array([self.temperature], dtype=np.float32), 0.0, False, False, {}


def test_real_observations_need_an_encoder_and_discrete_starts_are_offset():
    with pytest.raises(plots.InputError, match="observation space is Box.*encoder="):
        plots.record_demonstration(Thermometer(), plan=[1])
    env = plots.GymnasiumEnvironment(Thermometer(), encoder=lambda o: [round(float(o[0]) * 2)])
    # plots' action 1 is the space's start + 1 = 0: warmer.
    demo = plots.record_demonstration(env, plan=[1, 1, 0])
    assert demo.observations == [[0], [1], [2], [1]]
    assert plots.learn(env, agent="bps", demo=demo, seed=1).plan == [1, 1, 0]


def test_actions_must_be_discrete_or_a_bounded_box():
    class Several(Thermometer):
        action_space = spaces.MultiDiscrete([2, 3])

    with pytest.raises(plots.InputError, match="action space is MultiDiscrete.*Discrete actions.*or a Box"):
        plots.learn(plots.GymnasiumEnvironment(Several(), encoder=lambda o: [0]), demo=None)

    class Unbounded(Thermometer):
        action_space = spaces.Box(-np.inf, np.inf, shape=(1,))

    with pytest.raises(plots.InputError, match="action space is Box.*finite bounds"):
        plots.learn(plots.GymnasiumEnvironment(Unbounded()), demo=None)


class Jittery(Counter):
    """Its step adds noise from a generator the reset seed does not seed."""

    def __init__(self):
        super().__init__()
        self.jitter = np.random.default_rng()

    def step(self, action):
        observation, reward, terminated, truncated, info = super().step(action)
        self.count += int(self.jitter.integers(0, 2)) if observation > 30 else 0
        return self.count, reward, terminated, truncated, info


def test_nondeterminism_is_named_with_its_step_when_recording_and_before_learning():
    plan = [0] * 20
    with pytest.raises(plots.ContractError, match=r"not deterministic: .*step \d+ \(action 2\)"):
        for _ in range(20):  # the noise may agree by chance: some recording must differ
            plots.record_demonstration(functools.partial(Jittery), plan=[2] * 30)
    demo = plots.record_demonstration(Counter(), plan=plan)
    with pytest.raises(plots.ContractError, match=r"not deterministic: step \d+ \(the actions \[.*\] from reset\(\)\)") \
            as raised:
        plots.learn(Jittery, demo=plots.Demonstration("Jittery", demo.observations), agent="bps")
    assert "leaves state behind" not in str(raised.value)


def test_a_policy_gives_labelled_blocks_for_the_sketch():
    table_env = gymnasium.make(TAXI).unwrapped
    expert = shortest_path_expert(TAXI)

    def labelled(state):
        _, _, passenger, _ = table_env.decode(int(state))
        return ("fetch" if passenger < 4 else "deliver", expert(state))

    env = plots.GymnasiumEnvironment(TAXI)
    demo = plots.record_demonstration(env, policy=labelled)
    assert demo.sketch == ["fetch", "deliver"] and demo.alignment[0] == 0 and 0 < demo.alignment[1] < demo.horizon
    result = plots.learn(env, agent="sketch", demo=demo, seed=1)
    assert result.learned
    total, ended = replay_in_gymnasium(TAXI, {}, result.plan)
    assert ended and total == replay_in_gymnasium(TAXI, {}, _expert_plan(TAXI, {}))[0]


def test_a_policy_must_end():
    thermometer = plots.GymnasiumEnvironment(Thermometer(), encoder=lambda o: [round(float(o[0]) * 2)])
    with pytest.raises(plots.InputError, match="has not ended; give max_steps="):
        plots.record_demonstration(thermometer, policy=lambda observation: 1)
    assert plots.record_demonstration(thermometer, policy=lambda observation: 1, max_steps=4).horizon == 4
    # Returning None ends the demonstration.
    warmer_twice = plots.record_demonstration(thermometer, policy=lambda o: 1 if o[0] < 0.9 else None)
    assert warmer_twice.observations == [[0], [1], [2]]


def test_a_demo_recorded_in_another_environment_is_refused():
    teapot = plots.Demonstration("teapot", [[0], [1]])
    with pytest.raises(plots.InputError, match="'teapot' but the environment is 'FrozenLake-v1'"):
        plots.learn(plots.GymnasiumEnvironment("FrozenLake-v1", **FROZEN), demo=teapot)
    with pytest.raises(plots.InputError, match="'teapot' but the environment is 'Counter'"):
        plots.learn(Counter(), demo=teapot)
    # A demo recorded under another name is learned when the caller says the
    # environment is that one.
    kettle = plots.record_demonstration(Counter(), plan=[1], environment_name="kettle")
    with pytest.raises(plots.InputError, match="'kettle' but the environment is 'Counter'"):
        plots.learn(Counter(), agent="bps", demo=kettle)
    assert plots.learn(Counter(), agent="bps", demo=kettle, environment_name="kettle").learned

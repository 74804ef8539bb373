"""The Gymnasium environments: one per registered environment, held to
Gymnasium's own checker and to the episode rules docs/python.md states."""

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
from gymnasium.utils.env_checker import check_env  # noqa: E402

import plots  # noqa: E402
from plots.gym import gymnasium_id  # noqa: E402

DISCRETE_IDS = [gymnasium_id(name) for name in plots.environments()]
ALL_IDS = DISCRETE_IDS + [gymnasium_id(name) for name in plots.continuous_environments()]


def test_every_registered_environment_has_a_gymnasium_id():
    registered = {env_id for env_id in gymnasium.registry if env_id.startswith("plots/")}
    assert set(ALL_IDS) <= registered
    assert "plots/Island-v0" in registered and "plots/Arm-v0" in registered
    assert len(DISCRETE_IDS) == len(plots.environments()) >= 7


@pytest.mark.parametrize("env_id", ALL_IDS)
def test_check_env_passes(env_id):
    env = gymnasium.make(env_id, render_mode="ansi")
    check_env(env.unwrapped, skip_render_check=False)


@pytest.mark.parametrize("env_id", DISCRETE_IDS)
def test_spaces_follow_the_environment(env_id):
    env = gymnasium.make(env_id).unwrapped
    native = plots.Environment(env.plots_spec)
    assert env.action_space == gymnasium.spaces.Discrete(native.num_actions)
    assert env.observation_space.shape == (native.observation_size,)
    assert env.observation_space.dtype == np.int32
    observation, info = env.reset(seed=0)
    assert observation.tolist() == native.reset() == env.demonstration.observations[0]
    assert info == {"step": 0, "matched_prefix": 0, "episode_count": 1}
    assert env.reset()[1]["episode_count"] == 2 and env.reset(seed=0)[1]["episode_count"] == 1 and env.episodes == 3


@pytest.mark.parametrize("env_id", DISCRETE_IDS)
def test_random_episodes_end_at_the_first_mismatch_or_the_end(env_id):
    env = gymnasium.make(env_id).unwrapped
    horizon = env.demonstration.horizon
    env.action_space.seed(11)
    env.reset(seed=1)
    for episode in range(1, 21):
        if episode > 1:
            env.reset()
        rewards, infos, done = [], [], False
        while not done:
            _, reward, terminated, truncated, info = env.step(env.action_space.sample())
            rewards.append(reward)
            infos.append(info)
            assert not truncated  # max_steps defaults to H, where termination comes first
            done = terminated
        # Every step but the last reproduced its observation; the last did not,
        # unless the whole procedure was reproduced.
        assert rewards[:-1] == [1.0] * (len(rewards) - 1)
        assert len(rewards) <= horizon
        assert (rewards[-1] == 1.0) == (len(rewards) == horizon)
        assert infos[-1]["matched_prefix"] == sum(rewards)
        assert infos[-1]["step"] == len(rewards) and infos[-1]["episode_count"] == episode
    with pytest.raises(plots.Error, match="call reset"):
        env.step(0)


def _reproducing_plan(spec):
    """A plan that reproduces the spec's demonstration. The domains' expert
    plans never leave them (only their observations do), so this is the plan
    plots.learn verified against the demonstration: the oracle's where the
    demo has an alignment, else BPS's."""
    agent = "oracle" if plots.demonstration(spec).alignment is not None else "bps"
    result = plots.learn(spec, agent=agent, seed=1, max_episodes=100000)
    assert result.learned, (spec, agent, result.outcome)
    return result.plan


@pytest.mark.parametrize("spec,gym_id,kwargs",
                         [(name, gymnasium_id(name), {}) for name in plots.environments()] +
                         [("chain(actions=3,horizon=15)", "plots/Chain-v0", {"horizon": 15, "actions": 3})])
def test_the_expert_plan_collects_reward_h(spec, gym_id, kwargs):
    plan = _reproducing_plan(spec)
    env = gymnasium.make(gym_id, **kwargs).unwrapped
    assert env.plots_spec == spec
    env.reset(seed=3)
    total, terminated = 0.0, False
    for action in plan:
        assert not terminated
        _, reward, terminated, truncated, info = env.step(action)
        total += reward
    assert total == env.demonstration.horizon == len(plan)
    assert terminated and not truncated and info["matched_prefix"] == len(plan)


def test_truncated_at_max_steps():
    plan = plots.learn("island", agent="sketch", seed=1).plan
    env = gymnasium.make("plots/Island-v0", max_steps=3).unwrapped
    env.reset()
    outcomes = [env.step(a)[2:4] for a in plan[:3]]
    assert outcomes == [(False, False), (False, False), (False, True)]
    with pytest.raises(plots.InputError, match="max_steps"):
        gymnasium.make("plots/Island-v0", max_steps=10**6)


def test_reset_with_a_seed_is_reproducible_and_render_draws_the_state():
    env = gymnasium.make("plots/Island-v0", render_mode="ansi").unwrapped
    first, _ = env.reset(seed=5)
    draws = env.np_random.integers(0, 1000, size=5).tolist()
    again, _ = env.reset(seed=5)
    assert np.array_equal(first, again)
    assert env.np_random.integers(0, 1000, size=5).tolist() == draws
    picture = env.render()
    assert isinstance(picture, str) and picture == plots.Environment("island").render()
    assert picture != "(this environment has no rendering)\n"


def test_parameters_and_bad_parameters():
    env = gymnasium.make("plots/Chain-v0", horizon=7, actions=4).unwrapped
    assert env.demonstration.horizon == 7 and env.action_space.n == 4
    with pytest.raises(plots.InputError, match="horizon"):
        gymnasium.make("plots/Chain-v0", horizon="many")
    with pytest.raises(plots.InputError, match="takes no parameters|valid parameters"):
        gymnasium.make("plots/Island-v0", size=3)
    arm = gymnasium.make("plots/Arm-v0", speed_limit=1.5, bowl_radius=0.25).unwrapped
    assert arm.plots_spec == "arm(bowl_radius=0.25,speed_limit=1.5)"
    assert arm.action_space.high.tolist() == [1.5, 1.5]
    with pytest.raises(plots.InputError, match="speed_limit 1 rad/s is below"):
        gymnasium.make("plots/Arm-v0", speed_limit=1)


def test_the_arm_has_box_actions_and_matches_within_tolerance():
    env = gymnasium.make("plots/Arm-v0").unwrapped
    native = plots.ContinuousEnvironment("arm")
    assert isinstance(env.action_space, gymnasium.spaces.Box)
    assert env.action_space.low.tolist() == native.action_lower
    assert env.action_space.high.tolist() == native.action_upper
    result = plots.learn("arm", agent="cobyla-sketch", seed=1, max_episodes=20000)
    assert result.learned
    env.reset(seed=0)
    rewards = [env.step(np.asarray(action))[1] for action in result.plan]
    assert rewards == [1.0] * len(result.plan)
    # An action at the far corner of the box leaves the demonstration at once.
    env.reset()
    far = env.action_space.high if np.linalg.norm(env.action_space.high - result.plan[0]) > \
        np.linalg.norm(env.action_space.low - result.plan[0]) else env.action_space.low
    _, reward, terminated, _, info = env.step(far)
    assert (reward, terminated, info["matched_prefix"]) == (0.0, True, 0)


def test_a_plugin_environment_is_registered_when_loaded(good_plugin):
    if "plugin-counter" not in plots.environments():
        plots.load_plugin(good_plugin)
    assert "plugin-counter" in plots.environments()
    env = gymnasium.make("plots/PluginCounter-v0", render_mode="ansi")
    check_env(env.unwrapped)
    env.reset()
    assert env.unwrapped.action_names == ["stay", "up"]
    assert env.step(1)[1] == 1.0
    with pytest.raises(plots.InputError, match="registered twice"):
        plots.load_plugin(good_plugin)


def test_episode_statistics_wrappers_see_their_own_info_key():
    # RecordEpisodeStatistics (and SB3's Monitor) put the episode's summary
    # in info["episode"]; the environment's own info must leave that key free.
    env = gymnasium.wrappers.RecordEpisodeStatistics(gymnasium.make("plots/Gem-v0"))
    env.reset(seed=0)
    total, done = 0.0, False
    while not done:
        _, reward, terminated, truncated, info = env.step(0)
        total += reward
        done = terminated or truncated
    assert info["episode"]["r"] == total and info["episode"]["l"] == info["step"]

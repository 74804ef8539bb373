"""Continuous Gymnasium environments (Box actions, real observations) in
plots: recorded from a plan, labelled blocks or an expert callable, with the
demonstration's tolerance; learned by the continuous agents (cobyla,
cobyla-sketch) under the C++ ContinuousEpisodeRunner; the learned plan
checked again in Gymnasium itself. Pendulum and MountainCarContinuous from
Gymnasium's classic control are the test bed (no rendering, so no pygame)."""

import json
import pathlib
import subprocess
import sys

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import plots  # noqa: E402

# A push one way, then braking, then the push again: the sketch (swing,
# brake, swing) lets cobyla-sketch start the second swing from the first's
# actions. Inside the torque box (+-2): a demo at the bound leaves the
# step-by-step search no room to make up for an earlier step's inexact
# match (seed 8 then gives up).
PENDULUM_BLOCKS = [("swing", [[1.5]] * 6), ("brake", [[-1.0]] * 4), ("swing", [[1.5]] * 6)]
TOLERANCE = 0.01


def pendulum_demo():
    return plots.record_demonstration("Pendulum-v1", blocks=PENDULUM_BLOCKS, tolerance=TOLERANCE)


def rollout(env_id, plan, reset_seed=0):
    """The plan run on a plain gymnasium.make instance, observations as float64."""
    env = gymnasium.make(env_id)
    observation, _ = env.reset(seed=reset_seed)
    seen = [np.asarray(observation, dtype=np.float64)]
    for action in plan:
        observation, *_ = env.step(np.asarray(action, dtype=env.action_space.dtype))
        seen.append(np.asarray(observation, dtype=np.float64))
    return seen


def test_a_demo_from_blocks_holds_the_observations_gymnasium_gives_and_the_sketch():
    demo = pendulum_demo()
    assert isinstance(demo, plots.ContinuousDemonstration)
    assert demo.environment == "Pendulum-v1" and demo.tolerance == TOLERANCE and demo.horizon == 16
    assert demo.sketch == ["swing", "brake", "swing"] and demo.alignment == [0, 6, 10]
    plan = [action for _, actions in PENDULUM_BLOCKS for action in actions]
    expected = rollout("Pendulum-v1", plan)
    assert np.array_equal(np.asarray(demo.observations), np.asarray(expected))
    # A plan of numbers (a box of one component) is the same demonstration.
    again = plots.record_demonstration(gymnasium.make("Pendulum-v1"), plan=[a[0] for a in plan], tolerance=TOLERANCE)
    assert again.observations == demo.observations and again.sketch is None


def test_an_expert_callable_records_the_same_demo_with_labelled_blocks():
    steps = []

    def expert(observation):  # sees Gymnasium's own observation (a float32 array)
        assert observation.shape == (3,)
        steps.append(observation)
        t = len(steps) - 1
        for label, actions in PENDULUM_BLOCKS:
            if t < len(actions):
                return label, np.asarray(actions[t], dtype=np.float32)
            t -= len(actions)
        return None

    demo = plots.record_demonstration("Pendulum-v1", policy=expert, tolerance=TOLERANCE)
    assert demo.observations == pendulum_demo().observations
    assert demo.sketch == ["swing", "brake", "swing"] and demo.alignment == [0, 6, 10]


@pytest.mark.parametrize("agent", ["cobyla-sketch", "cobyla"])
def test_the_continuous_agents_learn_pendulum_and_the_plan_replays_in_gymnasium(agent):
    demo = pendulum_demo()
    result = plots.learn(gymnasium.make("Pendulum-v1"), demo=demo, agent=agent, seed=1, max_episodes=5000)
    assert isinstance(result, plots.ContinuousLearnResult)
    assert result.learned and result.agent == agent and result.environment == "Pendulum-v1"
    assert len(result.plan) == demo.horizon and all(-2.0 <= a[0] <= 2.0 for a in result.plan)
    # The runner counted the episodes: at least one per step (each step's
    # search tries an action in an episode of its own).
    assert result.episodes >= demo.horizon
    # Independently of plots: Gymnasium's own Pendulum, run with the plan,
    # stays within the tolerance of every demonstrated observation.
    reached = rollout("Pendulum-v1", result.plan)
    distances = [float(np.linalg.norm(r - np.asarray(d))) for r, d in zip(reached, demo.observations)]
    assert max(distances) <= TOLERANCE
    assert result.distances == pytest.approx(distances[1:], abs=1e-12)


def test_a_continuous_gymnasium_environment_registered_by_name_learns_as_given_directly():
    import functools
    pendulum = functools.partial(gymnasium.make, "Pendulum-v1")
    demo = plots.record_demonstration(pendulum, blocks=PENDULUM_BLOCKS, tolerance=TOLERANCE,
                                      environment_name="reg-pendulum")
    plots.register_environment("reg-pendulum", pendulum, demo=demo)
    assert "reg-pendulum" in plots.continuous_environments()
    by_name = plots.learn("reg-pendulum", agent="cobyla-sketch", seed=1, max_episodes=5000)
    given = plots.learn(pendulum, demo=demo, agent="cobyla-sketch", seed=1, max_episodes=5000,
                        environment_name="reg-pendulum")
    assert by_name.learned and by_name.environment == "reg-pendulum"
    assert (by_name.episodes, by_name.plan) == (given.episodes, given.plan)
    # The name is a Gymnasium environment too, with the torque box.
    env = gymnasium.make("plots/RegPendulum-v0")
    assert list(env.action_space.low) == [-2.0] and list(env.action_space.high) == [2.0]


def test_the_sketch_saves_episodes_over_seeds():
    # The paper's continuous result: starting the repeated subtask from the
    # first instance's actions needs fewer episodes than random starts.
    demo = pendulum_demo()
    env = gymnasium.make("Pendulum-v1")
    seeded = [plots.learn(env, demo=demo, agent="cobyla-sketch", seed=s) for s in range(1, 11)]
    random = [plots.learn(env, demo=demo, agent="cobyla", seed=s) for s in range(1, 11)]
    assert all(run.learned for run in seeded + random)
    assert sum(run.episodes for run in seeded) < sum(run.episodes for run in random)


def test_no_agent_named_is_cobyla_sketch_with_a_sketch_and_cobyla_without():
    # cobyla-sketch needs a sketch with its alignment: a demo recorded from a
    # plain plan learns with cobyla rather than being refused, as plots-run
    # chooses (plots::default_agent_for).
    env = gymnasium.make("Pendulum-v1")
    sketched = plots.learn(env, demo=pendulum_demo(), seed=1)
    plain_demo = plots.record_demonstration(env, plan=[a for _, block in PENDULUM_BLOCKS for a in block],
                                            tolerance=TOLERANCE)
    plain = plots.learn(env, demo=plain_demo, seed=1)
    assert (sketched.agent, plain.agent) == ("cobyla-sketch", "cobyla")
    assert plain.learned
    named = plots.learn(env, demo=plain_demo, agent="cobyla", seed=1)
    assert (plain.episodes, plain.steps) == (named.episodes, named.steps)


def test_mountain_car_continuous_learns_from_a_plan():
    # Inside the box: a demo at full throttle leaves the step-by-step search
    # no room to make up for what an earlier step's match (within
    # tolerance, not exact) left behind, and it gives up.
    plan = [[0.8]] * 10 + [[-0.6]] * 10
    demo = plots.record_demonstration("MountainCarContinuous-v0", plan=plan, tolerance=1e-4)
    result = plots.learn("MountainCarContinuous-v0", demo=demo, agent="cobyla", seed=2)
    assert result.learned and len(result.plan) == 20


def test_a_continuous_environment_written_in_python():
    class Cart:
        """A point on a line: the action is a velocity in [-1, 1]."""

        name = "cart"
        action_lower, action_upper = [-1.0], [1.0]

        def reset(self):
            self.x = 0.0
            return [self.x]

        def step(self, action):
            self.x += 0.1 * action[0]
            return [self.x]

    demo = plots.record_demonstration(Cart, plan=[0.5, 0.5, -1.0], tolerance=1e-3)
    assert demo.environment == "cart" and [round(o[0], 12) for o in demo.observations] == [0.0, 0.05, 0.1, 0.0]
    result = plots.learn(Cart, demo=demo, agent="cobyla")
    assert result.learned and result.plan[2][0] == pytest.approx(-1.0, abs=0.01 / 0.1 + 1e-9)


def test_continuous_errors_name_the_problem():
    with pytest.raises(plots.InputError, match="tolerance: a continuous demonstration needs one"):
        plots.record_demonstration("Pendulum-v1", plan=[[1.0]])
    with pytest.raises(plots.InputError, match="tolerance: only continuous environments"):
        plots.record_demonstration("FrozenLake-v1", plan=[1], tolerance=0.1)
    with pytest.raises(plots.InputError, match=r"plan: action 1 is 'up', not a vector of numbers"):
        plots.record_demonstration("Pendulum-v1", plan=[[1.0], "up"], tolerance=0.1)
    with pytest.raises(plots.ActionOutOfRange, match="3"):
        plots.record_demonstration("Pendulum-v1", plan=[[3.0]], tolerance=0.1)
    demo = pendulum_demo()
    with pytest.raises(plots.InputError, match="field 'environment' is 'Pendulum-v1' but the environment is "
                                               "'MountainCarContinuous-v0'"):
        plots.learn("MountainCarContinuous-v0", demo=demo)
    with pytest.raises(plots.InputError, match="has no registered demonstration"):
        plots.learn("Pendulum-v1")
    with pytest.raises(plots.InputError, match="continuous environment takes a registered agent spec"):
        plots.learn("Pendulum-v1", demo=demo, agent=object)


def test_a_nondeterministic_continuous_environment_is_named_when_its_demo_is_recorded():
    class Windy:
        """Its wind comes from a generator nothing reseeds."""

        action_lower, action_upper = [-1.0], [1.0]

        def __init__(self):
            self.random = np.random.default_rng()

        def reset(self):
            self.x = 0.0
            return [self.x]

        def step(self, action):
            self.x += action[0] + self.random.normal() * 1e-3
            return [self.x]

    with pytest.raises(plots.ContractError, match=r"'Windy' is not deterministic.*step 0 \(action \[0\.5"):
        plots.record_demonstration(Windy, plan=[[0.5], [0.5]], tolerance=0.1)


def test_check_says_where_a_continuous_environment_is_checked():
    with pytest.raises(plots.InputError, match="checked when its demonstration is recorded"):
        plots.check("Pendulum-v1")


BROKEN_CART = '''
import plots

class Cart:
    action_lower, action_upper = [-1.0], [1.0]

    def reset(self):
        self.x = 0.0
        return [self.x]

    def step(self, action):
        if action[0] < 0:
            raise ZeroDivisionError("a push backwards")
        self.x += action[0]
        return [self.x]

demo = plots.record_demonstration(Cart, plan=[0.5, 0.5], tolerance=1e-3)
try:
    plots.learn(Cart, demo=demo, agent="cobyla", seed=3)
except ZeroDivisionError as error:
    print("raised:", error)
'''


def test_an_exception_of_a_continuous_python_environment_reaches_the_caller_and_holds_nothing_after():
    # cobyla's random starts push backwards within a few episodes (seed 3).
    run = subprocess.run([sys.executable, "-c", BROKEN_CART], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == "raised: a push backwards"
    # Nothing the exception's frames held outlives the interpreter.
    assert "leaked" not in run.stderr, run.stderr


def test_the_pendulum_example_reports_what_plots_learn_gives():
    example = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python" / "pendulum.py"
    run = subprocess.run([sys.executable, str(example), "--seeds", "3"], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    demo = plots.record_demonstration("Pendulum-v1", blocks=PENDULUM_BLOCKS, tolerance=TOLERANCE)
    assert report["horizon"] == demo.horizon and report["learned"] == {"cobyla-sketch": 3, "cobyla": 3}
    for agent in ("cobyla-sketch", "cobyla"):
        episodes = [plots.learn("Pendulum-v1", demo=demo, agent=agent, seed=s).episodes for s in (1, 2, 3)]
        assert report["mean_episodes"][agent] == sum(episodes) / 3

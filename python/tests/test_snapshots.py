"""Snapshots for environments written in Python: snapshot() and
restore(value) let the runner start an episode after the matched prefix
instead of replaying it, with the same episodes and plan as without."""

import pytest

import plots

HORIZON = 200


class Lock:
    """A 200-step combination lock: each step, one of three actions (a fixed
    pseudo-random one) turns the dial on, the others leave it where it is."""

    name = "lock"
    num_actions = 3

    def __init__(self):
        self.position = 0

    def reset(self):
        self.position = 0
        return [self.position]

    def step(self, action):
        if action == (self.position * 7 + 1) % 3:
            self.position += 1
        return [self.position]


class SnapshotLock(Lock):
    def snapshot(self):
        return self.position

    def restore(self, position):
        self.position = position


def lock_demo():
    env, plan = Lock(), []
    env.reset()
    while len(plan) < HORIZON:
        for action in range(3):
            before = env.position
            if env.step(action)[0] > before:
                plan.append(action)
                break
    return plots.record_demonstration(Lock, plan=plan)


@pytest.mark.parametrize("agent", ["bps", "nosketch"])
def test_snapshots_give_the_same_run_for_a_fraction_of_the_simulator_steps(agent):
    demo = lock_demo()
    replayed = plots.learn(Lock, agent=agent, demo=demo, seed=1)
    restored = plots.learn(SnapshotLock, agent=agent, demo=demo, seed=1)
    assert replayed.learned and restored.learned
    assert (restored.episodes, restored.steps, restored.plan) == (replayed.episodes, replayed.steps, replayed.plan)
    # Without snapshots every episode replays its prefix: about episodes x H / 2.
    assert replayed.simulator_steps > replayed.episodes * HORIZON // 4
    # With them an episode restores the prefix and takes one step: learning
    # simulates within twice episodes + H. The verification then replays the
    # plan on two fresh instances, 2 H more.
    verification = 2 * HORIZON
    assert restored.simulator_steps - verification <= 2 * (restored.episodes + HORIZON)


def test_the_contract_checks_snapshots_of_a_python_environment():
    class Forgetful(SnapshotLock):
        def restore(self, position):
            self.position = 0  # restores nothing

    report = plots.check(SnapshotLock, demo=lock_demo())
    assert report.passed, report.text()
    broken = plots.check(Forgetful, demo=lock_demo())
    assert not broken.passed and any("snapshot" in c.name for c in broken.checks if not c.passed), broken.text()


def test_a_gymnasium_environment_opts_in_to_snapshots():
    pytest.importorskip("gymnasium")
    plan = [1, 1, 2, 2, 1, 2]
    plain = plots.GymnasiumEnvironment("FrozenLake-v1", is_slippery=False)
    snapshots = plots.GymnasiumEnvironment("FrozenLake-v1", is_slippery=False, snapshots=True)
    demo = plots.record_demonstration(plain, plan=plan)
    replayed = plots.learn(plain, agent="bps", demo=demo, seed=2)
    restored = plots.learn(snapshots, agent="bps", demo=demo, seed=2)
    assert (restored.episodes, restored.plan) == (replayed.episodes, replayed.plan) and restored.plan == plan
    assert restored.simulator_steps < replayed.simulator_steps

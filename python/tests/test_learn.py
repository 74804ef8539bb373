"""plots.learn on registered environments (against plots-run) and on
environments written in Python (the trampoline and its contract checks)."""

import json
import random
import signal
import subprocess
import sys
import threading

import pytest

import plots
from conftest import CORRIDOR_BLOCKS, RIGHT, Corridor


@pytest.mark.parametrize("environment,agent,seed", [
    ("island", "sketch", 1), ("island", "sketch", 7), ("gem", "bps", 3),
    ("chain(horizon=12,actions=3)", "bps", 5), ("cpr", "nosketch", 2),
])
def test_learn_gives_the_episodes_plots_run_gives(plots_run, environment, agent, seed):
    result = plots.learn(environment, agent=agent, seed=seed, max_episodes=30000)
    cli = subprocess.run([plots_run, "--env", environment, "--agent", agent, "--seed", str(seed),
                          "--max-episodes", "30000", "--json"], capture_output=True, text=True)
    assert cli.returncode in (0, 1), cli.stderr
    expected = json.loads(cli.stdout)
    assert (result.episodes, result.steps, result.outcome) == (expected["episodes"], expected["steps"],
                                                               expected["outcome"])
    assert result.plan == expected["plan"]
    assert result.plan_names == expected["plan_names"]
    assert result.backtracks == expected["backtracks"]
    assert result.agent_stats == expected["agent_stats"]
    assert result.demo_sha256 == expected["demo"]["sha256"]
    assert result.environment_parameters == expected["environment_parameters"]
    assert result.agent_parameters == expected["agent_parameters"]


@pytest.mark.parametrize("sketched", [True, False])
def test_no_agent_named_is_the_agent_plots_run_picks(plots_run, tmp_path, sketched):
    # Island's committed demo has a sketch; recorded again from the plan
    # that reproduces it, the same observations come without one.
    demo = plots.demonstration("island")
    if not sketched:
        demo = plots.record_demonstration("island", plan=plots.learn("island", agent="oracle", seed=1).plan)
        assert demo.observations == plots.demonstration("island").observations
    assert (demo.sketch is not None) == sketched
    path = tmp_path / "island.json"
    plots.save_demonstration(demo, str(path))
    result = plots.learn("island", demo=str(path), seed=3)
    cli = subprocess.run([plots_run, "--env", "island", "--demo", str(path), "--seed", "3", "--json"],
                         capture_output=True, text=True)
    assert cli.returncode == 0, cli.stderr
    expected = json.loads(cli.stdout)
    assert result.agent == expected["agent"] == plots.default_agent(demo) == ("sketch" if sketched else "nosketch")
    assert (result.episodes, result.plan, result.agent_stats) == (expected["episodes"], expected["plan"],
                                                                  expected["agent_stats"])
    # The demo given as an object chooses as its file does.
    assert plots.learn("island", demo=demo, seed=3).agent == result.agent


def test_learn_result_holds_the_plan_with_action_names():
    result = plots.learn("island", agent="sketch", seed=1)
    assert result.learned and result.outcome == "learned"
    assert len(result.plan) == result.horizon == plots.demonstration("island").horizon
    assert result.plan_names == [result.action_names[a] for a in result.plan]
    assert isinstance(result.agent_stats, dict) and all(isinstance(v, int) for v in result.agent_stats.values())
    assert result.episodes >= 1 and result.steps >= result.horizon
    assert json.loads(result.to_json())["episodes"] == result.episodes


def test_a_gymnasium_environment_learns_on_its_spec():
    gymnasium = pytest.importorskip("gymnasium")
    env = gymnasium.make("plots/Chain-v0", horizon=10, actions=3)
    by_env = plots.learn(env.unwrapped, agent="bps", seed=4)
    by_spec = plots.learn("chain(actions=3,horizon=10)", agent="bps", seed=4)
    assert (by_env.episodes, by_env.plan) == (by_spec.episodes, by_spec.plan)
    assert by_env.environment_parameters == by_spec.environment_parameters
    assert (by_env.environment_parameters["horizon"], by_env.environment_parameters["actions"]) == (10, 3)


def corridor_demo():
    return plots.record_demonstration(Corridor, blocks=CORRIDOR_BLOCKS, environment_name="corridor")


# The paper's tabular baselines key their tables by the observation alone
# (their registry descriptions say so): on an aliased procedure, where one
# observation is followed by two different ones, no such policy reproduces
# the demonstration, which is the paper's point about them.
OBSERVATION_KEYED_AGENTS = {"rmax", "ucb"}


def test_the_observation_keyed_agents_are_registered_as_such():
    for agent in OBSERVATION_KEYED_AGENTS:
        description = plots.agent_info(agent)["description"]
        assert "states are observations" in description or "per observed state" in description


@pytest.mark.parametrize("agent", plots.agents())
def test_every_discrete_agent_learns_a_python_environment(agent):
    # Out to the end of the corridor: no observation repeats, so every agent
    # learns it, the observation-keyed ones included.
    demo = plots.record_demonstration(Corridor, blocks=[("out", [RIGHT, RIGHT, RIGHT])], environment_name="corridor")
    result = plots.learn(Corridor, agent=agent, demo=demo, seed=1, max_episodes=20000)
    assert result.learned, (agent, result.outcome, result.episodes)
    assert result.plan == [RIGHT, RIGHT, RIGHT]


@pytest.mark.parametrize("agent", plots.agents())
def test_every_discrete_agent_on_an_aliased_python_environment(agent):
    demo = corridor_demo()
    if agent in OBSERVATION_KEYED_AGENTS:
        result = plots.learn(Corridor, agent=agent, demo=demo, seed=1, max_episodes=2000)
        assert not result.learned and result.outcome in ("budget_exhausted", "gave_up", "no_plan_exists")
        return
    result = plots.learn(Corridor, agent=agent, demo=demo, seed=1, max_episodes=20000)
    assert result.learned, (agent, result.outcome, result.episodes)
    # The plan must really reproduce the demonstration on a fresh instance.
    env = Corridor()
    assert [env.reset()] + [env.step(a) for a in result.plan] == demo.observations
    assert result.plan_names == [Corridor.action_names[a] for a in result.plan]


def test_an_instance_is_driven_as_well_as_a_class():
    result = plots.learn(Corridor(), agent="bps", demo=corridor_demo(), seed=2)
    assert result.learned and result.plan == [2, 2, 0, 0, 2]


def test_episodes_on_a_python_environment_are_counted_by_the_runner():
    # bps over 3 actions and H = 5 searches depth-first: its episodes and steps
    # are the same whether the environment is in C++ or Python, so compare
    # with a second run rather than a constant, and with the counted resets.
    resets = []

    class Counting(Corridor):
        def reset(self):
            resets.append(1)
            return super().reset()

    result = plots.learn(Counting, agent="bps", demo=corridor_demo(), seed=1, check=False)
    # Besides one reset per episode: the trampoline's probe reads the
    # observation size from a reset (Corridor declares no observation_size),
    # the runner checks that the demo fits a probe instance, and it verifies
    # the plan on two fresh instances.
    assert len(resets) == result.episodes + 4
    again = plots.learn(Corridor, agent="bps", demo=corridor_demo(), seed=1)
    assert (again.episodes, again.steps) == (result.episodes, result.steps)


class Nondeterministic(Corridor):
    def __init__(self):
        super().__init__()
        self.random = random.Random()

    def step(self, action):
        observation = super().step(action)
        return [observation[0] + self.random.choice([0, 0, 1])]


class LeakingReset(Corridor):
    """reset() puts the position back but not the worn-out motor: after six
    moves in total the corridor stops moving."""

    def __init__(self):
        super().__init__()
        self.moves = 0

    def step(self, action):
        self.moves += 1
        if self.moves > 6:
            return [self.position]
        return super().step(action)


def test_a_nondeterministic_python_environment_is_named_as_such_with_the_step():
    with pytest.raises(plots.ContractError, match=r"'corridor' is not deterministic: step \d+ \(the actions \[[0-9, ]+\] "
                                                  r"from reset\(\)\) gave \[\d\] on one fresh instance and \[\d\] on "
                                                  r"another") as raised:
        plots.learn(Nondeterministic, agent="sketch", demo=corridor_demo())
    assert "leaves state behind" not in str(raised.value)


def test_recording_on_a_nondeterministic_environment_is_refused_naming_the_step():
    # Each recording draws its own noise: some pair of the 20 differs.
    with pytest.raises(plots.ContractError, match=r"not deterministic: recording the plan twice on fresh instances, "
                                                  r"step \d+ \(action 2\) gave"):
        for _ in range(20):
            plots.record_demonstration(Nondeterministic, plan=[RIGHT] * 8)


def test_a_reset_that_leaks_state_raises_contract_error_naming_reset():
    with pytest.raises(plots.ContractError, match="reset\\(\\) leaves state behind"):
        plots.learn(LeakingReset, agent="sketch", demo=corridor_demo())


def test_the_runner_itself_catches_nondeterminism_without_the_check():
    # Without the conformance check, the runner's own verification on a fresh
    # instance finds the plan does not replay (the leak makes a fresh
    # instance behave unlike the tired one), or the search fails to learn.
    result_or_error = None
    try:
        result_or_error = plots.learn(LeakingReset, agent="bps", demo=corridor_demo(), check=False, max_episodes=500)
    except plots.ContractError as error:
        assert "not deterministic" in str(error) or "diverges" in str(error)
        return
    assert not result_or_error.learned


def test_observations_of_the_wrong_length_raise_contract_error():
    class Growing(Corridor):
        observation_size = 1

        def step(self, action):
            return super().step(action) + ([7] if action == 0 else [])

    with pytest.raises(plots.ContractError, match="observation length|length 2"):
        plots.learn(Growing, agent="sketch", demo=corridor_demo())


def test_a_non_integer_observation_is_refused_by_position():
    class Strings(Corridor):
        def step(self, action):
            return [0, "x"][:1] if action else ["x"]

    with pytest.raises(plots.ContractError, match="element 0 is 'x'"):
        plots.learn(Strings, agent="bps", demo=corridor_demo(), check=False)


def test_an_exception_in_python_code_reaches_the_caller_as_itself():
    class Broken(Corridor):
        def step(self, action):
            raise ZeroDivisionError("the simulator divided by zero")

    with pytest.raises(ZeroDivisionError, match="divided by zero") as raised:
        plots.learn(Broken, agent="bps", demo=corridor_demo(), check=False)
    # The runner's context travels as a note: where in learning it happened.
    notes = getattr(raised.value, "__notes__", [])
    assert any("episode 1, step 0" in note and "step() raised this exception" in note for note in notes), notes


def test_bad_input_raises_input_error_which_is_a_value_error():
    with pytest.raises(plots.InputError, match="unknown|registered"):
        plots.learn("no-such-environment")
    with pytest.raises(ValueError):
        plots.learn("island", agent="no-such-agent")
    with pytest.raises(plots.InputError, match="pass demo="):
        plots.learn(Corridor)
    with pytest.raises(plots.InputError, match="field 'environment' is 'gem'"):
        plots.learn("island", demo=plots.demonstration("gem"))
    with pytest.raises(plots.InputError, match="horizon"):
        plots.learn("chain(horizon=x)")
    with pytest.raises(plots.ContractError, match="no reset\\(\\) and step\\(\\)"):
        plots.learn(object, demo=corridor_demo())

    class NoActions:
        def reset(self):
            return [0]

        def step(self, action):
            return [0]

    with pytest.raises(plots.ContractError, match="'NoActions' has no attribute 'num_actions'"):
        plots.learn(NoActions, demo=corridor_demo())


def test_sketch_needs_a_sketch_and_says_so():
    demo = plots.record_demonstration(Corridor, plan=[2, 2, 0, 0, 2], environment_name="corridor")
    with pytest.raises(plots.InputError, match="sketch"):
        plots.learn(Corridor, agent="sketch", demo=demo)


def test_learning_releases_the_gil_so_another_thread_can_stop_it():
    # A budget no run reaches: only the stop token ends this run. The main
    # thread can request the stop only if learn() released the GIL; had it
    # not, the main thread could not return from Event.wait() while learn()
    # ran, and join() would time out. The progress callback says when the
    # first episodes have run.
    stop = plots.StopToken()
    running = threading.Event()
    results = []

    def on_progress(counts):
        if counts["episodes"] > 0:
            running.set()

    def run():
        # pg: the policy-gradient baseline does not learn this chain within
        # the budget, where the search agents and rmax, linear in H, would
        # learn before the stop arrives.
        results.append(plots.learn("chain(horizon=50000,actions=5)", agent="pg", seed=1,
                                   max_episodes=10**12, stop=stop, progress=on_progress))

    thread = threading.Thread(target=run)
    thread.start()
    assert running.wait(timeout=120)
    stop.request_stop()
    thread.join(timeout=120)
    assert not thread.is_alive()
    assert results[0].outcome == "stopped" and 0 < results[0].episodes < 10**12


def test_an_exception_in_the_progress_callback_stops_the_run_and_is_raised():
    seen = []

    def on_progress(counts):
        seen.append(counts)
        raise OverflowError("enough")

    with pytest.raises(OverflowError, match="enough"):
        plots.learn("chain(horizon=20000,actions=5)", agent="bps", max_episodes=10**12, progress=on_progress)
    assert len(seen) == 1 and set(seen[0]) == {"episodes", "steps", "longest_matched", "horizon", "wall_seconds"}


def test_ctrl_c_stops_learning_with_keyboard_interrupt():
    # rmax never learns Piano (docs/piano.md), so with this budget the run is
    # still going when the signal arrives, however fast the machine (bps on
    # a 20000-step chain could finish in the moment between "running" and
    # the signal).
    script = ("import sys, plots\n"
              "def ready(counts):\n"
              "    if counts['episodes'] > 0: print('running', flush=True)\n"
              "plots.learn('piano', agent='rmax', max_episodes=10**12, progress=ready)\n")
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert child.stdout.readline().strip() == "running"
        child.send_signal(signal.SIGINT)
        _, stderr = child.communicate(timeout=120)
    finally:
        child.kill()
    assert "KeyboardInterrupt" in stderr and child.returncode != 0


def test_learners_on_threads_give_what_they_give_alone():
    specs = [("island", "sketch", 1), ("gem", "bps", 2), ("island", "bps", 3), ("gem", "sketch", 4)]
    alone = [plots.learn(e, agent=a, seed=s).episodes for e, a, s in specs]
    together = [None] * len(specs)

    def run(i):
        e, a, s = specs[i]
        together[i] = plots.learn(e, agent=a, seed=s).episodes

    threads = [threading.Thread(target=run, args=(i,)) for i in range(len(specs))]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert together == alone


def test_check_reports_each_contract_check():
    report = plots.check("island")
    assert report.passed and {c.name for c in report.checks} >= {"deterministic", "reset restores the initial state"}
    leaking = plots.check(LeakingReset, demo=corridor_demo())
    assert not leaking.passed
    assert [c.name for c in leaking.checks if not c.passed][0] == "reset restores the initial state"


def test_continuous_learning_on_the_arm():
    result = plots.learn("arm", agent="cobyla-sketch", seed=1, max_episodes=20000)
    assert isinstance(result, plots.ContinuousLearnResult)
    assert result.learned and len(result.plan) == result.horizon
    assert all(d <= result.tolerance for d in result.distances)


def test_the_arm_takes_parameters_in_its_spec():
    result = plots.learn("arm(speed_limit=1.5,bowl_radius=0.25)", agent="cobyla-sketch", seed=1)
    assert result.learned and result.environment == "arm"
    assert result.environment_parameters["speed_limit"] == 1.5
    assert result.environment_parameters["bowl_radius"] == 0.25
    assert all(abs(value) <= 1.5 for action in result.plan for value in action)
    # The same spec through the registered environment, and its demonstration
    # recorded from the expert plan on that arm.
    arm = plots.ContinuousEnvironment("arm(forearm_length=0.85)")
    assert arm.spec == "arm(forearm_length=0.85)"
    assert arm.demonstration().observations != plots.ContinuousEnvironment("arm").demonstration().observations
    assert plots.learn(arm, agent="cobyla-sketch", seed=1).environment_parameters["forearm_length"] == 0.85
    with pytest.raises(plots.InputError, match="speed_limit 1 rad/s is below the expert plan's fastest"):
        plots.learn("arm(speed_limit=1)")
    with pytest.raises(plots.InputError, match="has no parameter 'elbow'"):
        plots.ContinuousEnvironment("arm(elbow=1)")

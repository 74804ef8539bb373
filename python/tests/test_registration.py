"""Components written in Python registered by name (plots.register_agent,
plots.register_environment): the name reaches plots.learn, plots.bench on
every executor (a worker process re-creates the registration), Gymnasium
and plots.check; bad names and duplicates are refused, naming the problem.

The registry lives as long as the process, so every test registers names of
its own."""

import concurrent.futures
import functools
import multiprocessing
import subprocess
import sys

import pytest

import plots
from conftest import CORRIDOR_BLOCKS, Corridor
from test_python_agent import example_module

DepthFirst = example_module().DepthFirst


class RegisteredCorridor(Corridor):
    """Corridor under a module-level name of its own, so that a worker
    process started from nothing (spawn) can import it."""


class RegisteredDepthFirst(DepthFirst):
    """The example's agent under a name this module defines, for the same
    reason."""


def corridor_demo(name):
    return plots.record_demonstration(Corridor, blocks=CORRIDOR_BLOCKS, environment_name=name)


def comparable(rows):
    """Rows without what depends on the machine (wall time) or the build."""
    return [{k: v for k, v in row.items() if k not in ("wall_seconds", "git_commit")} for row in rows]


def test_a_registered_agent_runs_by_name_as_it_runs_given_directly():
    plots.register_agent("reg-dfs", RegisteredDepthFirst, reads="observations", family="plan_search",
                         description="the example's depth-first search")
    info = plots.agent_info("reg-dfs")
    assert info["reads"] == "observations" and info["family"] == "plan_search" and info["kind"] == "discrete"
    assert "reg-dfs" in plots.agents()
    for seed in (1, 2):
        by_name = plots.learn("island", agent="reg-dfs", seed=seed)
        given = plots.learn("island", agent=RegisteredDepthFirst, seed=seed)
        assert by_name.learned and by_name.agent == "reg-dfs"
        assert (by_name.episodes, by_name.steps, by_name.plan) == (given.episodes, given.steps, given.plan)


def test_what_an_agent_reads_decides_where_it_applies():
    plots.register_agent("reg-reads-sketch", RegisteredDepthFirst, reads="sketch")
    assert plots.agent_info("reg-reads-sketch")["reads"] == "sketch"
    # chain's demo has no sketch: an agent that reads one does not apply,
    # as plots-bench reports sketch there.
    rows = plots.bench(["chain", "island"], ["reg-reads-sketch", "sketch"], seeds=1, max_episodes=2000,
                       progress=False)
    outcome = {(row["environment"], row["agent"]): row["outcome"] for row in rows}
    assert outcome[("chain", "reg-reads-sketch")] == "not_applicable" == outcome[("chain", "sketch")]
    assert outcome[("island", "reg-reads-sketch")] == "learned"
    assert {row["reads"] for row in rows} == {"sketch"}


@pytest.fixture(scope="module")
def registered_pair():
    """A Python environment and a Python agent, registered once for the
    executor tests."""
    plots.register_environment("reg-corridor", RegisteredCorridor, demo=corridor_demo("reg-corridor"),
                               description="the corridor of conftest.py")
    plots.register_agent("reg-exec-dfs", RegisteredDepthFirst)
    return ["reg-corridor", "island"], ["reg-exec-dfs", "bps"]


def test_a_registered_environment_learns_checks_and_is_a_gymnasium_environment(registered_pair):
    assert "reg-corridor" in plots.environments()
    result = plots.learn("reg-corridor", agent="sketch")
    assert result.learned and result.plan == [2, 2, 0, 0, 2] and result.environment == "reg-corridor"
    report = plots.check("reg-corridor")
    assert report.passed, report.text()
    gymnasium = pytest.importorskip("gymnasium")
    # A Gymnasium environment registered by name (a factory: fresh
    # instances); without render_mode="ansi" it draws nothing, which the
    # contract asks of no environment written in Python.
    lake = functools.partial(gymnasium.make, "FrozenLake-v1", is_slippery=False)
    plots.register_environment("reg-lake", lake, demo=plots.record_demonstration(lake, plan=[1, 1, 2, 2, 1, 2],
                                                                                  environment_name="reg-lake"))
    report = plots.check("reg-lake")
    assert report.passed, report.text()
    assert plots.learn("reg-lake", agent="bps").learned
    env = gymnasium.make("plots/RegCorridor-v0")
    observation, _ = env.reset(seed=0)
    rewards = [env.step(action)[1] for action in [2, 2, 0, 0, 2]]
    assert list(observation) == [0] and rewards == [1.0] * 5


@pytest.mark.parametrize("make_executor", [
    None,
    lambda: concurrent.futures.ThreadPoolExecutor(max_workers=2),
    # spawn: a fresh interpreter that has registered nothing, so the worker
    # must re-create both registrations from what the job carries.
    lambda: concurrent.futures.ProcessPoolExecutor(max_workers=2, mp_context=multiprocessing.get_context("spawn")),
], ids=["engine-threads", "thread-pool", "spawned-processes"])
def test_registered_components_run_on_every_executor(registered_pair, make_executor):
    environments, agents = registered_pair
    reference = plots.bench(environments, agents, seeds=2, max_episodes=5000, threads=2, progress=False)
    assert all(row["outcome"] == "learned" for row in reference)
    assert {row["environment"] for row in reference} == set(environments)
    if make_executor is None:
        return
    with make_executor() as executor:
        spread = plots.bench(environments, agents, seeds=2, max_episodes=5000, executor=executor, progress=False)
    assert comparable(spread) == comparable(reference)


def test_registered_components_run_on_a_dask_cluster(registered_pair):
    distributed = pytest.importorskip("distributed", reason="dask's distributed is not installed here")
    environments, agents = registered_pair
    reference = plots.bench(environments, agents, seeds=2, max_episodes=5000, progress=False)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        spread = plots.bench(environments, agents, seeds=2, max_episodes=5000, executor=client.get_executor(),
                             progress=False)
    assert comparable(spread) == comparable(reference)


def test_a_factory_a_worker_process_cannot_import_is_refused_before_anything_runs():
    plots.register_agent("reg-lambda", lambda: RegisteredDepthFirst())
    with concurrent.futures.ProcessPoolExecutor(max_workers=1) as executor:
        with pytest.raises(plots.InputError, match="agent 'reg-lambda': its factory .*does not pickle.*top level"):
            plots.bench(["island"], ["reg-lambda"], executor=executor, progress=False)
    # Threads share the process: there it runs.
    with concurrent.futures.ThreadPoolExecutor(max_workers=1) as executor:
        assert plots.bench(["island"], ["reg-lambda"], executor=executor, progress=False)[0]["outcome"] == "learned"


class RegisteredCart:
    """A point on a line, written in Python: the action is a velocity in
    [-1, 1] (a continuous environment)."""

    action_lower, action_upper = [-1.0], [1.0]

    def reset(self):
        self.x = 0.0
        return [self.x]

    def step(self, action):
        self.x += 0.1 * action[0]
        return [self.x]


CART_BLOCKS = [("right", [[0.5]] * 3), ("back", [[-1.0]] * 2), ("right", [[0.5]] * 3)]


def cart_demo(name):
    return plots.record_demonstration(RegisteredCart, blocks=CART_BLOCKS, tolerance=1e-3, environment_name=name)


def test_a_registered_continuous_environment_learns_by_name_as_it_learns_given_directly():
    demo = cart_demo("reg-cart")
    plots.register_environment("reg-cart", RegisteredCart, demo=demo, description="a point on a line")
    assert "reg-cart" in plots.continuous_environments() and "reg-cart" not in plots.environments()
    info = plots.environment_info("reg-cart")
    assert info["kind"] == "continuous" and info["description"] == "a point on a line"
    for agent in ("cobyla", "cobyla-sketch"):
        by_name = plots.learn("reg-cart", agent=agent, seed=2)
        given = plots.learn(RegisteredCart, agent=agent, demo=demo, seed=2, environment_name="reg-cart")
        assert isinstance(by_name, plots.ContinuousLearnResult)
        assert by_name.learned and by_name.agent == agent and by_name.environment == "reg-cart"
        assert (by_name.episodes, by_name.steps, by_name.plan) == (given.episodes, given.steps, given.plan)
    # No agent named: the continuous default, as for the arm.
    assert plots.learn("reg-cart", seed=2).agent == "cobyla-sketch"
    # The registered demonstration is the one given, sketch included.
    assert plots.ContinuousEnvironment("reg-cart").demonstration().sketch == ["right", "back", "right"]
    # plots.check runs the discrete contract; the continuous one was checked
    # when the demo was recorded (twice, bit for bit) and registered (it fits).
    with pytest.raises(plots.InputError, match="checked when its demonstration is recorded"):
        plots.check("reg-cart")
    gymnasium = pytest.importorskip("gymnasium")
    env = gymnasium.make("plots/RegCart-v0")
    env.reset(seed=0)
    learned = plots.learn("reg-cart", agent="cobyla-sketch", seed=2)
    rewards = [env.step(action)[1] for action in learned.plan]
    assert rewards == [1.0] * demo.horizon


def test_a_continuous_registration_takes_a_continuous_demo_that_fits():
    with pytest.raises(plots.InputError, match="a Demonstration for the continuous environment 'reg-cart-kind'.*"
                                               "ContinuousDemonstration"):
        plots.register_environment("reg-cart-kind", RegisteredCart, demo=corridor_demo("reg-cart-kind"))
    with pytest.raises(plots.InputError, match="a ContinuousDemonstration for the discrete environment"):
        plots.register_environment("reg-corridor-kind", RegisteredCorridor, demo=cart_demo("reg-corridor-kind"))
    with pytest.raises(plots.InputError, match="field 'environment' is 'elsewhere' but the environment is "
                                               "'reg-cart-mismatch'"):
        plots.register_environment("reg-cart-mismatch", RegisteredCart, demo=cart_demo("elsewhere"))
    # A demo whose start the environment does not reproduce is refused now.
    class FarCart(RegisteredCart):
        def reset(self):
            self.x = 5.0
            return [self.x]

    far = plots.record_demonstration(FarCart, plan=[0.5], tolerance=1e-3, environment_name="reg-cart-far")
    with pytest.raises(plots.InputError, match="reg-cart-far|reset|initial"):
        plots.register_environment("reg-cart-far", RegisteredCart, demo=far)
    with pytest.raises(plots.InputError, match="environment name 'arm' is already registered"):
        plots.register_environment("arm", RegisteredCart, demo=cart_demo("arm"))
    assert not {"reg-cart-kind", "reg-corridor-kind", "reg-cart-mismatch", "reg-cart-far"} & (
        set(plots.environments()) | set(plots.continuous_environments()))


def test_bad_registrations_are_input_errors_naming_the_problem():
    plots.register_agent("reg-once", RegisteredDepthFirst)
    with pytest.raises(plots.InputError, match="agent name 'reg-once' is already registered"):
        plots.register_agent("reg-once", RegisteredDepthFirst)
    with pytest.raises(plots.InputError, match="agent name 'bps' is already registered"):
        plots.register_agent("bps", RegisteredDepthFirst)
    with pytest.raises(plots.InputError, match="agent name 'two words'.*letters, digits"):
        plots.register_agent("two words", RegisteredDepthFirst)
    with pytest.raises(plots.InputError, match="agent name ''"):
        plots.register_agent("", RegisteredDepthFirst)
    with pytest.raises(plots.InputError, match="reads: 'everything' is not one of"):
        plots.register_agent("reg-bad-reads", RegisteredDepthFirst, reads="everything")
    with pytest.raises(plots.InputError, match="family: 'genius' is not one of"):
        plots.register_agent("reg-bad-family", RegisteredDepthFirst, family="genius")
    with pytest.raises(plots.InputError, match="is not callable"):
        plots.register_agent("reg-not-callable", 3)
    assert "reg-bad-reads" not in plots.agents() and "reg-not-callable" not in plots.agents()

    with pytest.raises(plots.InputError, match="environment name 'island' is already registered"):
        plots.register_environment("island", RegisteredCorridor, demo=corridor_demo("island"))
    with pytest.raises(plots.InputError, match="field 'environment' is 'elsewhere' but the environment is "
                                               "'reg-mismatch'.*environment_name='reg-mismatch'"):
        plots.register_environment("reg-mismatch", RegisteredCorridor, demo=corridor_demo("elsewhere"))
    with pytest.raises(plots.InputError, match="demo: expected a plots.Demonstration or a file path"):
        plots.register_environment("reg-no-demo", RegisteredCorridor, demo=None)
    with pytest.raises(plots.InputError, match="'island' is registered already"):
        plots.register_environment("reg-spec", "island", demo=corridor_demo("reg-spec"))
    # A demo the environment does not reproduce from its start is refused now.
    wrong_start = plots.Demonstration("reg-wrong-start", [[3], [2]])
    with pytest.raises(plots.InputError, match="reg-wrong-start|initial observation|reset"):
        plots.register_environment("reg-wrong-start", RegisteredCorridor, demo=wrong_start)
    assert not {"reg-mismatch", "reg-no-demo", "reg-spec", "reg-wrong-start"} & set(plots.environments())


def test_what_registered_entries_hold_is_released_at_exit():
    script = ("import plots\n"
              "class Walk:\n"
              "    num_actions = 2\n"
              "    def reset(self):\n"
              "        self.x = 0\n"
              "        return [self.x]\n"
              "    def step(self, action):\n"
              "        self.x += action\n"
              "        return [self.x]\n"
              "class Ones:\n"
              "    def start(self, task): pass\n"
              "    def begin_episode(self): return True\n"
              "    def propose(self, step, observation, rng): return 1\n"
              "    def observe(self, step, action, observation, matched): pass\n"
              "demo = plots.record_demonstration(Walk, plan=[1, 1], environment_name='walk')\n"
              "plots.register_environment('walk', Walk, demo=demo)\n"
              "plots.register_agent('ones', Ones)\n"
              "print(plots.learn('walk', agent='ones').outcome)\n"
              "class Cart:\n"
              "    action_lower, action_upper = [-1.0], [1.0]\n"
              "    def reset(self):\n"
              "        self.x = 0.0\n"
              "        return [self.x]\n"
              "    def step(self, action):\n"
              "        self.x += action[0]\n"
              "        return [self.x]\n"
              "cart_demo = plots.record_demonstration(Cart, plan=[0.5], tolerance=1e-3, environment_name='cart')\n"
              "plots.register_environment('cart', Cart, demo=cart_demo)\n"
              "print(plots.learn('cart', agent='cobyla').outcome)\n")
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0 and run.stdout.split() == ["learned", "learned"], run.stderr
    # The registry outlives the interpreter; the Python objects its entries
    # hold (and what their modules hold: `demo`, `cart_demo`) must not.
    assert "leaked" not in run.stderr, run.stderr


def test_a_registered_agents_exception_on_a_thread_pool_reaches_the_caller_and_the_process_ends_cleanly():
    # Run in a process of its own: a copy of the exception left in the pool
    # thread's storage used to abort the process when the thread ended.
    script = ("import concurrent.futures, plots\n"
              "class Raising:\n"
              "    def start(self, task): pass\n"
              "    def begin_episode(self): return True\n"
              "    def propose(self, step, observation, rng): raise ZeroDivisionError('the agent divided')\n"
              "    def observe(self, step, action, observation, matched): pass\n"
              "plots.register_agent('raising', Raising)\n"
              "with concurrent.futures.ThreadPoolExecutor(2) as executor:\n"
              "    try:\n"
              "        plots.bench(['island'], ['raising'], seeds=2, executor=executor, progress=False)\n"
              "    except ZeroDivisionError as error:\n"
              "        print('raised:', error)\n"
              "try:\n"
              "    plots.bench(['island'], ['raising'], seeds=2, threads=2, progress=False)\n"
              "except ZeroDivisionError as error:\n"
              "    print('raised:', error)\n")
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert run.stdout.splitlines() == ["raised: the agent divided"] * 2
    assert "leaked" not in run.stderr, run.stderr

"""What makes the package feel like Python: values that pickle (so they cross
processes), argument errors as plots.InputError, Ctrl-C in plots.bench
keeping the finished rows, a user's exception reaching them as itself."""

import concurrent.futures
import json
import pickle
import signal
import subprocess
import sys

import pytest

import plots
from conftest import CORRIDOR_BLOCKS, Corridor


def test_results_demonstrations_and_reports_pickle_as_they_were():
    result = plots.learn("island", agent="sketch", seed=2, record_curve=True)
    again = pickle.loads(pickle.dumps(result))
    assert isinstance(again, plots.LearnResult)
    assert again.to_json(with_curve=True) == result.to_json(with_curve=True)
    assert (again.plan, again.plan_names, again.action_names, again.simulator_steps) == \
        (result.plan, result.plan_names, result.action_names, result.simulator_steps)
    assert again.agent_parameters == result.agent_parameters == {"hypotheses": 8}
    chain = plots.learn("chain(horizon=6,actions=3)", agent="bps", seed=1)
    chain_again = pickle.loads(pickle.dumps(chain))
    assert chain_again.environment_parameters == chain.environment_parameters
    assert (chain_again.environment_parameters["actions"], chain_again.environment_parameters["horizon"]) == (3, 6)
    assert chain_again.to_json() == chain.to_json()

    arm = plots.learn("arm", agent="cobyla-sketch", seed=1, max_episodes=20000)
    arm_again = pickle.loads(pickle.dumps(arm))
    assert arm_again.to_json() == arm.to_json() and arm_again.plan == arm.plan
    # The spec the report carries survives: the given parameters stay given.
    bowl = plots.learn("arm(bowl_radius=0.25)", agent="cobyla-sketch", seed=1)
    bowl_again = pickle.loads(pickle.dumps(bowl))
    assert json.loads(bowl_again.to_json())["environment_spec"] == "arm(bowl_radius=0.25)"
    assert bowl_again.to_json() == bowl.to_json()

    demo = plots.demonstration("island")
    demo_again = pickle.loads(pickle.dumps(demo))
    assert demo_again == demo and (demo_again.sha256, demo_again.source) == (demo.sha256, demo.source)
    recorded = plots.record_demonstration(Corridor, blocks=CORRIDOR_BLOCKS)
    assert pickle.loads(pickle.dumps(recorded)).to_json() == recorded.to_json()
    continuous = plots.ContinuousEnvironment("arm").demonstration()
    assert pickle.loads(pickle.dumps(continuous)).to_json() == continuous.to_json()

    report = plots.check("island")
    report_again = pickle.loads(pickle.dumps(report))
    assert report_again.text() == report.text() and bool(report_again)


def test_learn_runs_in_a_process_pool():
    specs = [("island", "sketch", 1), ("gem", "bps", 2)]
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as pool:
        futures = [pool.submit(plots.learn, e, agent=a, seed=s) for e, a, s in specs]
        results = [future.result() for future in futures]
        # An error crosses the process boundary as the plots exception it is.
        with pytest.raises(plots.InputError, match="no-such"):
            pool.submit(plots.learn, "no-such").result()
    assert [r.episodes for r in results] == [plots.learn(e, agent=a, seed=s).episodes for e, a, s in specs]


@pytest.mark.parametrize("call,match", [
    (lambda: plots.learn("island", seed=-1), "seed: -1 is less than 0"),
    (lambda: plots.learn("island", seed=1.5), "seed: 1.5 is not an integer"),
    (lambda: plots.learn("island", max_episodes=0), "max_episodes: 0 is less than 1"),
    (lambda: plots.learn(None), "environment: None"),
    (lambda: plots.learn(""), "empty spec"),
    (lambda: plots.learn("island", agent=""), "agent: '' is not an agent spec"),
    (lambda: plots.learn("island", stop=True), "stop: True is not a plots.StopToken"),
    (lambda: plots.learn("island", tolerance=0.1), "only continuous"),
    (lambda: plots.learn(Corridor, demo=plots.record_demonstration(Corridor, plan=[2]), environment_name=""),
     "environment_name: empty"),
    (lambda: plots.record_demonstration(Corridor, plan=[]), "plan= is empty"),
    (lambda: plots.record_demonstration(Corridor, plan=[2], environment_name=""), "environment_name: empty"),
    (lambda: plots.record_demonstration(Corridor, plan="22"), "not a sequence of actions"),
    (lambda: plots.check("island", seed=-3), "seed: -3"),
    (lambda: plots.bench(["island"], ["bps"], seeds=0), "seeds: 0"),
])
def test_argument_errors_are_input_errors(call, match):
    with pytest.raises(plots.InputError, match=match):
        call()


def test_an_exception_from_step_reaches_the_caller_as_itself_with_the_checks_on():
    class Broken(Corridor):
        def step(self, action):
            raise ZeroDivisionError("the simulator divided by zero")

    with pytest.raises(ZeroDivisionError, match="divided by zero"):
        plots.learn(Broken, agent="bps", demo=plots.record_demonstration(Corridor, plan=[2]))

    class BrokenAfterAWhile(Corridor):
        # Passes the determinism replay (two fresh instances, few steps each),
        # then fails inside the library's checks.
        def __init__(self):
            super().__init__()
            self.steps = 0

        def step(self, action):
            self.steps += 1
            if self.steps > 12:
                raise ZeroDivisionError("worn out")
            return super().step(action)

    with pytest.raises(ZeroDivisionError, match="worn out") as raised:
        plots.learn(BrokenAfterAWhile, agent="bps", demo=plots.record_demonstration(Corridor, plan=[2]))
    assert any("environment contract's check" in note for note in getattr(raised.value, "__notes__", []))


def test_bench_reports_progress():
    seen = []
    rows = plots.bench(["island"], ["bps"], seeds=3, progress=lambda done, total: seen.append((done, total)))
    assert len(rows) == 3 and seen and seen[-1] == (3, 3) and all(total == 3 for _, total in seen)


def test_ctrl_c_in_bench_keeps_the_finished_rows():
    # One engine thread: island's runs and piano's bps runs take milliseconds;
    # rmax, which never learns piano (docs/piano.md), takes about 2 s for its
    # 2,000,000-episode budget, so the signal arrives while it runs. The
    # engine starts no job after it (a job already running ends on its own:
    # the engine does not pass the stop to a run).
    script = (
        "import json, sys, plots\n"
        "def ready(done, total):\n"
        "    if done >= 2: print('running', flush=True)\n"
        "try:\n"
        "    plots.bench(['island', 'piano'], ['bps', 'rmax'], seeds=2, max_episodes=2000000, threads=1,\n"
        "                progress=ready)\n"
        "except plots.BenchInterrupted as stopped:\n"
        "    print(json.dumps({'rows': stopped.rows, 'total': stopped.total,\n"
        "                      'is_keyboard_interrupt': isinstance(stopped, KeyboardInterrupt)}))\n")
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert child.stdout.readline().strip() == "running"
        child.send_signal(signal.SIGINT)
        stdout, stderr = child.communicate(timeout=300)
    finally:
        child.kill()
    assert child.returncode == 0, stderr
    lines = [line for line in stdout.splitlines() if line.startswith("{")]
    outcome = json.loads(lines[-1])
    assert outcome["is_keyboard_interrupt"] and outcome["total"] == 8
    finished = outcome["rows"]
    assert 2 <= len(finished) < 8
    # The rows are the jobs' own, in job order: island's first.
    assert [(r["environment"], r["agent"], r["seed"]) for r in finished[:4]] == \
        [("island", "bps", 1), ("island", "bps", 2), ("island", "rmax", 1), ("island", "rmax", 2)][:len(finished[:4])]
    assert all("episodes" in r for r in finished)


def test_ctrl_c_while_waiting_on_an_executor_keeps_the_finished_rows():
    script = (
        "import concurrent.futures, json, plots\n"
        "def ready(done, total):\n"
        "    if done >= 2: print('running', flush=True)\n"
        "with concurrent.futures.ThreadPoolExecutor(max_workers=1) as pool:\n"
        "    try:\n"
        "        plots.bench(['island', 'piano'], ['bps', 'rmax'], seeds=2, max_episodes=2000000, executor=pool,\n"
        "                    progress=ready)\n"
        "    except plots.BenchInterrupted as stopped:\n"
        "        print(json.dumps({'rows': len(stopped.rows), 'total': stopped.total}), flush=True)\n")
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert child.stdout.readline().strip() == "running"
        child.send_signal(signal.SIGINT)
        stdout, stderr = child.communicate(timeout=300)
    finally:
        child.kill()
    assert child.returncode == 0, stderr
    outcome = json.loads([line for line in stdout.splitlines() if line.startswith("{")][-1])
    assert 2 <= outcome["rows"] < outcome["total"] == 8

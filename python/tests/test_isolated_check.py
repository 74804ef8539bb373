"""plots.check runs an environment written in Python in a child process: its
crash (here, a segfault that C code would cause) or hang is the failure of
the check that was running, and this interpreter goes on."""

import ctypes
import os

import plots
from conftest import CORRIDOR_BLOCKS, Corridor


def corridor_demo():
    return plots.record_demonstration(Corridor, blocks=CORRIDOR_BLOCKS, environment_name="corridor")


class SegfaultsOffTheDemo(Corridor):
    """Dies with SIGSEGV when it reaches position 3 by any path but the
    demonstration's, as an extension module with a bad pointer would."""

    def step(self, action):
        observation = super().step(action)
        if self.position == 3 and action == 2 and getattr(self, "_stayed", False):
            ctypes.string_at(0)  # reads address 0: SIGSEGV
        self._stayed = action == 1
        return observation

    def reset(self):
        self._stayed = False
        return super().reset()


class HangsOnStay(Corridor):
    def step(self, action):
        if action == 1:
            while True:
                pass
        return super().step(action)


def test_a_python_environment_that_segfaults_fails_a_check_and_the_interpreter_goes_on():
    parent = os.getpid()
    report = plots.check(SegfaultsOffTheDemo, demo=corridor_demo())
    assert os.getpid() == parent
    assert not report.passed
    failed = [c for c in report.checks if not c.passed]
    assert "SIGSEGV" in failed[0].problem, report.text()
    assert "step()" in failed[0].problem


def test_a_hang_is_a_failed_check_after_the_step_time_limit():
    report = plots.check(HangsOnStay, demo=corridor_demo(), step_timeout=1)
    failed = [c for c in report.checks if not c.passed]
    assert failed and "hung" in failed[0].problem, report.text()


def test_an_isolated_check_reports_what_an_in_process_one_does():
    demo = corridor_demo()
    isolated = plots.check(Corridor, demo=demo)
    here = plots.check(Corridor, demo=demo, isolate=False)
    assert [(c.name, c.passed, c.problem) for c in isolated.checks] == [(c.name, c.passed, c.problem)
                                                                        for c in here.checks]
    assert isolated.passed

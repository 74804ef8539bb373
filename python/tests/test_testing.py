"""plots.testing: the C++ test kit's agent contract checks and learning
targets, run on the example's agent written in Python, on broken ones (each
check must be able to fail) and through its registration."""

import random

import pytest

import plots
import plots.testing
from test_python_agent import example_module

DepthFirst = example_module().DepthFirst


class TestedDepthFirst(DepthFirst):
    """The example's agent, registered by the tests below."""


def test_the_example_agent_passes_the_agent_contract():
    report = plots.testing.check_agent(DepthFirst, "island")
    assert report.passed, report.text()
    assert [check.name for check in report.checks] == plots.testing.agent_contract_check_names()
    assert len(report.checks) == 5


def test_a_registered_agent_is_checked_by_name_as_its_entry_declares():
    plots.register_agent("testing-dfs", TestedDepthFirst, family="plan_search")
    assert plots.testing.check_agent("testing-dfs", "island").passed
    assert plots.testing.check_agent("bps", "chain(horizon=8,actions=3)").passed


class Unseeded(DepthFirst):
    """Draws from Python's global generator, which the run's seed does not
    seed: two runs with one seed differ."""

    def propose(self, step, observation, rng):
        return super().propose(step, observation, random.Random(random.random()))


class PeeksAtTheDemonstration(DepthFirst):
    """Tries the actions in order when it is shown the demonstration and in
    a random order otherwise, yet runs without it: it reads what it does
    not declare it needs."""

    def start(self, task):
        self.peeked = bool(task["demonstration"])
        super().start(task)

    def propose(self, step, observation, rng):
        return super().propose(step, observation, random.Random(0) if self.peeked else rng)


class OnlyWithRepeatedSteps(DepthFirst):
    """Trusts the runner to take the matched prefix (repeated_steps) and
    never to ask for it, which the contract does not promise."""

    def propose(self, step, observation, rng):
        if len(self.untried) == step:
            self.untried.append(rng.sample(range(self.actions), self.actions))
        return self.untried[step].pop()

    def observe(self, step, action, next_observation, matched):
        if matched:
            self.prefix.append(action)


class ClaimsNoPlan(DepthFirst):
    """Gives up at once: 'no plan exists' for a demo that has one."""

    def begin_episode(self):
        return False


def failed(report):
    return {check.name: check.problem for check in report.checks if not check.passed}


def test_each_broken_agent_fails_the_check_it_breaks():
    assert "same seed, same run" in failed(plots.testing.check_agent(Unseeded, "island"))
    assert list(failed(plots.testing.check_agent(OnlyWithRepeatedSteps, "island"))) == [
        "repeated steps change no count"]
    assert "claims no plan only where none exists" in failed(plots.testing.check_agent(ClaimsNoPlan, "island"))
    problems = failed(plots.testing.check_agent(PeeksAtTheDemonstration, "island"))
    assert list(problems) == ["reads the demonstrated observations only if it needs them"]
    assert "so it reads them" in problems["reads the demonstrated observations only if it needs them"]


def test_an_unregistered_agent_says_what_it_needs():
    # bps-like search needs nothing; declared as reading the sketch it must
    # refuse a demonstration without one, which DepthFirst does not: failed.
    problems = failed(plots.testing.check_agent(DepthFirst, "island", reads="sketch"))
    assert list(problems) == ["refuses a demonstration without what it needs"]


def test_check_agent_arguments():
    with pytest.raises(plots.InputError, match="is an agent instance; give its class or a factory"):
        plots.testing.check_agent(DepthFirst(), "island")
    with pytest.raises(plots.InputError, match="reads: a registered agent's entry says what it reads"):
        plots.testing.check_agent("bps", "island", reads="sketch")
    with pytest.raises(plots.InputError, match="reads: 'all' is not one of"):
        plots.testing.check_agent(DepthFirst, "island", reads="all")
    with pytest.raises(plots.InputError, match="max_episodes"):
        plots.testing.check_agent(DepthFirst, "island", max_episodes=0)


def test_a_registered_python_agent_is_held_to_its_familys_learning_target():
    plots.register_agent("target-dfs", TestedDepthFirst, family="plan_search")
    island = plots.demonstration("island")
    actions = plots.Environment("island").num_actions
    # A depth-first search over the untried actions on a procedure without
    # dead ends tries at most every action at every step: H x k episodes.
    # (bps, which backtracks, is held to it too on Island: 0 backtracks.)
    budget = island.horizon * actions
    others = [name for name in plots.agents() if name not in ("target-dfs", "bps")
              and plots.agent_info(name).get("family") == "plan_search"]
    verdicts = plots.testing.learns_within("island", ["plan_search"], budget, seeds=[1, 2, 3], exclude=others)
    assert {(v.agent, v.seed) for v in verdicts} == {(a, s) for a in ("target-dfs", "bps") for s in (1, 2, 3)}
    assert all(v.passed for v in verdicts), [v.description for v in verdicts]
    assert all(v.result.learned and v.result.episodes <= budget for v in verdicts)
    # The same target with a budget no search meets fails, saying why.
    tight = plots.testing.learns_within("island", "plan_search", 10, seeds=[1], exclude=others)
    assert not any(v.passed for v in tight)
    assert all("not learned within 10 episodes" in v.problem for v in tight)


def test_learns_within_arguments():
    with pytest.raises(plots.InputError, match="families: 'smart' is not one of"):
        plots.testing.learns_within("island", ["smart"], 100)
    with pytest.raises(plots.InputError, match="no-such"):
        plots.testing.learns_within("no-such", ["plan_search"], 100)
    with pytest.raises(plots.InputError, match="budget"):
        plots.testing.learns_within("island", ["plan_search"], 0)

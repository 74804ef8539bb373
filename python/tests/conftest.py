"""Shared fixtures: the command-line tools and test plugins of a CMake build
tree (scripts/test.sh builds one in build/ before it runs pytest; set
PLOTS_BUILD_DIR to use another), for the tests that compare the Python
package with the tools."""

import os
import pathlib

import pytest

REPOSITORY = pathlib.Path(__file__).resolve().parents[2]


def _build_dir():
    return pathlib.Path(os.environ.get("PLOTS_BUILD_DIR", REPOSITORY / "build"))


def _tool(relative):
    path = _build_dir() / relative
    if not path.exists():
        pytest.skip(f"{path} is not built: run scripts/test.sh (or set PLOTS_BUILD_DIR to a CMake build tree)")
    return path


@pytest.fixture(scope="session")
def plots_run():
    return _tool("apps/plots-run")


@pytest.fixture(scope="session")
def plots_bench():
    return _tool("apps/plots-bench")


@pytest.fixture(scope="session")
def good_plugin():
    return _tool("tests/plugins/libgood_plugin.so")


class Corridor:
    """A small aliased procedure written in Python: positions 0..3, the
    observation is the position, actions left, stay, right. The demonstration
    goes out and back and out again, so the observation [1] is followed by
    [2] once and by [0] once: no policy on observations alone reproduces it,
    an open-loop plan does."""

    name = "corridor"
    num_actions = 3
    action_names = ["left", "stay", "right"]

    def __init__(self):
        self.position = 0

    def reset(self):
        self.position = 0
        return [self.position]

    def step(self, action):
        self.position = min(3, max(0, self.position + action - 1))
        return [self.position]

    def render(self):
        return "".join("@" if i == self.position else "." for i in range(4)) + "\n"


LEFT, STAY, RIGHT = 0, 1, 2
CORRIDOR_BLOCKS = [("out", [RIGHT, RIGHT]), ("back", [LEFT, LEFT]), ("out", [RIGHT])]

"""cmake/build_progress.sh, the compiler launcher that shows `pip install .`'s
progress on the terminal: the compiler's output and exit code pass through
unchanged, the lines go to the controlling terminal only, and without one
nothing is written anywhere."""

import os
import pathlib
import pty
import subprocess
import sys

import pytest

REPOSITORY = pathlib.Path(__file__).resolve().parents[2]
LAUNCHER = REPOSITORY / "cmake" / "build_progress.sh"

# Stands in for the compiler: writes to both streams, creates its -o file
# and exits with the code its first argument gives.
FAKE_COMPILER = """#!/bin/sh
status=$1; shift
echo "compiler says $*"
echo "compiler warns" >&2
while [ $# -gt 0 ]; do [ "$1" = -o ] && : >"$2"; shift; done
exit "$status"
"""


@pytest.fixture
def tree(tmp_path):
    compiler = tmp_path / "fake-cc"
    compiler.write_text(FAKE_COMPILER)
    compiler.chmod(0o755)
    state = tmp_path / "state"
    state.mkdir()
    (state / "total").write_text("7")
    return tmp_path, compiler, state


def compile_command(tmp_path, compiler, state, status, source="src/core/x.cpp"):
    return ["sh", str(LAUNCHER), "compile", str(state), str(tmp_path), str(compiler), str(status),
            "-O2", "-o", str(tmp_path / "x.o"), "-c", str(tmp_path / source)]


def run_without_terminal(command):
    # A new session has no controlling terminal, as in CI.
    return subprocess.run(command, capture_output=True, text=True, start_new_session=True)


def run_on_terminal(command, out_path, err_path):
    """Runs command with a pseudo-terminal as its controlling terminal and
    its stdout and stderr in files; returns (exit code, what the terminal
    received)."""
    pid, terminal = pty.fork()
    if pid == 0:  # the child: stdin is the terminal, its output goes to the files
        out = os.open(out_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
        err = os.open(err_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
        os.dup2(out, 1)
        os.dup2(err, 2)
        try:
            os.execvp(command[0], command)
        finally:
            os._exit(127)
    received = b""
    while True:
        try:
            chunk = os.read(terminal, 4096)
        except OSError:  # the child closed the terminal
            break
        if not chunk:
            break
        received += chunk
    _, status = os.waitpid(pid, 0)
    os.close(terminal)
    return os.waitstatus_to_exitcode(status), received.decode()


@pytest.mark.parametrize("status", [0, 1, 3])
def test_without_a_terminal_it_is_the_compiler_alone(tree, status):
    tmp_path, compiler, state = tree
    launched = run_without_terminal(compile_command(tmp_path, compiler, state, status))
    alone = run_without_terminal([str(compiler), str(status), "-O2", "-o", str(tmp_path / "x.o"), "-c",
                                  str(tmp_path / "src/core/x.cpp")])
    assert launched.returncode == alone.returncode == status
    assert launched.stdout == alone.stdout and launched.stderr == alone.stderr
    assert (tmp_path / "x.o").exists()
    assert sorted(p.name for p in state.iterdir()) == ["total"]  # not even the count


def test_configured_without_a_terminal_writes_nothing(tree):
    tmp_path, _, state = tree
    noted = run_without_terminal(["sh", str(LAUNCHER), "configured", str(state), "configured; building"])
    assert noted.returncode == 0 and noted.stdout == "" and noted.stderr == ""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="pseudo-terminals as on Linux")
def test_on_a_terminal_it_counts_the_compiled_files(tree):
    tmp_path, compiler, state = tree
    out, err = tmp_path / "out", tmp_path / "err"
    status, shown = run_on_terminal(["sh", str(LAUNCHER), "configured", str(state), "configured; building"], out, err)
    assert status == 0 and shown == "\r\x1b[K[plots] configured; building\r\n"
    shown_lines = []
    for source in ("src/core/a.cpp", "src/core/b.cpp"):
        status, shown = run_on_terminal(compile_command(tmp_path, compiler, state, 0, source), out, err)
        assert status == 0
        shown_lines.append(shown)
        # The compiler's own output is where the build tool put it, unchanged.
        assert out.read_text().startswith("compiler says -O2 -o") and err.read_text() == "compiler warns\n"
    assert shown_lines == ["\r\x1b[K[plots] compiled 1 of 7: src/core/a.cpp\r\n",
                           "\r\x1b[K[plots] compiled 2 of 7: src/core/b.cpp\r\n"]
    # A failed compile: its exit code, no line (the build tool reports it).
    status, shown = run_on_terminal(compile_command(tmp_path, compiler, state, 4), out, err)
    assert status == 4 and shown == "" and err.read_text() == "compiler warns\n"
    # The configure step before the next build starts the count again.
    run_on_terminal(["sh", str(LAUNCHER), "configured", str(state), "again"], out, err)
    status, shown = run_on_terminal(compile_command(tmp_path, compiler, state, 0), out, err)
    assert shown == "\r\x1b[K[plots] compiled 1 of 7: src/core/x.cpp\r\n"


"""plots.bench: the benchmark engine's rows, the same whatever runs them."""

import concurrent.futures
import io
import json
import re
import subprocess
import sys

import pytest

import plots

ENVIRONMENTS = ["island", "chain(horizon=8,actions=3)"]
AGENTS = ["bps", "sketch", "oracle"]


def without_wall_time(rows):
    """Rows without what depends on the machine and the build rather than the
    job: the wall time, the demo file's path (the package has its own copy of
    data/, with the same hash) and the commit the build was made from; and
    what plots.bench adds: `reads` (plots-bench's table groups by it) and
    the job's specs."""
    def comparable(row):
        row = {k: v for k, v in row.items() if k not in ("wall_seconds", "git_commit", "reads", "environment_spec", "agent_spec")}
        if "demo" in row:
            row["demo"] = {"sha256": row["demo"]["sha256"]}
        return row
    return [comparable(row) for row in rows]


def test_rows_equal_plots_bench_jsonl(plots_bench, tmp_path):
    rows = plots.bench(ENVIRONMENTS, AGENTS, seeds=2, first_seed=3, max_episodes=5000)
    jsonl = tmp_path / "runs.jsonl"
    subprocess.run([plots_bench, "--envs", ",".join(ENVIRONMENTS), "--agents", ",".join(AGENTS), "--seeds", "2",
                    "--first-seed", "3", "--max-episodes", "5000", "--jsonl", str(jsonl)],
                   check=True, capture_output=True)
    expected = [json.loads(line) for line in jsonl.read_text().splitlines()]
    ran = [row for row in rows if row["outcome"] != "not_applicable"]
    assert without_wall_time(ran) == without_wall_time(expected)
    assert len(rows) == len(ENVIRONMENTS) * len(AGENTS) * 2
    # What each agent reads, as its registry entry declares it: bps the
    # observations alone, sketch the sketch, oracle the alignment too.
    assert {row["agent"]: row["reads"] for row in rows} == {"bps": "observations", "sketch": "sketch",
                                                            "oracle": "alignment"}


def test_an_agent_that_does_not_apply_gives_a_row_saying_why():
    rows = plots.bench(["chain"], ["sketch"], seeds=1, max_episodes=100)
    assert rows[0]["outcome"] == "not_applicable" and "sketch" in rows[0]["not_applicable"]


@pytest.mark.parametrize("make_executor", [
    lambda: concurrent.futures.ThreadPoolExecutor(max_workers=2),
    lambda: concurrent.futures.ProcessPoolExecutor(max_workers=2),
], ids=["threads", "processes"])
def test_any_executor_gives_the_engines_rows(make_executor):
    alone = plots.bench(ENVIRONMENTS, AGENTS, seeds=2, max_episodes=5000, threads=2)
    with make_executor() as executor:
        spread = plots.bench(ENVIRONMENTS, AGENTS, seeds=2, max_episodes=5000, executor=executor)
    assert without_wall_time(spread) == without_wall_time(alone)


def test_a_dask_cluster_with_worker_processes_gives_the_same_rows():
    distributed = pytest.importorskip("distributed", reason="dask's distributed is not installed here "
                                                            "(scripts/setup_python.sh installs it into .venv)")
    alone = plots.bench(ENVIRONMENTS, AGENTS, seeds=2, max_episodes=5000)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        spread = plots.bench(ENVIRONMENTS, AGENTS, seeds=2, max_episodes=5000, executor=client.get_executor())
    assert without_wall_time(spread) == without_wall_time(alone)


def test_a_bad_spec_fails_before_anything_runs():
    with pytest.raises(plots.InputError, match="no-such"):
        plots.bench(["no-such"], ["bps"])


def test_progress_draws_plots_benchs_bar_on_stderr(capsys):
    rows = plots.bench(["island"], ["bps"], seeds=3, max_episodes=5000, progress=True)
    drawn = capsys.readouterr().err
    # Drawn over itself (carriage returns, no newline), ending on every run
    # finished, then cleared.
    assert "\n" not in drawn and drawn.startswith("\r[")
    frames = [frame for frame in drawn.split("\r") if frame.strip()]
    assert re.fullmatch(r"\[#{30}\] 3/3 runs, \d+\.\d s *", frames[-1])
    assert all(re.fullmatch(r"\[#*\.*\] [0-3]/3 runs, \d+\.\d s *", frame) for frame in frames)
    assert drawn.endswith("\r" + " " * len(frames[-1].rstrip()) + "\r")
    assert len(rows) == 3


def test_progress_is_off_when_stderr_is_not_a_terminal_or_when_asked(capsys):
    plots.bench(["island"], ["bps"], seeds=1, max_episodes=5000)  # pytest's stderr is no terminal
    plots.bench(["island"], ["bps"], seeds=1, max_episodes=5000, progress=False)
    assert capsys.readouterr().err == ""
    calls = []
    plots.bench(["island"], ["bps"], seeds=2, max_episodes=5000, progress=lambda done, total: calls.append((done, total)))
    assert calls[-1] == (2, 2) and capsys.readouterr().err == ""
    with pytest.raises(plots.InputError, match="progress: 'yes' is neither True, False, None nor callable"):
        plots.bench(["island"], ["bps"], progress="yes")


def test_progress_is_on_by_default_when_stderr_is_a_terminal(monkeypatch, capsys):
    class Terminal(io.StringIO):
        def isatty(self):
            return True

    terminal = Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    plots.bench(["island"], ["bps"], seeds=1, max_episodes=5000)
    assert "1/1 runs" in terminal.getvalue()


def table_body(text):
    """The rows of a plots-bench table, without the wall-time column (the
    machine's) and the footnotes (which name the demo files' paths)."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("environment  agent"))
    cut = lines[start].index("wall s")
    body = [lines[start][:cut].rstrip()]
    for line in lines[start + 1:]:
        if line.startswith(("B_p", "+ ", "n/a", "total")) or not line.strip():
            break
        body.append(line[:cut].rstrip())
    return body


def test_bench_table_is_plots_benchs_table_grouped_by_what_agents_read(plots_bench):
    environments, agents = ["island", "chain"], ["oracle", "bps", "sketch"]
    rows = plots.bench(environments, agents, seeds=2, progress=False)
    table = plots.bench_table(rows)
    printed = subprocess.run([plots_bench, "--envs", ",".join(environments), "--agents", ",".join(agents),
                              "--seeds", "2"], check=True, capture_output=True, text=True).stdout
    assert table_body(table) == table_body(printed)
    # Within an environment: observations, then + sketch, then + sketch +
    # alignment, whatever order the agents were given in.
    island = [line.split()[1] for line in table_body(table)[1:] if line.startswith("island")]
    assert island == ["bps", "sketch", "oracle"]
    with pytest.raises(plots.InputError, match="not a row plots.bench returned"):
        plots.bench_table([{"agent": "bps"}])

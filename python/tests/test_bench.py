"""plots.bench: the benchmark engine's rows, the same whatever runs them."""

import concurrent.futures
import json
import subprocess

import pytest

import plots

ENVIRONMENTS = ["island", "chain(horizon=8,actions=3)"]
AGENTS = ["bps", "sketch", "oracle"]


def without_wall_time(rows):
    """Rows without what depends on the machine and the build rather than the
    job: the wall time, the demo file's path (the package has its own copy of
    data/, with the same hash) and the commit the build was made from; and
    `reads`, which plots.bench adds (plots-bench's table groups by it)."""
    def comparable(row):
        row = {k: v for k, v in row.items() if k not in ("wall_seconds", "git_commit", "reads")}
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

"""Benchmarks from Python: plots.bench over the library's benchmark engine.

A benchmark is environment specs x agent specs x seeds; every job is one
learning run whose record depends on the job alone (wall time aside), which
is what lets the same sweep run anywhere: on the engine's own thread pool
(the default, GIL released), or on any ``concurrent.futures.Executor`` --
threads, processes, a Dask cluster (``distributed.Client.get_executor()``),
MPI (``mpi4py.futures.MPIPoolExecutor``). Each worker runs the job with the
C++ engine (plots-bench's), so the rows are the lines plots-bench --jsonl
writes for the same seeds whatever the executor. Rows are plain dicts: put
them in pandas with ``pandas.DataFrame(rows)`` if you have it.
"""

import json

from . import _core


def _as_list(specs, default):
    if specs is None:
        return default()
    if isinstance(specs, str):
        return _core.split_specs(specs, "specs")
    return list(specs)


def run_job(environment, agent, seed, max_episodes, plugins=()):
    """Runs one benchmark job where it is called (an executor's worker): loads
    the plugins the caller had loaded, then the job. Returns what
    _core.bench_job returns, which pickles."""
    for path in plugins:
        if path not in _core.loaded_plugins():
            _core.load_plugin(path)
    return _core.bench_job(environment, agent, seed, max_episodes)


def _row(job, outcome):
    line, reason = outcome
    if line is not None:
        return json.loads(line)
    environment, agent, seed = job
    return {"environment": environment, "agent": agent, "seed": seed, "outcome": "not_applicable",
            "not_applicable": reason}


def bench(environments=None, agents=None, *, seeds=1, first_seed=1, max_episodes=30000, threads=1, executor=None):
    """Runs environments x agents x seeds first_seed .. first_seed + seeds - 1
    and returns one dict per run, in plots-bench's job order: the fields of a
    plots-bench --jsonl line (environment, agent, seed, outcome, episodes,
    steps, backtracks, plan_length, horizon, wall_seconds, max_episodes,
    parameters, demo, plots_version, git_commit); a pair whose agent does not
    apply to the demo gives a row with outcome 'not_applicable' and the reason.

    environments, agents: lists of specs, or comma-separated text; by default
    the paper's environments and every agent. executor: any
    concurrent.futures.Executor; without one, the engine's own `threads`.
    Raises InputError for a bad spec, before anything runs."""
    environments = _as_list(environments, _core.paper_environments)
    agents = _as_list(agents, _core.benchmark_agents)
    jobs = _core.benchmark_jobs(environments, agents, first_seed, seeds)
    for spec in environments:  # fail on a bad spec here, not in a worker
        _core.demonstration(spec)
    if executor is None:
        outcomes = _core.bench_jobs(jobs, max_episodes, threads)
    else:
        plugins = tuple(_core.loaded_plugins())
        futures = [executor.submit(run_job, environment, agent, seed, max_episodes, plugins)
                   for environment, agent, seed in jobs]
        outcomes = [future.result() for future in futures]
    return [_row(job, outcome) for job, outcome in zip(jobs, outcomes)]


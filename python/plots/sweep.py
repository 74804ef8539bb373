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

import concurrent.futures
import json
import sys
import time
from typing import Any, Dict, Iterable

from . import _core, registration


def _as_list(specs, default):
    if specs is None:
        return default()
    if isinstance(specs, str):
        return _core.split_specs(specs, "specs")
    return list(specs)


def run_job(environment, agent, seed, max_episodes, plugins=(), registrations=()):
    """Runs one benchmark job where it is called (an executor's worker): loads
    the plugins the caller had loaded and registers the components it had
    registered from Python (plots.register_agent, plots.register_environment)
    that this process lacks, then runs the job. Returns what _core.bench_job
    returns, which pickles."""
    for path in plugins:
        if path not in _core.loaded_plugins():
            _core.load_plugin(path)
    registration.ensure_registered(registrations)
    return _core.bench_job(environment, agent, seed, max_episodes)


def _row(job, outcome, reads):
    line, reason = outcome
    environment, agent, seed = job
    if line is not None:
        row = json.loads(line)
    else:
        row = {"environment": environment, "agent": agent, "seed": seed, "outcome": "not_applicable",
               "not_applicable": reason}
    # The specs of the job (the line names the registered entries and their
    # parameters), which plots.bench_table groups by, as plots-bench does.
    row["environment_spec"], row["agent_spec"] = environment, agent
    row["reads"] = reads[agent]
    return row


def bench_table(rows: Iterable[Dict[str, Any]]) -> str:
    """The table plots-bench prints for these rows (plots.bench's, from any
    executor): within each environment the agents grouped by what they read
    of the demonstration (observations, + sketch, + sketch + alignment),
    with the paper's figure and episodes / B_p where the demo has an
    alignment, then the headline lines comparing agents of one level."""
    if isinstance(rows, dict) or not hasattr(rows, "__iter__"):
        raise _core.InputError(f"rows: {rows!r} is not a list of plots.bench's rows")
    return _core.bench_table(list(rows))


class _StderrProgress:
    """plots-bench's progress bar, drawn on stderr over itself (a carriage
    return, no newline) and cleared at the end."""

    _WIDTH = 30

    def __init__(self):
        self._started = time.monotonic()
        self._shown = 0

    def __call__(self, finished, total):
        filled = self._WIDTH if total == 0 else self._WIDTH * finished // total
        line = (f"[{'#' * filled}{'.' * (self._WIDTH - filled)}] {finished}/{total} runs, "
                f"{time.monotonic() - self._started:.1f} s")
        sys.stderr.write("\r" + line + " " * max(0, self._shown - len(line)))
        sys.stderr.flush()
        self._shown = len(line)

    def clear(self):
        if self._shown:
            sys.stderr.write("\r" + " " * self._shown + "\r")
            sys.stderr.flush()
            self._shown = 0


def _progress_of(progress):
    """What plots.bench calls as jobs finish, and what clears it after."""
    if progress is None:
        stderr = sys.stderr
        progress = stderr is not None and hasattr(stderr, "isatty") and stderr.isatty()
    if progress is True:
        bar = _StderrProgress()
        return bar, bar.clear
    if progress is False:
        return None, lambda: None
    if not callable(progress):
        raise _core.InputError(f"progress: {progress!r} is neither True, False, None nor callable")
    return progress, lambda: None


class BenchInterrupted(KeyboardInterrupt):
    """Ctrl-C stopped plots.bench. `rows` holds the runs that had finished,
    in job order (as plots-bench keeps them); `total` is how many jobs the
    benchmark had."""

    def __init__(self, rows, total):
        super().__init__(f"plots.bench interrupted: {len(rows)} of {total} runs finished (in .rows)")
        self.rows = rows
        self.total = total


def _check_count(name, value, least):
    if isinstance(value, bool) or not isinstance(value, int) or value < least:
        raise _core.InputError(f"{name}: {value!r} is not an integer >= {least}")


def bench(environments=None, agents=None, *, seeds=1, first_seed=1, max_episodes=30000, threads=1, executor=None,
          progress=None):
    """Runs environments x agents x seeds first_seed .. first_seed + seeds - 1
    and returns one dict per run, in plots-bench's job order: the fields of a
    plots-bench --jsonl line (environment, agent, seed, outcome, episodes,
    steps, backtracks, plan_length, horizon, wall_seconds, max_episodes,
    parameters, demo, plots_version, git_commit); a pair whose agent does not
    apply to the demo gives a row with outcome 'not_applicable' and the reason.
    Every row also says what its agent reads of the demonstration (`reads`:
    'observations', 'sketch' or 'alignment'), the level plots-bench groups
    its table by: compare agents of one level (plots.bench_table(rows) is
    that table), and the job's specs (`environment_spec`, `agent_spec`). Agents and environments
    registered from Python (plots.register_agent, register_environment) run
    too, on every executor (a worker process re-creates them; their
    factories must pickle: plots.registration says the rule).

    environments, agents: lists of specs, or comma-separated text; by default
    the paper's environments and every agent. executor: any
    concurrent.futures.Executor; without one, the engine's own `threads`.
    progress: True draws plots-bench's progress bar on stderr ("[###...]
    3/8 runs, 1.2 s", over itself, cleared at the end); False draws nothing;
    None (the default) draws it when stderr is a terminal; a callable is
    called with (finished, total) instead (about every 200 ms on the
    engine's threads, as each job finishes on an executor). Ctrl-C raises plots.BenchInterrupted (a
    KeyboardInterrupt) whose `rows` are the runs that had finished; no job
    starts after it. Raises InputError for a bad spec, before anything runs."""
    _check_count("seeds", seeds, 1)
    _check_count("first_seed", first_seed, 0)
    _check_count("max_episodes", max_episodes, 1)
    _check_count("threads", threads, 1)
    progress, clear_progress = _progress_of(progress)
    environments = _as_list(environments, _core.paper_environments)
    agents = _as_list(agents, _core.benchmark_agents)
    jobs = _core.benchmark_jobs(environments, agents, first_seed, seeds)
    for spec in environments:  # fail on a bad spec here, not in a worker
        _core.demonstration(spec)
    reads = {agent: _core.agent_spec_reads(agent) for agent in agents}
    try:
        if executor is None:
            outcomes, raised = _core.bench_jobs(jobs, max_episodes, threads, progress)
        else:
            outcomes, raised = _on_executor(executor, jobs, max_episodes, progress)
    finally:
        clear_progress()
    rows = [_row(job, outcome, reads) for job, outcome in zip(jobs, outcomes) if outcome != (None, None)]
    if isinstance(raised, KeyboardInterrupt):
        raise BenchInterrupted(rows, len(jobs)) from raised
    if raised is not None:
        raise raised
    return rows


def _pickles_by_value(executor):
    """Dask's executors send functions with cloudpickle, which takes lambdas
    and nested functions too."""
    return type(executor).__module__.split(".")[0] == "distributed"


def _on_executor(executor, jobs, max_episodes, progress):
    """Submits every job to `executor`; returns the outcomes in job order
    (a job that did not finish: (None, None)) and the exception that stopped
    the wait (Ctrl-C, or one `progress` raised), or None. Stopping cancels
    the jobs that have not started."""
    plugins = tuple(_core.loaded_plugins())
    registrations = registration.registrations()
    if not isinstance(executor, concurrent.futures.ThreadPoolExecutor) and not _pickles_by_value(executor):
        registration.check_picklable(registrations)
    futures = [executor.submit(run_job, environment, agent, seed, max_episodes, plugins, registrations)
               for environment, agent, seed in jobs]
    raised = None
    try:
        for finished, _ in enumerate(concurrent.futures.as_completed(futures), start=1):
            if progress is not None:
                progress(finished, len(futures))
    except (KeyboardInterrupt, Exception) as error:  # noqa: B014 - both stop the wait the same way
        raised = error
        for future in futures:
            future.cancel()
    outcomes = []
    for future in futures:
        if future.done() and not future.cancelled() and future.exception() is None:
            outcomes.append(future.result())
        elif raised is None:
            raise future.exception()
        else:
            outcomes.append((None, None))
    return outcomes, raised

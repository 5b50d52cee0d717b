"""Execution of jobs: a local process pool (default, all cores) or a Dask distributed cluster.

Workers only ever run single simulations (:func:`pss.campaign.jobs.run_job`). This process drives the
onset searches (each a generator asking for a *batch* of simulations at a time: one scan or refinement
round of :mod:`pss.core.simulate.onset`), submits the whole batch to the pool at once, and persists every
simulation the moment it comes back (:class:`CaseStore`); the generator gets the batch's results when
the last of them is in. So

- every finished simulation is durable, including each scan point and refinement step: a killed run
  loses only the simulations that were in flight;
- a simulation needed twice (an explicit case that is also a scan point) runs once;
- workers need no shared file system (Dask ships results back to this process);
- tables are assembled afterwards in plan order, so they are identical whatever the executor, the
  number of workers, the completion order or the interruptions.
"""

from __future__ import annotations

import os
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor
from concurrent.futures import wait as futures_wait
from multiprocessing import get_context
from typing import Sequence

from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn,
                           TimeRemainingColumn)

from .jobs import _interned, job_key, onset_steps, reference_cycles_of, run_job
from .store import CaseStore


def default_workers() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def progress(console=None) -> Progress:
    return Progress(TextColumn("[bold]{task.description:<16}"), BarColumn(), MofNCompleteColumn(),
                    TimeElapsedColumn(), TextColumn("eta"), TimeRemainingColumn(), console=console,
                    transient=False)


class _Inline:
    """One worker: run in this process, one job per ``wait`` (so each result is persisted before the next)."""

    def __init__(self):
        self.queue: list[tuple[Future, object, object]] = []

    def submit(self, fn, arg):
        fut = Future()
        self.queue.append((fut, fn, arg))
        return fut

    def wait(self, futs):
        fut, fn, arg = self.queue.pop(0)
        fut.set_result(fn(arg))
        return {fut}

    def close(self):
        self.queue.clear()


class _Pool:
    def __init__(self, n: int):
        # spawn: workers must not inherit the progress thread or open simulator handles
        self.pool = ProcessPoolExecutor(max_workers=n, mp_context=get_context("spawn"))

    def submit(self, fn, arg):
        return self.pool.submit(fn, arg)

    def wait(self, futs):
        return futures_wait(futs, return_when=FIRST_COMPLETED).done

    def close(self):
        self.pool.shutdown(wait=True, cancel_futures=True)


class _Dask:
    """A Dask distributed client: an address (``tcp://HOST:8786``), or a ``Client`` the caller owns."""

    def __init__(self, scheduler):
        from dask.distributed import Client

        self.own = not hasattr(scheduler, "submit")
        self.client = Client(scheduler, timeout="30s") if self.own else scheduler
        self.n = len(self.client.scheduler_info().get("workers", {}))

    def submit(self, fn, arg):
        # campaign jobs are (key, spec, airplane): their key names the task; other jobs get Dask's own
        key = f"pss-job-{arg[0]}" if isinstance(arg[0], str) and len(arg[0]) == 20 else None
        return self.client.submit(fn, arg, pure=False, key=key)

    def wait(self, futs):
        from dask.distributed import wait

        return wait(list(futs), return_when="FIRST_COMPLETED").done

    def close(self):
        if self.own:
            self.client.close()


def executor(workers: int | None = None, scheduler=None):
    """The executor of a run: Dask (``scheduler``: an address or a Client), else a local process pool
    of ``workers`` processes (default: all cores), else (one worker) this process."""
    if scheduler is not None:
        return _Dask(scheduler)
    n = max(1, workers or default_workers())
    return _Inline() if n == 1 else _Pool(n)


def check_scheduler(address: str) -> None:
    """Connect once to a Dask scheduler; raise ``ConnectionError`` naming the address if that fails."""
    try:
        from dask.distributed import Client
    except ImportError as err:
        raise ConnectionError(f"--scheduler {address}: dask.distributed is not installed "
                              "(pip install 'pss[distributed]')") from err
    try:
        with Client(address, timeout="5s") as client:
            client.scheduler_info()
    except Exception as err:  # OSError, TimeoutError, ValueError on a malformed address
        raise ConnectionError(f"--scheduler: cannot connect to {address!r}: {err}") from None


def execute(jobs: Sequence[tuple[str, dict, object]], store: CaseStore, *,
            searches: Sequence[tuple[str, dict, object]] = (), workers: int | None = None,
            scheduler: str | None = None, console=None) -> dict:
    """Run every simulation and onset search not yet in ``store``; persist each as it finishes.

    Parameters
    ----------
    jobs : (key, sim spec, airplane) triples: the explicit cases.
    searches : (key, onset spec, airplane) triples: the onset searches (scan + refinement).
    workers : local process count (default: all cores; 1 runs in this process). Ignored with ``scheduler``.
    scheduler : Dask scheduler address (``tcp://HOST:8786``); None for the local pool.

    Returns
    -------
    dict of counts: total (jobs + searches), skipped (finished before this call), ran, sims_run,
    sims_cached, engine (text).
    """
    store.ensure()
    todo_jobs = [j for j in jobs if not store.done(j[0])]
    todo_search = [s for s in searches if not store.done(s[0])]
    total = len(jobs) + len(searches)
    stats = {"total": total, "skipped": total - len(todo_jobs) - len(todo_search), "ran": 0,
             "sims_run": 0, "sims_cached": 0}
    if not todo_jobs and not todo_search:
        stats["engine"] = "none (all finished before)"
        return stats
    ex = executor(workers, scheduler or None)
    if scheduler:
        stats["engine"] = f"dask {scheduler} ({ex.n} workers)"
    else:
        n = max(1, workers or default_workers())
        stats["engine"] = f"local, {n} process{'es' if n > 1 else ''}"

    inflight: dict = {}                 # future -> sim key
    waiters: dict[str, list[str]] = {}  # sim key -> search keys waiting for it
    specs: dict[str, tuple[dict, object]] = {}
    gens: dict = {}
    asked: dict[str, tuple[list[str], set]] = {}  # search key -> (keys of its batch, keys still out)
    explicit = {k for k, _, _ in todo_jobs}

    with progress(console) as prog:
        t_sim = prog.add_task("simulations", total=len(todo_jobs))
        t_srch = prog.add_task("onset searches", total=len(searches), completed=len(searches) - len(todo_search))

        def submit(key, spec, ap):
            specs[key] = (spec, ap)
            waiters.setdefault(key, [])
            inflight[ex.submit(run_job, (key, spec, ap, reference_cycles_of(spec, _interned(ap))))] = key

        def advance(skey, value):
            gen, spec, ap = gens[skey]
            while True:
                try:
                    need = gen.send(value)
                except StopIteration as stop:
                    store.put(skey, spec, stop.value, {})
                    stats["ran"] += 1
                    prog.advance(t_srch)
                    del gens[skey]
                    return
                batch = list(need)  # one round of the search: a list of sim specs
                keys = [job_key(n) for n in batch]
                out = set()
                for k, n in zip(keys, batch):
                    if k in out:
                        continue
                    if k in waiters:          # already running: wait for it
                        waiters[k].append(skey)
                        out.add(k)
                    elif store.done(k):       # finished earlier (this run or a previous one)
                        stats["sims_cached"] += 1
                    else:
                        prog.update(t_sim, total=prog.tasks[t_sim].total + 1)
                        submit(k, n, ap)
                        waiters[k].append(skey)
                        out.add(k)
                if out:
                    asked[skey] = (keys, out)
                    return
                value = [store.get(k)["result"] for k in keys]

        def arrived(skey, k):
            keys, out = asked[skey]
            out.discard(k)
            if not out:
                del asked[skey]
                advance(skey, [store.get(x)["result"] for x in keys])

        try:
            for key, spec, ap in todo_jobs:
                submit(key, spec, ap)
            for skey, spec, ap in todo_search:
                gens[skey] = (onset_steps(spec), spec, ap)
                advance(skey, None)
            while inflight:
                for fut in ex.wait(list(inflight)):
                    key = inflight.pop(fut)
                    k, res, hist = fut.result()
                    spec, _ = specs.pop(key)
                    store.put(k, spec, res, hist)
                    stats["sims_run"] += 1
                    if key in explicit:
                        stats["ran"] += 1
                    prog.advance(t_sim)
                    for skey in dict.fromkeys(waiters.pop(key, [])):
                        arrived(skey, key)
        finally:
            ex.close()
    if gens:  # cannot happen unless a search never asked for anything and never finished
        raise RuntimeError(f"{len(gens)} onset searches did not finish")
    return stats

"""Run a list of tasks in-process or on Dask, streaming each result to the store."""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass
from typing import Callable


@dataclass(frozen=True)
class Task:
    """One independent piece of a study.

    Attributes
    ----------
    id : a short name unique in the run, used as the part's file name (``p0012``).
    label : what progress shows when it finishes.
    args : the arguments after ``shared`` of the run's task function.
    cost : estimated seconds it takes in this process (its command's cost model): what
        decides whether a ``processes`` pool pays and how tasks are bundled for Dask.
    beside : in this process, it may run in a helper thread beside the others (its work
        is mostly in numpy or compiled code, which lets the other thread run).
    keep : written to the partial-results store (and read back by ``--resume``); a task
        that is not is run again by a resumed run.
    """

    id: str
    label: str
    args: tuple = ()
    cost: float = 1.0
    beside: bool = False
    keep: bool = True


def execute(tasks: list[Task], fn: Callable, shared, codec, scheduler=None, parts=None,
            progress: Callable[[int, int, str], None] | None = None,
            report: Callable[[str], None] | None = None) -> list:
    """``fn(shared, *task.args)`` for every task; the results in task order.

    Parameters
    ----------
    tasks : the run's tasks.
    fn : a module-level function (workers import it by name).
    shared : what every task needs (the config, prepared methods...), pickled with each
        bundle of tasks sent to a worker.
    codec : :class:`~sinscli.distributed.codecs.Rows` or ``Arrays``: every result is
        encoded to an Arrow table (the form the store writes) and decoded back, so a
        result computed now and one read from a part are the same.
    scheduler : None (this process) or a :class:`~sinscli.distributed.scheduler.Scheduler`.
        With ``processes``, a job of less than
        :func:`~sinscli.distributed.planner.pool_min_seconds` of estimated work runs in
        this process; a larger one starts the pool and, while its workers start, this
        process runs the dearest tasks itself; the rest go to the workers in bundles of
        about equal cost (:func:`~sinscli.distributed.planner.bundles`).
    parts : a checked :class:`~sinscli.distributed.store.Parts`, or None (no store).
    progress : ``progress(done, total, label)`` after each finished task (and once for the
        tasks a resumed run read from the store, label ``"resumed"``).
    report : ``report(line)``: one line saying where the tasks ran and why (a job too
        small for a pool; the pool's start-up, bundles and workers' peak memory).

    Each result is written to the store as soon as it arrives; on any failure (or Ctrl-C)
    the store keeps the finished tasks for ``--resume`` (and is removed if it holds none).
    """
    ids = [t.id for t in tasks]
    if len(set(ids)) != len(ids):
        raise ValueError("task ids must be unique")
    results = {}
    if parts is not None:
        kept = [t.id for t in tasks if t.keep]
        results = {tid: codec.decode(table) for tid, table in parts.finished(kept).items()}
    total = len(tasks)
    if progress is not None and results:
        progress(len(results), total, "resumed")
    todo = [t for t in tasks if t.id not in results]

    def accept(task: Task, raw) -> None:
        if task.id in results:                 # a retried task: its first result counts
            return
        table = codec.encode(raw)
        if parts is not None and task.keep:
            parts.write(task.id, table)
        results[task.id] = codec.decode(table)
        if progress is not None:
            progress(len(results), total, task.label)

    try:
        line = None
        if todo and scheduler is None:
            in_process(todo, fn, shared, accept)
        elif todo:
            from sinscli.distributed.planner import use_pool

            pool, line = (use_pool(todo, scheduler.workers or 1)
                          if scheduler.kind == "processes" else (True, ""))
            if pool:
                line = on_dask(todo, fn, shared, scheduler, accept)
            else:
                in_process(todo, fn, shared, accept)
        if line and report is not None:
            report(line)
    except BaseException:
        if parts is not None:
            parts.abandon()
        raise
    return [results[tid] for tid in ids]


def in_process(tasks: list[Task], fn, shared, accept) -> None:
    """The tasks one after the other, those marked ``beside`` in one helper thread."""
    side = [t for t in tasks if t.beside]
    main = [t for t in tasks if not t.beside]
    if not side or not main:
        for t in tasks:
            accept(t, fn(shared, *t.args))
        return
    finished: list = []
    failed: list = []
    stop = threading.Event()

    def helper():
        try:
            for t in side:
                if stop.is_set():
                    return
                finished.append((t, fn(shared, *t.args)))
        except BaseException as exc:     # handed to the caller's thread
            failed.append(exc)

    thread = threading.Thread(target=helper, name="sinscli-beside", daemon=True)
    thread.start()

    def drain():
        while finished:
            accept(*finished.pop(0))
    try:
        for t in main:
            accept(t, fn(shared, *t.args))
            drain()
        thread.join()
        if failed:
            raise failed[0]
        drain()
    finally:
        stop.set()


def on_dask(tasks: list[Task], fn, shared, scheduler, accept) -> str:
    """The tasks on Dask: this process runs the dearest ones while the pool starts (in
    a thread, which then hands the rest to the workers in bundles), at most a worker's
    share of the estimated cost; the report line."""
    from sinscli.distributed import dask_backend
    from sinscli.distributed.planner import bundles

    queue = sorted(tasks, key=lambda t: -t.cost)
    lock = threading.Lock()
    state: dict = {}

    def start():
        try:
            t0 = time.perf_counter()
            pool = dask_backend.open_pool(scheduler, len(tasks))
            state["pool"], state["start_s"] = pool, time.perf_counter() - t0
            with lock:
                rest, queue[:] = list(queue), []
            state["workers"] = pool.workers()
            state["bundles"] = bundles(rest, state["workers"])
            state["futures"] = pool.submit(state["bundles"], fn, shared)
        except BaseException as exc:
            state["error"] = exc

    here = 0
    with dask_backend.quiet():
        thread = threading.Thread(target=start, name="sinscli-pool-start", daemon=True)
        if scheduler.kind == "processes":
            thread.start()
        else:                         # an existing cluster: its workers are up already
            start()
            if "error" in state:
                raise state["error"]
        try:
            # at most a worker's share: the pool, once up, gets the rest of the job
            cap, done = sum(t.cost for t in tasks) / ((scheduler.workers or 1) + 1), 0.0
            while "error" not in state and done < cap:   # a failed start: said at once
                with lock:
                    task = queue.pop(0) if queue else None
                if task is None:
                    break
                accept(task, fn(shared, *task.args))
                here, done = here + 1, done + task.cost
            if thread.is_alive():
                thread.join()
            if "error" in state:
                raise state["error"]
            pool = state["pool"]
            use: dict = {}
            for bundle, (raws, worker) in pool.gather(state["futures"]):
                use[worker["pid"]] = worker
                for task, raw in zip(bundle, raws):
                    accept(task, raw)
        finally:
            if thread.is_alive():
                thread.join()
            if "pool" in state:
                state["pool"].close()
    n = sum(len(b) for b in state["bundles"])
    rss = ", ".join(f"{w['rss_mb']:.0f}" for w in sorted(use.values(), key=lambda w: w["pid"]))
    return (f"ran on {scheduler.text}: {state['workers']} worker(s) ({len(use)} used), "
            f"pool ready after "
            f"{state['start_s']:.2f} s (this process ran {here} of {len(tasks)} tasks "
            f"meanwhile), then {n} tasks in {len(state['bundles'])} bundles; workers' peak "
            f"memory {rss or '-'} MB")

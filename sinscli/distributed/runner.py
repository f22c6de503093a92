"""Run a list of tasks in-process or on Dask, streaming each result to the store."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Iterator


@dataclass(frozen=True)
class Task:
    """One independent piece of a study.

    Attributes
    ----------
    id : a short name unique in the run, used as the part's file name (``p0012``).
    label : what progress shows when it finishes.
    args : the arguments after ``shared`` of the run's task function.
    """

    id: str
    label: str
    args: tuple = ()


def execute(tasks: list[Task], fn: Callable, shared, codec, scheduler=None, parts=None,
            progress: Callable[[int, int, str], None] | None = None) -> list:
    """``fn(shared, *task.args)`` for every task; the results in task order.

    Parameters
    ----------
    tasks : the run's tasks.
    fn : a module-level function (workers import it by name).
    shared : what every task needs (the config, prepared methods...), pickled with each.
    codec : :class:`~sinscli.distributed.codecs.Rows` or ``Arrays``: every result is
        encoded to an Arrow table (the form the store writes) and decoded back, so a
        result computed now and one read from a part are the same.
    scheduler : None (this process) or a :class:`~sinscli.distributed.scheduler.Scheduler`.
    parts : a checked :class:`~sinscli.distributed.store.Parts`, or None (no store).
    progress : ``progress(done, total, label)`` after each finished task (and once for the
        tasks a resumed run read from the store, label ``"resumed"``).

    Each result is written to the store as soon as it arrives, before the next is waited
    for; on any failure (or Ctrl-C) the store keeps the finished tasks for ``--resume``
    (and is removed if it holds none).
    """
    ids = [t.id for t in tasks]
    if len(set(ids)) != len(ids):
        raise ValueError("task ids must be unique")
    results = {}
    if parts is not None:
        results = {tid: codec.decode(table) for tid, table in parts.finished(ids).items()}
    total = len(tasks)
    if progress is not None and results:
        progress(len(results), total, "resumed")
    todo = [t for t in tasks if t.id not in results]
    try:
        for task, raw in _run(todo, fn, shared, scheduler):
            if task.id in results:                 # a retried task: its first result counts
                continue
            table = codec.encode(raw)
            if parts is not None:
                parts.write(task.id, table)
            results[task.id] = codec.decode(table)
            if progress is not None:
                progress(len(results), total, task.label)
    except BaseException:
        if parts is not None:
            parts.abandon()
        raise
    return [results[tid] for tid in ids]


def _run(tasks: list[Task], fn, shared, scheduler) -> Iterator[tuple[Task, object]]:
    if not tasks:
        return iter(())
    if scheduler is None:
        return ((t, fn(shared, *t.args)) for t in tasks)
    from sinscli.distributed.dask_backend import run_on_dask

    return run_on_dask(tasks, fn, shared, scheduler)

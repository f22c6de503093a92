"""The options of the commands whose work splits into tasks (``sweep-coning``,
``calibrate --study``): ``--scheduler``, ``--resume``, and their progress bar."""

from __future__ import annotations

import contextlib
import sys

import click


class SchedulerType(click.ParamType):
    """``processes`` or ``tcp://HOST:PORT``; a malformed value is a usage error."""

    name = "processes|tcp://HOST:PORT"

    def convert(self, value, param, ctx):
        from sinscli.distributed.scheduler import Scheduler, parse_scheduler

        if isinstance(value, Scheduler):
            return value
        try:
            return parse_scheduler(value)
        except ValueError as exc:
            self.fail(str(exc), param, ctx)


scheduler_option = click.option(
    "--scheduler", type=SchedulerType(), default=None,
    help="Where the tasks run: 'processes' (a Dask LocalCluster on this machine, one worker "
         "per core) or tcp://HOST:PORT (an existing Dask scheduler); default: in this "
         "process. Needs Dask: pip install 'sinscli[dask]'. The output is the same.")
resume_option = click.option(
    "--resume", is_flag=True,
    help="Continue an interrupted run: reuse the finished tasks kept in OUTPUT.parts/ "
         "(refused if the config changed).")


def prepare(scheduler) -> None:
    """Refuse a scheduler before any work when Dask is missing."""
    if scheduler is not None:
        from sinscli.distributed.scheduler import require_dask

        require_dask(scheduler)


@contextlib.contextmanager
def task_progress(quiet: bool, label: str):
    """Yield ``progress(done, total, name)`` for :func:`sinscli.distributed.execute`: a
    progress bar over the tasks on stderr as they finish (only on a terminal, not with -q)."""
    from sinscli.cli.options import show_progress

    if not show_progress(quiet):
        yield None
        return
    state: dict = {}

    def progress(done: int, total: int, name: str) -> None:
        bar = state.get("bar")
        if bar is None:
            bar = click.progressbar(length=total, label=label, file=sys.stderr,
                                    item_show_func=lambda n: n)
            bar.__enter__()
            state["bar"] = bar
        bar.update(done - bar.pos, name)

    try:
        yield progress
    finally:
        if "bar" in state:
            state["bar"].__exit__(None, None, None)


def kept_hint(quiet: bool, parts, command: str) -> None:
    """After an interrupted or failed run: say where its finished tasks are kept."""
    if parts is not None and not quiet:
        n = parts.count()
        if n:
            click.echo(f"{command}: {n} finished task(s) kept in {parts.path} (add --resume "
                       "to continue)", err=True)

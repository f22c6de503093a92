"""A study split into independent tasks, run in-process or on a Dask cluster.

The sweep and the Monte Carlo study describe their work as a list of :class:`Task` (an
id, a label for progress, the arguments of one module-level function) and hand it to
:func:`execute`, which

- runs the tasks where ``--scheduler`` says (:mod:`sinscli.distributed.scheduler`):
  in this process (the default: Dask is never imported), on a ``LocalCluster`` of this
  machine (``processes``) or on an existing Dask scheduler (``tcp://HOST:PORT``);
- writes each finished task's result to the partial-results store beside the output
  (:mod:`sinscli.distributed.store`: ``OUTPUT.parts/``, one small Parquet per task), so an
  interrupted run resumes (``--resume``) without redoing finished tasks;
- returns the results in task order, every one decoded from the same Arrow form whether
  it was computed now, elsewhere, or read back from the store — so the assembled output
  does not depend on where or in which order the tasks ran.

Randomness enters only through per-task seeds derived from the study seed
(:mod:`sinscli.distributed.seeding`). Only :mod:`sinscli.distributed.dask_backend`
imports Dask, and only when a scheduler is asked for.
"""

from sinscli.distributed.runner import Task, execute
from sinscli.distributed.scheduler import Scheduler, parse_scheduler
from sinscli.distributed.store import Parts

__all__ = ["Parts", "Scheduler", "Task", "execute", "parse_scheduler"]

"""Tasks on Dask (``dask.distributed``): the only module of sinscli that imports Dask,
and only when a scheduler is asked for.

``processes`` starts a ``LocalCluster`` on the loopback interface (one single-threaded
worker process per core, at most one per task, no dashboard, workers ignoring SIGINT and
without Dask's malloc setting, see :data:`NANNY_ENV`) and closes it at the end;
``tcp://HOST:PORT`` connects a client to an existing scheduler and leaves it running.
The runner's bundles of tasks (:func:`sinscli.distributed.planner.bundles`) are submitted
at once, the dearest first, and collected as they finish (``as_completed``); a bundle whose
worker dies is run again by Dask on another worker (its first result is the one kept).
"""

from __future__ import annotations

import contextlib
import logging
import uuid
from typing import Iterator

from sinscli.distributed.scheduler import DistributedError, Scheduler, connect_timeout, \
    probe_tcp, require_dask

@contextlib.contextmanager
def _quiet_logs():
    """Dask's own log records and warnings (worker restarts, slow scratch folders, closing
    comms) stay off stderr while it runs: what matters reaches the user as our errors
    (a worker that keeps dying, a scheduler that does not answer); ``-q`` stays silent."""
    import warnings

    previous = logging.root.manager.disable
    logging.disable(logging.ERROR)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            yield
    finally:
        logging.disable(previous)


#: Dask's nanny sets MALLOC_TRIM_THRESHOLD_ in its workers (to hand freed memory back
#: sooner); with it glibc maps every array over 128 kB afresh, and a sweep's numpy work
#: runs ~1.5x slower (measured: 0.84 s against 0.56 s for one all-methods point). The
#: pool this module starts goes without it; OMP/MKL/OpenBLAS stay at one thread per worker.
NANNY_ENV = {"distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None}


@contextlib.contextmanager
def _environ_kept():
    """The nannies of a LocalCluster run in this process and write their workers'
    variables (OMP_NUM_THREADS=1...) into its os.environ: put it back afterwards."""
    import os

    saved = dict(os.environ)
    try:
        yield
    finally:
        for key in set(os.environ) - set(saved):
            del os.environ[key]
        for key, value in saved.items():
            if os.environ.get(key) != value:
                os.environ[key] = value


def _connect(scheduler: Scheduler, n_tasks: int):
    """(client, cluster or None)."""
    import dask
    from dask.distributed import Client, LocalCluster

    if scheduler.kind == "processes":
        workers = max(1, min(scheduler.workers or 1, n_tasks))
        with dask.config.set(NANNY_ENV):
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   host="127.0.0.1", dashboard_address=None,
                                   # as in this process (_quiet_logs): a worker's closing
                                   # chatter (a heartbeat after the scheduler left) stays
                                   # off stderr; what matters reaches the user as our errors
                                   silence_logs=logging.CRITICAL,
                                   preload=["sinscli.distributed.worker_setup"],
                                   # its HTTP server (health, metrics) on a free loopback
                                   # port, not the dashboard's 8787 another cluster may hold
                                   scheduler_kwargs={"dashboard": False,
                                                     "dashboard_address": "127.0.0.1:0"})
        try:
            return Client(cluster), cluster
        except BaseException:
            cluster.close()
            raise
    timeout = connect_timeout()
    probe_tcp(scheduler.address, timeout)        # not Dask, or silent: refused, never a hang
    try:
        return Client(scheduler.address, timeout=timeout), None
    except (OSError, TimeoutError) as exc:
        raise DistributedError(f"no Dask scheduler answered within {timeout:g} s ({type(exc).__name__}: "
                               f"{str(exc).splitlines()[0] if str(exc) else 'no reply'}); "
                               "start one with `dask scheduler` and its workers with "
                               f"`dask worker {scheduler.address}`", option="scheduler",
                               value=scheduler.address) from None


@contextlib.contextmanager
def quiet():
    """While a run uses Dask: its logs and warnings off stderr (:func:`_quiet_logs`) and
    this process's environment put back afterwards (:func:`_environ_kept`)."""
    with _quiet_logs(), _environ_kept():
        yield


class Pool:
    """A client of a cluster (and the cluster itself when this command started it)."""

    def __init__(self, scheduler: Scheduler, client, cluster):
        self.scheduler, self.client, self.cluster = scheduler, client, cluster
        self.run = uuid.uuid4().hex[:10]

    def workers(self) -> int:
        """Worker threads the cluster has now (at least 1)."""
        return max(1, sum(self.client.nthreads().values()))

    def submit(self, bundles, fn, shared) -> dict:
        """One Dask task per bundle (:func:`sinscli.distributed.planner.run_bundle`), the
        dearest first: ``{future: bundle}``."""
        from sinscli.distributed.planner import run_bundle

        futures = {}
        for k, bundle in enumerate(bundles):
            fut = self.client.submit(run_bundle, fn, shared, [t.args for t in bundle],
                                     key=f"sinscli-{self.run}-{bundle[0].id}-{k}",
                                     pure=False, retries=0, priority=len(bundles) - k)
            futures[fut] = bundle
        return futures

    def gather(self, futures: dict) -> Iterator[tuple[list, object]]:
        """Yield ``(bundle, result)`` as the bundles finish; a bundle whose workers keep
        dying is an error (the finished ones are kept)."""
        from dask.distributed import as_completed
        from distributed.scheduler import KilledWorker

        try:
            for fut in as_completed(list(futures)):
                bundle = futures.pop(fut)
                try:
                    result = fut.result()
                except KilledWorker as exc:
                    raise DistributedError(
                        f"task {bundle[0].id} ({bundle[0].label}) killed its workers "
                        f"repeatedly ({exc}); the finished tasks are kept: rerun with "
                        "<<resume>>", option="scheduler", value=self.scheduler.text) from None
                fut.release()
                yield bundle, result
        finally:
            for fut in list(futures):
                fut.cancel()

    def close(self) -> None:
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()


def open_pool(scheduler: Scheduler, n_tasks: int) -> Pool:
    """Start the ``processes`` pool (at most one worker per task) or connect to the
    ``tcp://`` scheduler."""
    require_dask(scheduler, load=True)
    client, cluster = _connect(scheduler, n_tasks)
    return Pool(scheduler, client, cluster)

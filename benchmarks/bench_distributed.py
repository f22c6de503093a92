"""Sweeps on Dask: the Fig. 5 sweep (configs/thesis/fig5.yaml: 61 mu points x 5 methods,
one task per point) and the large one (configs/thesis/all_methods.yaml: 61 points x every
method) run in this process (the baseline, measured here in the same run) and on
``--scheduler processes`` (a LocalCluster of one worker per core: 2 here), both through
run_sweep with the partial-results store as the command uses it; wall times (the pool's
include starting and closing the cluster) and their ratio. Then what Dask adds: the
start and close of the pool, and the overhead per task (trivial tasks through the same
runner on a running cluster), from which the break-even size follows.
"""

from __future__ import annotations

import os
import statistics
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
FIG5 = REPO / "configs" / "thesis" / "fig5.yaml"
ALL = REPO / "configs" / "thesis" / "all_methods.yaml"


def _sweep(config: Path, scheduler) -> tuple[float, object]:
    from sinscli.config import load_config
    from sinscli.drift.sweep import SweepConfig, run_sweep, sweep_parts

    cfg = load_config(config, SweepConfig)
    with tempfile.TemporaryDirectory() as d:
        parts = sweep_parts(cfg, Path(d) / "sweep.parquet")
        t0 = time.perf_counter()
        df = run_sweep(cfg, scheduler=scheduler, parts=parts)
        wall = time.perf_counter() - t0
        parts.discard()
    return wall, df


def _noop(shared, i):
    return [{"i": i}]


def _trivial(address: str, n: int) -> float:
    """Wall time of ``n`` trivial tasks through sinscli's runner on a running cluster."""
    from sinscli.distributed import Task, execute, parse_scheduler
    from sinscli.distributed.codecs import Rows

    tasks = [Task(f"t{i:05d}", str(i), (i,)) for i in range(n)]
    t0 = time.perf_counter()
    execute(tasks, _noop, None, Rows, scheduler=parse_scheduler(address))
    return time.perf_counter() - t0


def _pool_start_close() -> tuple[float, float, str]:
    import logging

    import dask
    from dask.distributed import Client, LocalCluster

    from sinscli.distributed.scheduler import local_cores

    from sinscli.distributed.dask_backend import NANNY_ENV

    t0 = time.perf_counter()
    with dask.config.set(NANNY_ENV):                     # as the command starts its pool
        cluster = LocalCluster(n_workers=local_cores(), threads_per_worker=1, processes=True,
                               host="127.0.0.1", dashboard_address=None,
                               silence_logs=logging.ERROR,
                               scheduler_kwargs={"dashboard": False,
                                                 "dashboard_address": "127.0.0.1:0"})
    client = Client(cluster)
    client.wait_for_workers(local_cores())
    start = time.perf_counter() - t0
    return start, cluster, client


def main() -> None:
    from sinscli.distributed import parse_scheduler

    pool = parse_scheduler("processes")
    print(f"{pool.workers} worker process(es) on {os.cpu_count()} core(s); load average "
          f"{os.getloadavg()[0]:.2f} at the start (other work on the machine skews the times)")
    _sweep(FIG5, None)                                        # warm imports and kernels
    rows = {}
    for name, config, repeats in (("Fig. 5 sweep (fig5.yaml)", FIG5, 3),
                                  ("large sweep (all_methods.yaml)", ALL, 1)):
        inproc = [_sweep(config, None) for _ in range(repeats)]
        local = [_sweep(config, pool) for _ in range(repeats)]
        t_in = statistics.median(t for t, _ in inproc)
        t_pool = statistics.median(t for t, _ in local)
        same = all(df.equals(inproc[0][1]) for _, df in local)
        n_tasks = inproc[0][1][["amplitude", "epsilon", "mu"]].drop_duplicates().shape[0]
        rows[name] = (t_in, t_pool, n_tasks)
        print(f"{name}: {len(inproc[0][1])} drifts in {n_tasks} tasks; in-process "
              f"{t_in:6.2f} s (baseline), processes {t_pool:6.2f} s -> speed-up "
              f"{t_in / t_pool:4.2f}x (median of {repeats}); tables identical: {same}")

    start, cluster, client = _pool_start_close()
    try:
        address = cluster.scheduler_address
        _trivial(address, 20)                                 # warm the workers
        t_few = statistics.median(_trivial(address, 10) for _ in range(3))
        t_many = statistics.median(_trivial(address, 410) for _ in range(3))
    finally:
        t0 = time.perf_counter()
        client.close()
        cluster.close()
        close = time.perf_counter() - t0
    per_task = (t_many - t_few) / 400
    print(f"Dask adds: pool start {start:.2f} s + close {close:.2f} s, and "
          f"{per_task * 1e3:.2f} ms per task (400 trivial tasks through the runner: "
          f"submit, run, gather, decode)")
    t_in, t_pool, n = rows["Fig. 5 sweep (fig5.yaml)"]
    fixed = t_pool - t_in / pool.workers
    print(f"Fig. 5: {t_in / n * 1e3:.1f} ms of work per task on average; the pool's fixed "
          f"cost in that run (its wall minus the in-process wall / {pool.workers}) "
          f"{fixed:.2f} s, worker start-up (imports, cached kernels) included")
    if pool.workers > 1:
        gain = 1 - 1 / pool.workers
        print(f"break-even: the pool pays once the in-process run takes more than about "
              f"{fixed / gain:.1f} s (fixed cost / (1 - 1/{pool.workers})), with tasks well "
              f"above {per_task * 1e3:.1f} ms each")


if __name__ == "__main__":
    main()

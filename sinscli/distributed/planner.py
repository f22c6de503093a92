"""Where a split run's tasks go, and in which bundles (no Dask import).

Every :class:`~sinscli.distributed.runner.Task` carries an estimated cost in seconds of
this process's time (its command's cost model, e.g. gyro samples x methods for a sweep
point). From them:

- :func:`use_pool`: a ``processes`` pool is started only when the whole job is worth
  more than :func:`pool_min_seconds` of work and the machine has idle cores for it; else
  the job runs in this process (a pool costs ~1.5 s to start on 2 cores — its workers'
  imports and cached kernels — and would make a small job slower, never faster);
- :func:`bundles`: the tasks handed to Dask are grouped into bundles of about equal cost
  (longest task first to the least loaded bundle), a few per worker — so each Dask task is
  far above its ~4 ms overhead, and the workers still finish together;
- :func:`run_bundle`: what a worker runs for one bundle, with its own resource use
  (peak RSS, CPU time) reported back beside the results.

The bundling changes where tasks run, never their results: each task's result is still
kept (and stored) by its own id.
"""

from __future__ import annotations

import heapq
import os

#: below this many seconds of estimated work a ``processes`` pool is not started (env
#: SINSCLI_POOL_MIN_S; 0 always starts it): with 2 workers the pool pays once T/2 plus its
#: fixed ~1.5 s is under T
POOL_MIN_S = 3.0
#: bundles per worker: enough for the last ones to even out the workers' loads
BUNDLES_PER_WORKER = 3
#: a bundle is worth at least this many seconds (Dask adds ~4 ms per task)
MIN_BUNDLE_S = 0.05


def pool_min_seconds() -> float:
    """:data:`POOL_MIN_S`, or SINSCLI_POOL_MIN_S (seconds >= 0) when set."""
    from sinscli.distributed.scheduler import env_seconds

    return env_seconds("SINSCLI_POOL_MIN_S", POOL_MIN_S, zero_ok=True)


def total_cost(tasks) -> float:
    """Estimated seconds of the tasks, in this process."""
    return float(sum(t.cost for t in tasks))


def use_pool(tasks, workers: int = 2) -> tuple[bool, str]:
    """(start the ``processes`` pool of ``workers``?, why) for the tasks still to run.

    No pool for less than :func:`pool_min_seconds` of estimated work, nor when the
    machine's cores are busy with other work (fewer than :data:`MIN_IDLE_CORES` idle over
    :data:`IDLE_WINDOW_S`): the workers would only share this command's cores, at the cost
    of their start-up. SINSCLI_POOL_MIN_S=0 always starts it."""
    est, least = total_cost(tasks), pool_min_seconds()
    if least == 0:
        return True, ""
    if est < least:
        return False, (f"ran in this process: ~{est:.1f} s of work, too little to pay for a "
                       f"local pool (it pays from ~{least:g} s; SINSCLI_POOL_MIN_S=0 "
                       "forces it)")
    idle = idle_cores()
    if workers > 1 and idle is not None and idle < MIN_IDLE_CORES:
        return False, (f"ran in this process: ~{est:.1f} s of work, but only {idle:.1f} "
                       f"core(s) of {os.cpu_count()} idle (other work on the machine): a "
                       "pool would share them (SINSCLI_POOL_MIN_S=0 forces it)")
    return True, ""


#: a pool is started only if at least this many cores are idle
MIN_IDLE_CORES = 1.5
#: over this long (s), from /proc/stat
IDLE_WINDOW_S = 0.15


def idle_cores(window: float = IDLE_WINDOW_S) -> float | None:
    """Cores left idle by every process over the next ``window`` s (/proc/stat), or None
    where that cannot be read."""
    import time

    def sample():
        with open("/proc/stat") as f:
            fields = [float(x) for x in f.readline().split()[1:]]
        return fields[3] + fields[4], sum(fields[:8])     # idle + iowait, all but guests
    try:
        idle0, total0 = sample()
        time.sleep(window)
        idle1, total1 = sample()
    except (OSError, ValueError, IndexError):
        return None
    if total1 <= total0:
        return None
    return (idle1 - idle0) / (total1 - total0) * (os.cpu_count() or 1)


def bundles(tasks, workers: int, per_worker: int = BUNDLES_PER_WORKER) -> list[list]:
    """The tasks in bundles of about equal estimated cost, the dearest bundle first.

    Parameters
    ----------
    tasks : the tasks to hand out (each with ``cost`` in s).
    workers : workers that will run them.
    per_worker : bundles per worker (fewer when the tasks are few or cheap).

    Returns
    -------
    list of lists of tasks, each in the order given; every task in exactly one.
    """
    tasks = list(tasks)
    if not tasks:
        return []
    n = max(1, min(len(tasks), workers * per_worker,
                   int(total_cost(tasks) / MIN_BUNDLE_S) or 1))
    heap = [(0.0, i, []) for i in range(n)]
    order = sorted(range(len(tasks)), key=lambda i: -tasks[i].cost)
    for i in order:                    # longest first, each to the least loaded bundle
        load, k, members = heapq.heappop(heap)
        members.append(i)
        heapq.heappush(heap, (load + tasks[i].cost, k, members))
    full = sorted((b for b in heap if b[2]), key=lambda b: (-b[0], b[1]))
    return [[tasks[i] for i in sorted(members)] for _, _, members in full]


def run_bundle(fn, shared, arg_lists) -> tuple[list, dict]:
    """On a worker: ``[fn(shared, *args) for args in arg_lists]`` and the worker's own
    resource use so far (``pid``, ``rss_mb`` peak resident memory in MB, ``cpu_s`` user +
    system CPU seconds) and the bundle's wall and CPU time (``busy_s``, ``busy_cpu_s``), so the command can report what its workers used."""
    import resource
    import time

    t0, c0 = time.perf_counter(), time.process_time()
    results = [fn(shared, *args) for args in arg_lists]
    use = resource.getrusage(resource.RUSAGE_SELF)
    return results, {"pid": os.getpid(), "rss_mb": use.ru_maxrss / 1024.0,
                     "cpu_s": use.ru_utime + use.ru_stime,
                     "busy_s": time.perf_counter() - t0,
                     "busy_cpu_s": time.process_time() - c0}

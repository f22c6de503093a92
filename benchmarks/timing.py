"""The timing rules of the benchmarks: the median wall time of in-process repeats, and the
wall time and peak RSS of a child process."""

from __future__ import annotations

import os
import statistics
import subprocess
import time


def median_seconds(fn, repeats: int = 5) -> float:
    """Median wall time (s) of ``repeats`` calls of ``fn()``."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def child(cmd, env=None) -> tuple[float, float]:
    """(wall s, peak RSS MB) of ``cmd`` run as a child (``wait4``: its own rusage, not
    other children's); raises if it fails."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    if os.waitstatus_to_exitcode(status) != 0:
        raise RuntimeError(f"{' '.join(map(str, cmd))} failed: {proc.stderr.read().decode()[-500:]}")
    return wall, usage.ru_maxrss / 1024

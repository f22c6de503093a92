"""The one timing rule of the in-process benchmarks: the median wall time of repeats."""

from __future__ import annotations

import statistics
import time


def median_seconds(fn, repeats: int = 5) -> float:
    """Median wall time (s) of ``repeats`` calls of ``fn()``."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)

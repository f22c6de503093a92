"""The compiled loop of :mod:`sinscli.noise.allan` (built ahead of time:
:mod:`sinscli.compiled`)."""

from __future__ import annotations

from sinscli.compiled import kernel
from sinscli.numba_cache import cache_setting

_JIT = dict(cache=cache_setting(__file__), nogil=True)


@kernel(("f8[::1]", "i8", "i8[::1]", "f8[::1]", "i8[::1]"), **_JIT)
def _second_difference_sums(z, start, ms, sums, counts):
    """Add Σ (z[e] − 2 z[e−m] + z[e−2m])² over e ≥ max(start, 2m), for every m of ``ms``."""
    n = z.shape[0]
    for j in range(ms.shape[0]):
        m = ms[j]
        first = max(start, 2 * m)
        acc = 0.0
        for e in range(first, n):
            d = z[e] - 2.0 * z[e - m] + z[e - 2 * m]
            acc += d * d
        sums[j] += acc
        if n > first:
            counts[j] += n - first

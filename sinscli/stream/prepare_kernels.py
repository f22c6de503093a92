"""The compiled loops of :mod:`sinscli.stream.prepare` (built ahead of time:
:mod:`sinscli.compiled`)."""

from __future__ import annotations

import numpy as np

from sinscli.compiled import kernel
from sinscli.numba_cache import cache_setting

_JIT = dict(cache=cache_setting(__file__), nogil=True)


@kernel(("f8[::1]", "f8[::1]", "f8[::1]", "f8[::1]", "f8", "f8[::1]", "b1", "f8[:,::1]"), **_JIT)
def _gyro_samples(gx, gy, gz, t, t_before, bias, increments, out):
    prev = t_before
    b0, b1, b2 = bias[0], bias[1], bias[2]
    for k in range(gx.shape[0]):
        if increments:
            step = t[k] - prev
            prev = t[k]
            out[k, 0] = gx[k] - b0 * step
            out[k, 1] = gy[k] - b1 * step
            out[k, 2] = gz[k] - b2 * step
        else:
            out[k, 0] = gx[k] - b0
            out[k, 1] = gy[k] - b1
            out[k, 2] = gz[k] - b2


@kernel(("f8[::1]", "b1"), **_JIT)
def _first_bad(x, nan_ok):
    """(count, first index) of the non-finite values of x (infinite only, ``nan_ok``)."""
    count, first = 0, -1
    for k in range(x.shape[0]):
        v = x[k]
        bad = (v == np.inf or v == -np.inf) if nan_ok else not np.isfinite(v)
        if bad:
            if first < 0:
                first = k
            count += 1
    return count, first


@kernel(("f8[::1]", "f8", "f8", "f8", "i8", "b1"), **_JIT)
def _step_figures(t, before, h, intercept, first_row, grid):
    """Σ(step − h)², max |step − h| and where, max |t − grid| and where (see timebase)."""
    sum_sq, max_step, k_step, max_off, k_off = 0.0, 0.0, -1, 0.0, -1
    prev = before
    for k in range(t.shape[0]):
        if k > 0 or not np.isnan(before):
            e = (t[k] - prev) - h
            sum_sq += e * e
            if abs(e) > max_step or k_step < 0:
                max_step, k_step = abs(e), k
        prev = t[k]
        if grid:
            r = t[k] - (intercept + h * (first_row + k))
            if abs(r) > max_off or k_off < 0:
                max_off, k_off = abs(r), k
    return sum_sq, max_step, k_step, max_off, k_off

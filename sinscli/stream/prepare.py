"""The per-sample steps before integration, compiled: the gyro columns interleaved into
the (n, 3) samples a method's windows are cut from, with a constant bias removed — per
second from rates, times each sample's own interval from increments.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from sinscli.numba_cache import cache_setting

_JIT = dict(cache=cache_setting(__file__), nogil=True)


@nb.njit(**_JIT)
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


def gyro_samples(gx, gy, gz, t, t_before: float, bias, increments: bool) -> np.ndarray:
    """Gyro samples (n, 3) from columns ``gx, gy, gz`` (n,) less ``bias`` (3,) rad/s.

    Increments (rad) lose ``bias·(t_k − t_{k−1})``, the bias over each row's own interval
    (``t_before`` s: the stamp before ``t[0]``, ``t[0] − h`` at the record's start); rates
    (rad/s) lose ``bias``. With a zero bias the samples are the columns' values exactly.
    """
    out = np.empty((len(gx), 3))
    _gyro_samples(np.asarray(gx, dtype=float), np.asarray(gy, dtype=float),
                  np.asarray(gz, dtype=float), np.asarray(t, dtype=float), float(t_before),
                  np.asarray(bias, dtype=float), bool(increments), out)
    return out


@nb.njit(**_JIT)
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


def non_finite(x: np.ndarray, nan_ok: bool) -> tuple[int, int]:
    """(count, first index) of the values of ``x`` (n,) float64 that are NaN or infinite
    (infinite only when NaN means "not available"); (0, −1) when there are none. One
    compiled pass with no temporaries (numpy's ``isfinite`` makes a mask the batch's size)."""
    return _first_bad(np.ascontiguousarray(x, dtype=np.float64), bool(nan_ok))


@nb.njit(**_JIT)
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


def step_figures(t, before: float, h: float, intercept: float, first_row: int, grid: bool):
    """Figures of the stamps ``t`` (s) for :class:`sinscli.pipeline.timebase.TimeBaseCheck`:
    (Σ (Δt − h)², max |Δt − h|, its index in ``t`` (−1: none), max |t_k − (a + k h)| over
    the fitted grid a = ``intercept`` (when ``grid``), its index). ``before``: the stamp
    before ``t[0]`` (NaN: none)."""
    return _step_figures(np.ascontiguousarray(t, dtype=np.float64), float(before), float(h),
                         float(intercept), int(first_row), bool(grid))

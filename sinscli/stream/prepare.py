"""The per-sample steps before integration, compiled: the gyro columns interleaved into
the (n, 3) samples a method's windows are cut from, with a constant bias removed — per
second from rates, times each sample's own interval from increments.
"""

from __future__ import annotations

import numpy as np

from sinscli.stream.prepare_kernels import _first_bad, _gyro_samples, _step_figures


def gyro_samples(gx, gy, gz, t, t_before: float, bias, increments: bool,
                 out: np.ndarray | None = None) -> np.ndarray:
    """Gyro samples (n, 3) from columns ``gx, gy, gz`` (n,) less ``bias`` (3,) rad/s.

    Increments (rad) lose ``bias·(t_k − t_{k−1})``, the bias over each row's own interval
    (``t_before`` s: the stamp before ``t[0]``, ``t[0] − h`` at the record's start); rates
    (rad/s) lose ``bias``. With a zero bias the samples are the columns' values exactly.
    ``out``: a C-contiguous (n, 3) float64 buffer to fill (returned), else allocated.
    """
    if out is None:
        out = np.empty((len(gx), 3))
    f8 = np.float64
    _gyro_samples(np.ascontiguousarray(gx, dtype=f8), np.ascontiguousarray(gy, dtype=f8),
                  np.ascontiguousarray(gz, dtype=f8), np.ascontiguousarray(t, dtype=f8),
                  float(t_before), np.ascontiguousarray(bias, dtype=f8), bool(increments), out)
    return out


def non_finite(x: np.ndarray, nan_ok: bool) -> tuple[int, int]:
    """(count, first index) of the values of ``x`` (n,) float64 that are NaN or infinite
    (infinite only when NaN means "not available"); (0, −1) when there are none. One
    compiled pass with no temporaries (numpy's ``isfinite`` makes a mask the batch's size)."""
    return _first_bad(np.ascontiguousarray(x, dtype=np.float64), bool(nan_ok))


def step_figures(t, before: float, h: float, intercept: float, first_row: int, grid: bool):
    """Figures of the stamps ``t`` (s) for :class:`sinscli.pipeline.timebase.TimeBaseCheck`:
    (Σ (Δt − h)², max |Δt − h|, its index in ``t`` (−1: none), max |t_k − (a + k h)| over
    the fitted grid a = ``intercept`` (when ``grid``), its index). ``before``: the stamp
    before ``t[0]`` (NaN: none)."""
    return _step_figures(np.ascontiguousarray(t, dtype=np.float64), float(before), float(h),
                         float(intercept), int(first_row), bool(grid))

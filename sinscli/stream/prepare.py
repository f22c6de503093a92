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

"""The gyro's g-sensitivity: a 3 × 3 term of gyro output per specific force.

Model ``U_g = B + K ω + G f`` (``G`` in output units per m/s²; MEMS gyros have
0.01–0.1 °/s per g; the "g-sensitivity" of IEEE Std 1431-2004, the Coriolis vibratory
gyro standard). In static holds ``ω`` is the Earth's rate only, known or negligible, so
the hold means give, per gyro axis, four unknowns ``B_i, G_i·`` in
``Ū_p − K ω_p = B + G f_p`` over the holds' calibrated specific forces ``f_p``: least
squares with rows ``[1, f_p]``, identified when the holds' gravity directions are not
coplanar (the six-position holds, or the poses of a multi-pose session). Standard errors
from the residuals (``s² (AᵀA)⁻¹`` per axis).
"""

from __future__ import annotations

import numpy as np

from sinscli.calibration.estimators.base import CalibrationError, design_rank


def fit_g_sensitivity(gyro_means: np.ndarray, f: np.ndarray, where: str):
    """Bias and g-sensitivity from static holds.

    Parameters
    ----------
    gyro_means : (P, 3) mean gyro output per hold, the Earth-rate part removed.
    f : (P, 3) calibrated mean specific force per hold, m/s².

    Returns
    -------
    bias (3,), g (3, 3), bias_se (3,) or None, g_se (3, 3) or None, residuals (P, 3)

    Raises
    ------
    CalibrationError
        Fewer than 4 holds or coplanar gravity directions (G not identified).
    """
    a = np.hstack([np.ones((len(f), 1)), f])
    rank = design_rank(a)
    if len(f) < 4 or rank < 4:
        raise CalibrationError(
            f"{where}: the gyro g-sensitivity needs static holds with gravity along at least "
            f"three non-coplanar directions ({len(f)} hold(s), design rank {rank})",
            option="g_sensitivity")
    x, *_ = np.linalg.lstsq(a, gyro_means, rcond=None)              # (4, 3)
    res = gyro_means - a @ x
    dof = len(f) - 4
    bias_se = g_se = None
    if dof > 0:
        s2 = (res ** 2).sum(axis=0) / dof                            # (3,) per gyro axis
        d = np.diag(np.linalg.inv(a.T @ a))
        bias_se = np.sqrt(s2 * d[0])
        g_se = np.sqrt(s2[:, None] * d[1:][None, :])
    return x[0], x[1:].T, bias_se, g_se, res

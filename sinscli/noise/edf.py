"""Equivalent degrees of freedom of overlapping Allan variance estimates, and their
confidence intervals.

An Allan variance estimate ``σ̂²`` is treated as ``σ² χ²_ν / ν`` with ``ν`` the
equivalent degrees of freedom (EDF), which depend on the noise type dominating at that τ,
the number ``N`` of integral (phase) points and the averaging factor ``m``. The formulas
are the approximations of Howe, Allan & Barnes (1981, "Properties of signal sources and
measurement methods", Proc. 35th Frequency Control Symposium), as tabulated for the
overlapping estimator in Riley (2008, NIST SP 1065, sec. 5.2.7); flicker FM at ``m = 1``
is ``2 (N − 2)² / (2.3 N − 4.9)`` (the square is needed for an EDF that grows with ``N``). Noise types are named by
the exponent ``α`` of the rate PSD ``S(f) ∝ f^α``, in inertial-sensor terms (IEEE Std
952-1997 Annex C):

=====  ==================  ==============================
  α    clock name          inertial term
=====  ==================  ==============================
  2    white PM            quantization (angle white noise)
  0    white FM            angle / velocity random walk
 −1    flicker FM          bias instability
 −2    random-walk FM      rate random walk
=====  ==================  ==============================

A rate ramp (``σ² ∝ τ²``) is deterministic; its points take the random-walk formula.
"""

from __future__ import annotations

import numpy as np

#: the noise types (α) these formulas know
ALPHAS = (2, 0, -1, -2)


def edf(n_points, m, alpha) -> np.ndarray:
    """Equivalent degrees of freedom of the overlapping Allan variance.

    Parameters
    ----------
    n_points : int or array
        ``N``, integral (phase) points of the stretch: samples + 1.
    m : int or array
        Averaging factor (τ = m h).
    alpha : int or array
        Noise type, one of :data:`ALPHAS` (anything below −2 is taken as −2).

    Returns
    -------
    ndarray
        ``ν ≥ 1`` (broadcast shape of the inputs); 0 where no term exists (``N ≤ 2m``).
    """
    N, m, a = np.broadcast_arrays(np.asarray(n_points, float), np.asarray(m, float),
                                  np.asarray(alpha, float))
    out = np.zeros(N.shape)
    ok = N > 2 * m
    with np.errstate(all="ignore"):
        white_pm = (N + 1) * (N - 2 * m) / (2 * (N - m))
        white_fm = (3 * (N - 1) / (2 * m) - 2 * (N - 2) / N) * 4 * m ** 2 / (4 * m ** 2 + 5)
        flicker_fm = np.where(m == 1, 2 * (N - 2) ** 2 / (2.3 * N - 4.9),
                              5 * N ** 2 / (4 * m * (N + 3 * m)))
        rw_fm = (N - 2) / (m * (N - 3) ** 2) * ((N - 1) ** 2 - 3 * m * (N - 1) + 4 * m ** 2)
    val = np.select([a >= 1, a >= -0.5, a >= -1.5], [white_pm, white_fm, flicker_fm], rw_fm)
    out[ok] = np.maximum(val[ok], 1.0)
    return out


def avar_interval(avar, nu, confidence: float = 0.683) -> tuple[np.ndarray, np.ndarray]:
    """Two-sided chi-squared interval of the Allan variance.

    Parameters
    ----------
    avar : array, shape (P,)
        Estimates σ̂².
    nu : array, shape (P,)
        Their EDF (:func:`edf`); NaN limits where ``ν`` is 0.
    confidence : float
        Coverage of the interval (0.683: "1 σ").

    Returns
    -------
    lo, hi : ndarray, shape (P,)
        ``σ̂² ν / χ²_{(1±p)/2}(ν)``; take square roots for the deviation.
    """
    from scipy.stats import chi2

    avar = np.asarray(avar, float)
    nu = np.asarray(nu, float)
    lo = np.full(avar.shape, np.nan)
    hi = np.full(avar.shape, np.nan)
    ok = nu > 0
    tail = (1.0 - confidence) / 2.0
    lo[ok] = avar[ok] * nu[ok] / chi2.ppf(1.0 - tail, nu[ok])
    hi[ok] = avar[ok] * nu[ok] / chi2.ppf(tail, nu[ok])
    return lo, hi

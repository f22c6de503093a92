"""Correlation between overlapping Allan variance estimates at different τ.

Estimates on one record at neighbouring averaging times share most of their data, so a
fit over a τ grid must not treat them as independent. For a Gaussian signal whose
increments ``x`` have the (two-sided, per cycle/sample) spectrum ``P(ν)``, the second
differences at factor ``m`` are ``x`` filtered by ``C_m``, ``|C_m(ν)|² = 4 sin⁴(πνm) /
sin²(πν)``; for a record much longer than both factors,

    cov(σ̂²_a, σ̂²_b) ∝ Σ_lag r_ab(lag)² = 2 ∫_0^½ P(ν)² |C_a(ν)|² |C_b(ν)|² dν

(``r_ab`` the cross-covariance of the two difference sequences, Parseval's theorem, and
``cov(u², v²) = 2 cov(u, v)²``). This module evaluates the correlation coefficient this
gives. The spectrum is that of the identified model (IEEE Std 952-1997 Annex C terms, in
increments of one sample ``h``):

- quantization ``Q`` (angle white noise): ``P = 4 Q² sin²(πν)``;
- white rate ``N``: ``P = N² h``;
- flicker bias instability ``B``: ``P = h² B² / (2 sin πν)``;
- rate random walk ``K``: ``P = h³ K² / (4 sin² πν)``;
- a rate ramp is deterministic and adds nothing.

Quadrature: a uniform grid that resolves the faster factor's oscillation (period ``1/b``
in ν) where that is affordable (``b ≤`` :data:`EXACT_UP_TO`, or ``b / a < 16``, then up
to ``ν = 64/a`` beyond which the integrand has fallen by ``(64)⁻³``); otherwise the
faster oscillation is replaced by its mean (``sin⁴ → 3/8``) above ``ν = 64/b``.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

#: pairs whose larger factor is at most this are integrated exactly over (0, 1/2]
EXACT_UP_TO = 2048
_PER_PERIOD = 8
_CUT = 64.0


#: the random terms, in the order of the moment tables
SPECTRAL_TERMS = ("quantization", "white", "bias_instability", "rate_random_walk")
_PAIRS = tuple((i, j) for i in range(4) for j in range(i, 4))


def _components(nu: np.ndarray, h: float) -> np.ndarray:
    """P(ν) of the increments of each term at unit coefficient, shape (4, len(ν))."""
    s = np.sin(np.pi * nu)
    return np.stack([4.0 * s ** 2, np.full_like(nu, h), h ** 2 / (2.0 * s),
                     h ** 3 / (4.0 * s ** 2)])


def _kernel(nu: np.ndarray, m: int) -> np.ndarray:
    s = np.sin(np.pi * nu)
    return 4.0 * np.sin(np.pi * nu * m) ** 4 / s ** 2


def _midpoints(lo: float, hi: float, step: float) -> tuple[np.ndarray, float]:
    n = max(int(np.ceil((hi - lo) / step)), 1)
    width = (hi - lo) / n
    return lo + (np.arange(n) + 0.5) * width, width


def _products(nu: np.ndarray, h: float) -> np.ndarray:
    """p_t p_t' for the term pairs of :data:`_PAIRS` (off-diagonal ones doubled),
    shape (10, len(ν))."""
    p = _components(nu, h)
    return np.stack([p[i] * p[j] * (1.0 if i == j else 2.0) for i, j in _PAIRS])


def _row(ms: np.ndarray, j: int, h: float, lo: int) -> np.ndarray:
    """2 ∫_0^½ p_t p_t' |C_a|² |C_b|² dν for b = ms[j], every a = ms[lo..j] (a ≤ b) and
    every term pair: shape (10, j − lo + 1)."""
    b = int(ms[j])
    a_all = ms[lo:j + 1].astype(np.int64)
    out = np.zeros((len(_PAIRS), len(a_all)))
    exact = (a_all * 16 > b) if b > EXACT_UP_TO else np.ones(len(a_all), bool)
    if exact.any():
        # one grid for all of them: up to 1/2, or to 64/a_min beyond which the integrand
        # has fallen by 64^-3
        top = 0.5 if b <= EXACT_UP_TO else min(0.5, _CUT / int(a_all[exact].min()))
        nu, w = _midpoints(0.0, top, 1.0 / (_PER_PERIOD * b))
        base = _products(nu, h) * (_kernel(nu, b) * (2.0 * w))
        for k in np.flatnonzero(exact):
            out[:, k] = base @ _kernel(nu, int(a_all[k]))
    if not exact.all():
        split = _CUT / b
        nu, w = _midpoints(0.0, split, 1.0 / (_PER_PERIOD * b))
        head = _products(nu, h) * (_kernel(nu, b) * (2.0 * w))
        for k in np.flatnonzero(~exact):
            a = int(a_all[k])
            out[:, k] = head @ _kernel(nu, a)
            top = min(0.5, _CUT / a)
            if top > split:
                # the faster oscillation averaged: sin⁴(πνb) -> 3/8
                nu2, w2 = _midpoints(split, top, 1.0 / (_PER_PERIOD * a))
                mean_b = 1.5 / np.sin(np.pi * nu2) ** 2
                out[:, k] += _products(nu2, h) @ (_kernel(nu2, a) * mean_b * (2.0 * w2))
    return out


@lru_cache(maxsize=8)
def _moments(ms: tuple, h: float, max_ratio: float) -> np.ndarray:
    """The integrals of :func:`_row` for every pair of factors, shape (10, P, P); pairs
    further apart than ``max_ratio`` are 0. Independent of the coefficients, so computed
    once per grid (and shared by the axes of one record)."""
    arr = np.asarray(ms, dtype=np.int64)
    p = len(arr)
    out = np.zeros((len(_PAIRS), p, p))
    for j in range(p):
        lo = int(np.searchsorted(arr, arr[j] / max_ratio))
        row = _row(arr, j, h, lo)
        out[:, lo:j + 1, j] = row
        out[:, j, lo:j + 1] = row
    return out


def _integrals(ms, h: float, coef: dict[str, float], max_ratio: float) -> np.ndarray:
    """2 ∫_0^½ P² |C_a|² |C_b|² dν for the model ``coef``, shape (P, P)."""
    c = np.array([max(coef.get(t, 0.0), 0.0) for t in SPECTRAL_TERMS])
    weights = np.array([c[i] * c[j] for i, j in _PAIRS])
    return np.tensordot(weights, _moments(tuple(int(m) for m in ms), float(h), max_ratio), 1)


#: the term whose pure spectrum stands for noise type α in the finite-record correction
_PURE = {2: "quantization", 0: "white", -1: "bias_instability", -2: "rate_random_walk"}


def avar_covariance(ms: np.ndarray, h: float, coef: dict[str, float], n_terms: np.ndarray,
                    edf: np.ndarray, alpha: np.ndarray, pure_avar,
                    max_ratio: float = 4096.0) -> np.ndarray:
    """Covariance matrix of overlapping Allan variance estimates on one record.

    ``cov(σ̂²_a, σ̂²_b) = 2 I_ab / (max(n_a, n_b) 4 m_a² m_b² h⁴)`` with ``I_ab`` the integral
    of the module docstring and ``n`` the number of (overlapping) terms, which is exact for
    any mixture of the terms as the record grows. For short records each point is scaled by
    the ratio of the EDF variance ``2 σ⁴/ν`` of its dominant noise type (which holds at any
    length, :mod:`sinscli.noise.edf`) to what the formula gives for that type alone.

    Parameters
    ----------
    ms : ndarray of int, shape (P,)
        Averaging factors.
    h : float
        Sample interval, s.
    coef : dict
        Model terms, name -> amplitude² (SI), see :func:`avar_correlation`.
    n_terms : ndarray, shape (P,)
        Second differences summed per point by the full overlapping estimate (over all
        stretches).
    edf, alpha : ndarray, shape (P,)
        EDF of the dominant noise type at each point, and that type.
    pure_avar : callable
        ``pure_avar(name, tau)``: σ²(τ) of the term ``name`` at unit coefficient.

    Returns
    -------
    ndarray, shape (P, P)
        In (u²)², u the rate unit.
    """
    ms = np.asarray(ms, dtype=np.int64)
    n_terms = np.asarray(n_terms, float)
    scale = 4.0 * (ms.astype(float) * h) ** 2
    full = _integrals(ms, h, coef, max_ratio)
    moments = _moments(tuple(int(m) for m in ms), float(h), max_ratio)
    factor = np.ones(len(ms))
    for i, m in enumerate(ms):
        name = _PURE.get(int(alpha[i]), "rate_random_walk")
        t = SPECTRAL_TERMS.index(name)
        pure = 2.0 * moments[_PAIRS.index((t, t)), i, i] / (n_terms[i] * scale[i] ** 2)
        target = 2.0 * pure_avar(name, m * h) ** 2 / edf[i]
        factor[i] = target / pure if pure > 0 else 1.0
    cov = 2.0 * full / (np.maximum.outer(n_terms, n_terms) * np.outer(scale, scale))
    return cov * np.sqrt(np.outer(factor, factor))


def avar_correlation(ms: np.ndarray, h: float, coef: dict[str, float],
                     max_ratio: float = 4096.0) -> np.ndarray:
    """Correlation matrix of overlapping Allan variance estimates on one record.

    Parameters
    ----------
    ms : ndarray of int, shape (P,)
        Averaging factors.
    h : float
        Sample interval, s.
    coef : dict
        Model terms, name -> amplitude² in SI (``quantization`` Q², ``white`` N²,
        ``bias_instability`` B², ``rate_random_walk`` K²; others ignored).
    max_ratio : float
        Pairs whose factors differ by more than this are taken as uncorrelated (for the
        terms above the correlation has fallen below about 1 % there).

    Returns
    -------
    ndarray, shape (P, P)
        Symmetric, unit diagonal (identity if the model has no random term).
    """
    full = _integrals(np.asarray(ms, dtype=np.int64), h, coef, max_ratio)
    diag = np.diag(full).copy()
    if not np.all(diag > 0):
        return np.eye(len(ms))
    return full / np.sqrt(np.outer(diag, diag))

"""Truncated power series ("jets") in an amplitude scale λ, vectorised over phases, for
the fourth-order drift laws (:mod:`sinscli.drift.laws_fourth`).

A jet is an array whose first axis holds the coefficients of λ⁰ … λ^K (K + 1 of them, K =
``ORDER`` = 4 unless a caller asks for more: the order is the first axis's length − 1);
the other axes are the caller's (grid of μ, phases, vector or matrix axes). Products are
Cauchy products truncated above λ^K. The motions' amplitudes carry one power
of λ each, so at λ = 1 the coefficient of λ^r is the term of order r in the amplitudes.

The phase functions met here are trigonometric polynomials whose λ^r coefficient has
degree ≤ r in the phase; on ``N_PHASE`` equally spaced phases (more than twice the
highest degree) their mean and shifts are exact (:func:`phase_mean`, :func:`phase_shift`).
"""

from __future__ import annotations

import math

import numpy as np

ORDER = 4
J = ORDER + 1
#: phases per period: harmonics up to 7 (and products of them up to that) are exact, so
#: jets to λ⁶ are too
N_PHASE = 16


def n_phase(order: int) -> int:
    """Phases per period that make means and shifts exact for jets to λ^``order``: the
    λ^r coefficients have harmonics |n| ≤ r, distinct on n phases while 2·order < n
    (:data:`N_PHASE` up to order 7, so that the lower orders keep their grid)."""
    return max(N_PHASE, 2 * order + 2)


def zeros(shape, order: int = ORDER) -> np.ndarray:
    return np.zeros((order + 1, *shape))


def const(x, order: int = ORDER) -> np.ndarray:
    """The jet whose λ⁰ coefficient is ``x`` (broadcast array)."""
    x = np.asarray(x, dtype=float)
    out = np.zeros((order + 1, *x.shape))
    out[0] = x
    return out


def lin(x, order: int = ORDER) -> np.ndarray:
    """The jet λ·x."""
    x = np.asarray(x, dtype=float)
    out = np.zeros((order + 1, *x.shape))
    out[1] = x
    return out


def _nonzero(x) -> np.ndarray:
    """Indices of the coefficients of the jet ``x`` that are not all zero."""
    return x.any(axis=tuple(range(1, x.ndim))).nonzero()[0]


def mul(a, b, op=np.multiply, order: int | None = None) -> np.ndarray:
    """Truncated Cauchy product Σ_{i+j=r} op(a_i, b_j) (``op`` e.g. np.matmul, np.cross,
    broadcasting over a leading axis); with ``order``, the product truncated above
    λ^order instead (``order`` + 1 coefficients: a caller that multiplies by more O(λ)
    factors does not need the rest). ``b`` may have fewer coefficients than ``a``.

    The products of zero coefficients are skipped (most jets here start at λ¹ or λ²);
    for each nonzero a_i, one call of ``op`` takes all b_j that reach order ≤ K at once
    (the stacked coefficients b_lo … b_hi). Each out_r is still summed in the order of
    ascending i, from zero, so the result is that of the pair-by-pair loop, bit for bit.
    """
    a, b = np.asarray(a), np.asarray(b)
    n = len(a)
    last = n - 1 if order is None else min(order, n - 1)
    na, nb = _nonzero(a), _nonzero(b)
    if not len(na) or not len(nb) or na[0] + nb[0] > last:
        return np.zeros((last + 1, *op(a[0], b[0]).shape), dtype=np.result_type(a, b))
    # both operands with as many axes, so that a_i (one coefficient) broadcasts against
    # the stack of b's
    d = max(a.ndim, b.ndim)
    a = a.reshape(a.shape[:1] + (1,) * (d - a.ndim) + a.shape[1:])
    b = b.reshape(b.shape[:1] + (1,) * (d - b.ndim) + b.shape[1:])
    lo, top = nb[0], nb[-1] + 1
    out = None
    for i in na:
        hi = min(top, last + 1 - i)
        if hi <= lo:
            break
        prod = op(a[i:i + 1], b[lo:hi])
        if out is None:
            out = np.zeros((last + 1, *prod.shape[1:]), dtype=np.result_type(a, b))
        out[i + lo:i + hi] += prod
    return out


def matmul(a, b) -> np.ndarray:
    """Truncated Cauchy product of jets of matrices (:func:`mul` with ``np.matmul``);
    3×3 float64 stacks by the compiled loop of :mod:`sinscli.drift.jets_kernel`."""
    a, b = np.asarray(a), np.asarray(b)
    if not (a.shape[-2:] == b.shape[-2:] == (3, 3) and a.dtype == b.dtype == np.float64):
        return mul(a, b, np.matmul)
    from sinscli.drift.jets_kernel import cauchy33

    last = len(a) - 1
    d = max(a.ndim, b.ndim)                     # as mul: the same number of axes first
    a = a.reshape(a.shape[:1] + (1,) * (d - a.ndim) + a.shape[1:])
    b = b.reshape(b.shape[:1] + (1,) * (d - b.ndim) + b.shape[1:])
    shape = np.broadcast_shapes(a.shape[1:-2], b.shape[1:-2])
    na, nb = _nonzero(a), _nonzero(b)
    if not len(na) or not len(nb) or na[0] + nb[0] > last:
        return np.zeros((last + 1, *shape, 3, 3))

    def flat(x):
        return np.ascontiguousarray(np.broadcast_to(x, x.shape[:1] + shape + (3, 3))
                                    ).reshape(len(x), -1, 3, 3)
    out = cauchy33(flat(a), flat(b), na.astype(np.int64), nb.astype(np.int64), last)
    return out.reshape((last + 1, *shape, 3, 3))


def series(x, coeffs) -> np.ndarray:
    """Σ_k coeffs[k] x^k for a jet x without λ⁰ term (x^k = O(λ^k): k ≤ K suffice);
    ``coeffs`` a function of k. The terms of zero coefficients (sin, cos) are skipped,
    and the powers past the last nonzero one not formed."""
    out = np.zeros_like(x)
    out[0] = coeffs(0)
    c = [coeffs(k) for k in range(len(x))]
    last = max([k for k in range(1, len(x)) if c[k] != 0], default=0)
    power = None
    for k in range(1, last + 1):
        power = x if power is None else mul(power, x)
        if c[k] != 0:
            out = out + c[k] * power
    return out


def _sin_coef(k):
    return 0.0 if k % 2 == 0 else (-1) ** (k // 2) / math.factorial(k)


def _cos_coef(k):
    return 0.0 if k % 2 else (-1) ** (k // 2) / math.factorial(k)


def sin(x):
    return series(x, _sin_coef)


def cos(x):
    return series(x, _cos_coef)


def reciprocal(x) -> np.ndarray:
    """1/x for a scalar jet with a nonzero λ⁰ term."""
    c = x[0]
    u = x / c
    u[0] = 0.0
    return series(u, lambda k: (-1.0) ** k) / c


def _eye_like(x):
    n = x.shape[-1]
    return const(np.broadcast_to(np.eye(n), x.shape[1:]).copy(), len(x) - 1)


def mat_series(x, coeffs) -> np.ndarray:
    """Σ_k coeffs(k) X^k (matrix powers) for a matrix jet X without λ⁰ term."""
    out = coeffs(0) * _eye_like(x)
    power = None
    for k in range(1, len(x)):
        power = x if power is None else matmul(power, x)
        out = out + coeffs(k) * power
    return out


def expm(x):
    """exp(X), X a matrix jet with no λ⁰ term."""
    return mat_series(x, lambda k: 1.0 / math.factorial(k))


def logm(x):
    """log(X) for a matrix jet X = I + O(λ)."""
    return mat_series(x - _eye_like(x), lambda k: 0.0 if k == 0 else (-1.0) ** (k + 1) / k)


def skew(v) -> np.ndarray:
    """[v×] of a (…, 3) array (any leading axes, jets included)."""
    out = np.zeros(v.shape + (3,), dtype=v.dtype)
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    out[..., 0, 1], out[..., 0, 2] = -z, y
    out[..., 1, 0], out[..., 1, 2] = z, -x
    out[..., 2, 0], out[..., 2, 1] = -y, x
    return out


def transpose(x):
    return np.swapaxes(x, -1, -2)


def phase_grid(n: int = N_PHASE) -> np.ndarray:
    return 2 * np.pi * np.arange(n) / n


def phase_mean(x, axis: int) -> np.ndarray:
    """Mean over the phase axis ``axis`` (exact for the jets met here)."""
    return np.mean(x, axis=axis)


def _kappa(kappa, ndim: int, axis: int):
    """κ (one per μ, the axis just before the phase axis) shaped against an array of
    ``ndim`` axes whose phase axis was moved last."""
    return np.asarray(kappa, dtype=float).reshape((-1,) + (1,) * (ndim - axis))


def phase_shift(x, kappa, axis: int) -> np.ndarray:
    """x(φ + κ) from its values on the phase grid (axis ``axis``; the μ axis, of κ, just
    before it), by its harmonics."""
    x = np.moveaxis(x, axis, -1)
    n = x.shape[-1]
    k = np.fft.fftfreq(n, 1.0 / n)
    out = np.fft.ifft(np.fft.fft(x, axis=-1) * np.exp(1j * k * _kappa(kappa, x.ndim, axis)),
                      axis=-1).real
    return np.moveaxis(out, -1, axis)


def solve_shift(r, kappa, axis: int) -> np.ndarray:
    """Periodic q with zero mean and q(φ + κ) − q(φ) = r(φ) − mean r (harmonic by
    harmonic: q̂_n = r̂_n / (e^{inκ} − 1), n ≠ 0)."""
    r = np.moveaxis(r, axis, -1)
    n = r.shape[-1]
    k = np.fft.fftfreq(n, 1.0 / n)
    den = np.exp(1j * k * _kappa(kappa, r.ndim, axis)) - 1.0
    den = np.where(k == 0, 1.0, den)
    spec = np.fft.fft(r, axis=-1) / den
    spec[..., 0] = 0.0
    return np.moveaxis(np.fft.ifft(spec, axis=-1).real, -1, axis)

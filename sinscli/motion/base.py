"""The motion interface and sampling of gyro outputs (rates or increments)."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

#: Gauss–Legendre nodes per interval for increments without a closed form. The integrands
#: are entire functions and an interval spans at most ~1 rad of phase in any study here,
#: so 16 nodes put the quadrature error far below 1e-15 rad (checked in the tests
#: against the closed-form Jacobi–Anger series).
GL_NODES = 16


@lru_cache(maxsize=8)
def _gauss_legendre(n: int):
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (x + 1.0), 0.5 * w


class Motion:
    """Base class: subclasses give ``dcm(t)`` and ``rate(t)``; increments by quadrature
    unless overridden with a closed form.

    Attributes
    ----------
    period_s : float or None
        The motion's period (s), used to measure drift over whole periods.
    """

    period_s: float | None = None

    def dcm(self, t: np.ndarray) -> np.ndarray:
        """Exact DCM body -> reference at times ``t`` (s), shape (..., 3, 3)."""
        raise NotImplementedError

    def rate(self, t: np.ndarray) -> np.ndarray:
        """Exact body angular rate (rad/s, body axes) at times ``t``, shape (..., 3)."""
        raise NotImplementedError

    def quadrature_nodes(self, dt: float) -> int:
        """Gauss–Legendre nodes that integrate this motion's rate over ``dt`` (s) to
        rounding; subclasses that know their bandwidth may use fewer."""
        return GL_NODES

    def increments(self, t0: np.ndarray, t1: np.ndarray, span: float | None = None) -> np.ndarray:
        """Exact gyro angle increments ∫_{t0}^{t1} w dt (rad), shape (..., 3).

        ``span`` (s): the largest |t1 − t0| of the whole record when ``t0``, ``t1`` are a
        part of it, so that a record made in parts takes the same quadrature rule in
        every part (default: the largest of these intervals).
        """
        t0 = np.asarray(t0, dtype=float)
        t1 = np.asarray(t1, dtype=float)
        if span is None:
            span = float(np.max(np.abs(t1 - t0))) if t0.size else 0.0
        x, w = _gauss_legendre(self.quadrature_nodes(span))
        dt = (t1 - t0)[..., None]
        tt = t0[..., None] + dt * x
        return np.einsum("...k,...kj->...j", w, self.rate(tt)) * dt


def gyro_samples(motion: Motion, h: float, n: int, kind: str, t0: float = 0.0,
                 first: int = 0, span: float | None = None) -> np.ndarray:
    """Gyro outputs of an ideal sensor: ``n`` samples at interval ``h`` (s), shape (n, 3).

    ``kind="increment"``: row k is the increment over [t0 + k h, t0 + (k+1) h] (rad).
    ``kind="rate"``: row k is the rate at t0 + k h (rad/s).
    ``first``: the rows are k = first … first + n − 1 of a longer record, and ``span``
    (s) that record's :func:`increment_span`: together they give its rows bit for bit.
    """
    k = np.arange(first, first + n, dtype=float)
    if kind == "increment":
        return motion.increments(t0 + k * h, t0 + (k + 1.0) * h, span)
    if kind == "rate":
        return motion.rate(t0 + k * h)
    raise ValueError(f"gyro kind must be 'rate' or 'increment', got {kind!r}")


def increment_span(h: float, n: int, t0: float = 0.0, chunk: int = 1 << 16) -> float:
    """The largest interval |t1 − t0| (s) of ``gyro_samples(motion, h, n, "increment", t0)``
    — what :meth:`Motion.increments` picks its quadrature rule by — found ``chunk`` rows
    at a time, so in bounded memory (the intervals differ from ``h`` by rounding)."""
    span = 0.0
    for a in range(0, n, chunk):
        k = np.arange(a, min(a + chunk, n), dtype=float)
        span = max(span, float(np.max(np.abs((t0 + (k + 1.0) * h) - (t0 + k * h)))))
    return span

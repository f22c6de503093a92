"""Rows of the thesis coning record (:class:`sinscli.motion.ThesisConing`) by fewer numpy
passes than the general path, bit for bit the same values.

The general path forms (n, 3, 3) DCMs by two stacked matrix products (a BLAS call per
sample), stacks them into (n, 4, 4) Shepperd matrices and (n, nodes, 3) rates: most of its
time. Here each value is computed by the same floating-point operations on columns:

- C = R_z(0) R_x(θ) R_y(γ): every entry of the product has at most one non-zero term
  (ψ = 0 makes cos ψ = 1 and sin ψ = 0 exactly), so it is that single rounded product
  whatever order or fused multiply–add the matrix product uses: cos γ, sin γ, sin θ sin γ,
  cos θ, −sin θ cos γ, −cos θ sin γ, sin θ, cos θ cos γ, and a zero at (0, 1) whose sign
  reaches no output while the others are non-zero;
- f = Cᵀ [0, 0, g] is the einsum's sum with two zero terms, so C[2, :] g;
- the quaternion is Shepperd's row with the largest diagonal, normalised, q₀ ≥ 0, with the
  trace and the norm summed in the order numpy's reductions use (first to last);
- the quadrature of the increments is the einsum's sum over the nodes, first to last,
  and the closed-form y increment and the truth's roll share sin ω t at each stamp.

Rows where a sine or cosine is exactly zero (signs of zeros then reach the quaternion)
are made by the general path. :func:`sinscli.motion.record_stream.record_parts` checks
these rows against the general path's on the first part of every record and falls back
to it if one bit differs, so a numpy whose reductions sum in another order cannot change
a file.
"""

from __future__ import annotations

import numpy as np

from sinscli.motion.base import _gauss_legendre
from sinscli.motion.models import ThesisConing


def applies(motion) -> bool:
    """Whether :func:`coning_rows` makes this motion's rows (the thesis coning itself, not
    a subclass that may change its formulas)."""
    return type(motion) is ThesisConing


def _gyro_increments(motion: ThesisConing, k: np.ndarray, h: float, span: float,
                     s: np.ndarray) -> list[np.ndarray]:
    """x, y, z increments over [k h, (k+1) h] (rad); ``s`` = sin ω t at t = k h … (k+m) h."""
    th, ph, om, ep = motion.theta_m, motion.phi_m, motion.omega, motion.epsilon
    t0 = 0.0 + k * h
    dt = (0.0 + (k + 1.0) * h) - t0
    x, w = _gauss_legendre(motion.quadrature_nodes(span))
    ax = az = 0.0
    for j in range(len(x)):
        tt = t0 + dt * x[j]
        dtheta = th * om * np.cos(om * tt + ep)
        gamma = ph * np.sin(om * tt)
        ax = ax + w[j] * (dtheta * np.cos(gamma))
        az = az + w[j] * (dtheta * np.sin(gamma))
    return [(ax + 0.0) * dt, ph * (s[1:] - s[:-1]), (az + 0.0) * dt]


def _gyro_rates(motion: ThesisConing, t: np.ndarray, s: np.ndarray) -> list[np.ndarray]:
    """x, y, z rates (rad/s) at ``t``; ``s`` = sin ω t."""
    th, ph, om, ep = motion.theta_m, motion.phi_m, motion.omega, motion.epsilon
    dtheta = th * om * np.cos(om * t + ep)
    gamma = ph * s
    return [dtheta * np.cos(gamma), ph * om * np.cos(om * t), dtheta * np.sin(gamma)]


def _truth(motion: ThesisConing, t: np.ndarray, s: np.ndarray, g: float):
    """(f columns, q columns, rows to redo): specific force (m/s²) and truth quaternion at
    ``t`` with ``s`` = sin ω t, and where a zero factor needs the general path."""
    theta = motion.theta_m * np.sin(motion.omega * t + motion.epsilon)
    gamma = motion.phi_m * s
    cx, sx, cy, sy = np.cos(theta), np.sin(theta), np.cos(gamma), np.sin(gamma)
    c00, c02, c11, c21 = cy, sy, cx, sx
    c10, c12, c20, c22 = sx * sy, -(sx * cy), -(cx * sy), cx * cy
    # the four products are non-zero exactly where every factor is (and none underflows)
    redo = (c10 == 0) | (c12 == 0) | (c20 == 0) | (c22 == 0)
    f = [c20 * g, c21 * g, c22 * g]
    tr = (c00 + c11) + c22
    k01, k02, k13, k23 = c21 - c12, c02 - c20, c02 + c20, c12 + c21
    rows = ([1.0 + tr, k01, k02, c10], [k01, 1.0 + 2 * c00 - tr, c10, k13],
            [k02, c10, 1.0 + 2 * c11 - tr, k23], [c10, k13, k23, 1.0 + 2 * c22 - tr])
    # np.argmax's choice (the first of equal diagonals wins); row 0 nearly everywhere
    # at the small angles of coning, so the other rows are put in by mask
    r = [v.copy() for v in rows[0]]
    top = rows[0][0]
    for i in (1, 2, 3):
        more = rows[i][i] > top
        if more.any():
            top = np.where(more, rows[i][i], top)
            for j in range(4):
                r[j][more] = rows[i][j][more]
    norm = np.sqrt(((r[0] * r[0] + r[1] * r[1]) + r[2] * r[2]) + r[3] * r[3])
    q = [v / norm for v in r]
    flip = q[0] < 0.0
    if flip.any():
        q = [np.where(flip, -v, v) for v in q]
    return f, q, redo


def coning_rows(motion: ThesisConing, h: float, a: int, m: int, kind: str,
                span: float | None, g: float, general) -> list[np.ndarray]:
    """Rows a … a + m − 1 of the record's columns (t, gyro x–z, accel x–z, truth q0–q3).

    Parameters
    ----------
    motion : the thesis coning. h : sample interval (s). kind : "increment" or "rate".
    span : the record's :func:`~sinscli.motion.base.increment_span` (increments).
    g : normal gravity (m/s²).
    general : ``general(t)`` -> (f (n, 3), q (n, 4)) by the general path, for the rows
        with a zero factor.

    Returns
    -------
    list of 11 (m,) float64 arrays.
    """
    inc = kind == "increment"
    k = np.arange(a, a + m + (1 if inc else 0), dtype=float)
    # t = (k + 1) h is the increment's end, 0 + (k + 1) h, and the next one's start
    s = np.sin(motion.omega * (0.0 + k * h))
    if inc:
        t = h * (np.arange(a, a + m) + 1.0)
        gyro = _gyro_increments(motion, k[:-1], h, span, s)
        s = s[1:]
    else:
        t = h * (np.arange(a, a + m) + 0.0)
        gyro = _gyro_rates(motion, t, s)
    f, q, redo = _truth(motion, t, s, g)
    if redo.any():
        f2, q2 = general(t[redo])
        for i in range(3):
            f[i][redo] = f2[:, i]
        for i in range(4):
            q[i][redo] = q2[:, i]
    return [t, *gyro, *f, *q]

"""Rows of the thesis coning record (:class:`sinscli.motion.ThesisConing`) in one
compiled loop, bit for bit the values of the general path.

The general path forms (n, 3, 3) DCMs by two stacked matrix products (a BLAS call per
sample), stacks them into (n, 4, 4) Shepperd matrices and (n, nodes, 3) rates: most of its
time. Here each value is computed sample by sample by the same floating-point operations:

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

numba compiles it without fast-math (no fused multiply–add, no reassociation); its sin
and cos are the C library's, as numpy's are here. Rows where a product is exactly zero
(signs of zeros then reach the quaternion) are made by the general path.
:func:`sinscli.motion.record_stream.record_parts` checks the rows against the general
path's on the first part of every record and falls back to it if one bit differs, so a
numpy whose reductions sum in another order, or whose sine is not the C library's,
cannot change a file.
"""

from __future__ import annotations

import math

import numpy as np

from sinscli.compiled import kernel
from sinscli.motion.base import _gauss_legendre
from sinscli.motion.models import ThesisConing
from sinscli.numba_cache import cache_setting

# no fastmath at all: every operation rounds as numpy's ufunc does
_JIT = dict(cache=cache_setting(__file__), nogil=True, error_model="numpy")


def applies(motion) -> bool:
    """Whether :func:`coning_rows` makes this motion's rows (the thesis coning itself, not
    a subclass that may change its formulas)."""
    return type(motion) is ThesisConing


@kernel(("i8", "i8", "f8", "b1", "f8", "f8", "f8", "f8", "f8[::1]", "f8[::1]", "f8", "f8[:,::1]",
         "b1[::1]"), **_JIT)
def _rows(a, m, h, increment, th, ph, om, ep, x, w, g, out, redo):  # pragma: no cover
    """Fill out[0..10, i] and redo[i] for rows a + i; the operations, in their order, of
    simulate_record (ThesisConing.increments / rate / dcm, the einsums, quat_from_dcm)."""
    thom, phom = th * om, ph * om
    if increment:
        s0 = math.sin(om * (0.0 + float(a) * h))
    for i in range(m):
        k = float(a + i)
        if increment:
            t0 = 0.0 + k * h
            t1 = 0.0 + (k + 1.0) * h
            dt = t1 - t0
            ax = 0.0
            az = 0.0
            for j in range(x.shape[0]):
                tt = t0 + dt * x[j]
                dtheta = thom * math.cos(om * tt + ep)
                gam = ph * math.sin(om * tt)
                ax = ax + w[j] * (dtheta * math.cos(gam))
                az = az + w[j] * (dtheta * math.sin(gam))
            s1 = math.sin(om * t1)        # the increment's end is the stamp t = (k + 1) h
            out[1, i] = (ax + 0.0) * dt
            out[2, i] = ph * (s1 - s0)
            out[3, i] = (az + 0.0) * dt
            t = h * (k + 1.0)
            s = s1
            s0 = s1
        else:
            t = h * (k + 0.0)
            s = math.sin(om * t)
            dtheta = thom * math.cos(om * t + ep)
            gam = ph * s
            out[1, i] = dtheta * math.cos(gam)
            out[2, i] = phom * math.cos(om * t)
            out[3, i] = dtheta * math.sin(gam)
        out[0, i] = t
        theta = th * math.sin(om * t + ep)
        gamma = ph * s
        cx, sx, cy, sy = math.cos(theta), math.sin(theta), math.cos(gamma), math.sin(gamma)
        c10, c12, c20, c22 = sx * sy, -(sx * cy), -(cx * sy), cx * cy
        # the four products are non-zero exactly where every factor is (none underflows)
        redo[i] = c10 == 0.0 or c12 == 0.0 or c20 == 0.0 or c22 == 0.0
        out[4, i], out[5, i], out[6, i] = c20 * g, sx * g, c22 * g
        tr = (cy + cx) + c22
        k01, k02, k13, k23 = sx - c12, sy - c20, sy + c20, c12 + sx
        d0, d1 = 1.0 + tr, (1.0 + 2.0 * cy) - tr
        d2, d3 = (1.0 + 2.0 * cx) - tr, (1.0 + 2.0 * c22) - tr
        r0, r1, r2, r3 = d0, k01, k02, c10                   # np.argmax: the first max
        top = d0
        if d1 > top:
            r0, r1, r2, r3, top = k01, d1, c10, k13, d1
        if d2 > top:
            r0, r1, r2, r3, top = k02, c10, d2, k23, d2
        if d3 > top:
            r0, r1, r2, r3, top = c10, k13, k23, d3, d3
        norm = math.sqrt(((r0 * r0 + r1 * r1) + r2 * r2) + r3 * r3)
        q0, q1, q2, q3 = r0 / norm, r1 / norm, r2 / norm, r3 / norm
        if q0 < 0.0:
            q0, q1, q2, q3 = -q0, -q1, -q2, -q3
        out[7, i], out[8, i], out[9, i], out[10, i] = q0, q1, q2, q3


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
    x, w = _gauss_legendre(motion.quadrature_nodes(span)) if inc else (np.zeros(0),) * 2
    out = np.empty((11, m))
    redo = np.empty(m, dtype=np.bool_)
    _rows(int(a), int(m), float(h), inc, float(motion.theta_m), float(motion.phi_m),
          float(motion.omega), float(motion.epsilon), np.ascontiguousarray(x, dtype=float),
          np.ascontiguousarray(w, dtype=float), float(g), out, redo)
    if redo.any():
        f, q = general(out[0][redo])
        out[4:7, redo] = f.T
        out[7:11, redo] = q.T
    return list(out)

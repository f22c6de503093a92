"""The compiled pass of :mod:`sinscli.stream.fused` (the method and its numerics are
described there; built ahead of time: :mod:`sinscli.compiled`)."""

from __future__ import annotations

import math

import numpy as np

from sinscli.compiled import kernel
from sinscli.integrators.attitude_table import DCM, ERR_ANGLE, ERRORS, REF_ERR_ANGLE, REF_ERRORS
from sinscli.numba_cache import cache_setting

# cache as kernels.py does; fastmath only "contract" (FMA: rounding-level), not "nnan"/"ninf"
# (NaN rows must stay NaN), "nsz" (atan2(±0, x < 0) = ±π) nor "arcp"/"afn" (numpy's rounding);
# IEEE division (x/0 = ±inf, 0/0 = NaN, no check)
_JIT = dict(cache=cache_setting(__file__), nogil=True, fastmath={"contract"}, error_model="numpy")

#: every column :func:`attitude_outputs` can fill, in the kernel's slot order
COLUMNS = ("q0", "q1", "q2", "q3", "yaw", "pitch", "roll", *DCM, *ERRORS, ERR_ANGLE,
           *REF_ERRORS, REF_ERR_ANGLE)
_Q, _YAW, _PITCH, _ROLL, _C, _ERR, _EANG, _REF, _RANG = 0, 4, 5, 6, 7, 16, 19, 20, 23

_NS_BOUND2 = 0.01      # ‖XᵀX − I‖_F² at or below which Björck–Bowie runs (‖·‖_F ≤ 0.1)
_DONE2 = 1e-16         # ‖E‖_F ≤ 1e-8: the step taken from there leaves δ ≤ 4e-17
_SINGULAR2 = 1e-28     # (det / (‖X‖_F/√3)³)² at or below which X counts as singular
_MAX_IT = 60           # scaled Newton needs ≤ ~10 steps up to cond 1e14, Björck–Bowie ≤ 6
_GIMBAL_LOCK_COS = 8 * np.finfo(float).eps   # euler.py's: roll 0 at or below
_FREE_COS = 1e-6       # record.py's: yaw from the raw elements above this cos(pitch)


@kernel(**_JIT)
def _bb_row(x0, x1, x2, h00, h01, h02, h11, h12, h22):
    """One row of X − X H, H symmetric (a Björck–Bowie step with H = E/2)."""
    return (x0 - (x0 * h00 + x1 * h01 + x2 * h02), x1 - (x0 * h01 + x1 * h11 + x2 * h12),
            x2 - (x0 * h02 + x1 * h12 + x2 * h22))


@kernel(("f8",) * 9, **_JIT)      # Python calls it too: the tests
def _polar(a00, a01, a02, a10, a11, a12, a20, a21, a22):
    """Orthogonal polar factor of the 3×3 ``a`` (row-major 9-tuple); NaN when undefined."""
    det = a00 * (a11 * a22 - a12 * a21) - a01 * (a10 * a22 - a12 * a20) \
        + a02 * (a10 * a21 - a11 * a20)
    s = (a00 * a00 + a01 * a01 + a02 * a02 + a10 * a10 + a11 * a11 + a12 * a12
         + a20 * a20 + a21 * a21 + a22 * a22) / 3.0
    ok = det > 0.0 and det * det > _SINGULAR2 * s * s * s and s < 1e300
    for _ in range(_MAX_IT if ok else 0):       # singular, reflection, non-finite: NaN
        e00 = a00 * a00 + a10 * a10 + a20 * a20 - 1.0
        e11 = a01 * a01 + a11 * a11 + a21 * a21 - 1.0
        e22 = a02 * a02 + a12 * a12 + a22 * a22 - 1.0
        e01 = a00 * a01 + a10 * a11 + a20 * a21
        e02 = a00 * a02 + a10 * a12 + a20 * a22
        e12 = a01 * a02 + a11 * a12 + a21 * a22
        n2 = e00 * e00 + e11 * e11 + e22 * e22 + 2.0 * (e01 * e01 + e02 * e02 + e12 * e12)
        if n2 <= _NS_BOUND2:         # Björck–Bowie: X ← X − X E/2
            h00, h01, h02, h11, h12, h22 = (0.5 * e00, 0.5 * e01, 0.5 * e02, 0.5 * e11,
                                            0.5 * e12, 0.5 * e22)
            a00, a01, a02 = _bb_row(a00, a01, a02, h00, h01, h02, h11, h12, h22)
            a10, a11, a12 = _bb_row(a10, a11, a12, h00, h01, h02, h11, h12, h22)
            a20, a21, a22 = _bb_row(a20, a21, a22, h00, h01, h02, h11, h12, h22)
            if n2 <= _DONE2:
                return a00, a01, a02, a10, a11, a12, a20, a21, a22
        else:                        # scaled Newton: X ← (ζ X + cof(X) / (ζ det X)) / 2
            c00, c01, c02 = a11 * a22 - a12 * a21, a12 * a20 - a10 * a22, a10 * a21 - a11 * a20
            c10, c11, c12 = a02 * a21 - a01 * a22, a00 * a22 - a02 * a20, a01 * a20 - a00 * a21
            c20, c21, c22 = a01 * a12 - a02 * a11, a02 * a10 - a00 * a12, a00 * a11 - a01 * a10
            det = a00 * c00 + a01 * c01 + a02 * c02
            fx = (a00 * a00 + a01 * a01 + a02 * a02 + a10 * a10 + a11 * a11 + a12 * a12
                  + a20 * a20 + a21 * a21 + a22 * a22)
            fc = (c00 * c00 + c01 * c01 + c02 * c02 + c10 * c10 + c11 * c11 + c12 * c12
                  + c20 * c20 + c21 * c21 + c22 * c22)
            zeta = math.sqrt(math.sqrt(fc / fx) / det)      # (‖X⁻¹‖_F / ‖X‖_F)^½
            u, v = 0.5 * zeta, 0.5 / (zeta * det)
            a00, a01, a02 = u * a00 + v * c00, u * a01 + v * c01, u * a02 + v * c02
            a10, a11, a12 = u * a10 + v * c10, u * a11 + v * c11, u * a12 + v * c12
            a20, a21, a22 = u * a20 + v * c20, u * a21 + v * c21, u * a22 + v * c22
    nan = np.nan
    return nan, nan, nan, nan, nan, nan, nan, nan, nan


@kernel(**_JIT)
def _shepperd(m):
    """Unit quaternion (q0 ≥ 0) of the 3×3 9-tuple ``m``, as attitude.quat_from_dcm."""
    m00, m01, m02, m10, m11, m12, m20, m21, m22 = m
    tr = m00 + m11 + m22
    d0, d1, d2, d3 = 1.0 + tr, 1.0 + 2 * m00 - tr, 1.0 + 2 * m11 - tr, 1.0 + 2 * m22 - tr
    k01, k02, k03, k12, k13, k23 = m21 - m12, m02 - m20, m10 - m01, m01 + m10, m02 + m20, m12 + m21
    # numpy's argmax (first of equals): the best-conditioned row of K = 4 q qᵀ
    if d0 >= d1 and d0 >= d2 and d0 >= d3:
        r0, r1, r2, r3 = d0, k01, k02, k03
    elif d1 >= d2 and d1 >= d3:
        r0, r1, r2, r3 = k01, d1, k12, k13
    elif d2 >= d3:
        r0, r1, r2, r3 = k02, k12, d2, k23
    else:
        r0, r1, r2, r3 = k03, k13, k23, d3
    f = 1.0 / math.sqrt(r0 * r0 + r1 * r1 + r2 * r2 + r3 * r3)
    f = -f if r0 < 0.0 else f
    return r0 * f, r1 * f, r2 * f, r3 * f


@kernel(**_JIT)
def _unit(a0, a1, a2, a3):
    """The quaternion a scaled to unit norm (NaN if zero)."""
    s = math.sqrt(a0 * a0 + a1 * a1 + a2 * a2 + a3 * a3)
    f = 1.0 / s if s > 0.0 else np.nan
    return a0 * f, a1 * f, a2 * f, a3 * f


@kernel(**_JIT)
def _qmul(p, q):
    """Hamilton product p ⊗ q."""
    (p0, p1, p2, p3), (q0, q1, q2, q3) = p, q
    return (p0 * q0 - (p1 * q1 + p2 * q2 + p3 * q3), p0 * q1 + q0 * p1 + (p2 * q3 - p3 * q2),
            p0 * q2 + q0 * p2 + (p3 * q1 - p1 * q3), p0 * q3 + q0 * p3 + (p1 * q2 - p2 * q1))


@kernel(**_JIT)
def _dcm(q):
    """DCM (9-tuple) of the unit quaternion q, as attitude.dcm_from_quat."""
    q0, q1, q2, q3 = q
    return (q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2),
            2 * (q1 * q2 + q0 * q3), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3, 2 * (q2 * q3 - q0 * q1),
            2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3)


@kernel(**_JIT)
def _mul(a, b):
    """a @ b of two 3×3 9-tuples."""
    return (a[0] * b[0] + a[1] * b[3] + a[2] * b[6], a[0] * b[1] + a[1] * b[4] + a[2] * b[7],
            a[0] * b[2] + a[1] * b[5] + a[2] * b[8], a[3] * b[0] + a[4] * b[3] + a[5] * b[6],
            a[3] * b[1] + a[4] * b[4] + a[5] * b[7], a[3] * b[2] + a[4] * b[5] + a[5] * b[8],
            a[6] * b[0] + a[7] * b[3] + a[8] * b[6], a[6] * b[1] + a[7] * b[4] + a[8] * b[7],
            a[6] * b[2] + a[7] * b[5] + a[8] * b[8])


@kernel(**_JIT)
def _pitch_roll(g, e):
    """euler.py's pitch atan2(e g02, hypot(g00, −e g01)), roll atan2(−e g01, g00) as pairs."""
    ps, rc, rs = e * g[2], g[0], -e * g[1]
    cp = math.sqrt(rc * rc + rs * rs)
    return ps, cp, rs, rc, math.sqrt(ps * ps + cp * cp), cp <= _GIMBAL_LOCK_COS


@kernel(**_JIT)
def _yaw_pair(g, e, ps, cp, rs, rc, hp, lock):
    """Yaw's pair from euler.py's residual g R_k(−roll) R_j(−pitch) = R_i(yaw) (rows j, k),
    relabelled; the sines and cosines of pitch and roll as normalised pairs (no trig)."""
    f, h = 1.0 / cp, 1.0 / hp
    cr, sr = (1.0, 0.0) if lock else (rc * f, rs * f)
    c, s = cp * h, ps * h
    w1a, w0a = g[4] * cr + e * g[3] * sr, g[3] * cr - e * g[4] * sr    # row j after R_k
    w1b, w0b = g[7] * cr + e * g[6] * sr, g[6] * cr - e * g[7] * sr    # row k after R_k
    return e * (w1b - (g[5] * c - e * w0a * s)), w1a + (g[8] * c - e * w0b * s)


# atan on [0, 1]: t is carried to u = tan(atan t − mπ/12), |u| ≤ tan(π/24) (m the nearest
# multiple of π/12), and atan u = Σ (−1)ⁿ u²ⁿ⁺¹/(2n + 1) to n = 8 (next term < 7.5e-18 u)
_RED_T = tuple(math.tan((2 * m + 1) * math.pi / 24) for m in range(3))
_RED_C = tuple(math.tan(m * math.pi / 12) for m in range(4))
_RED_A = tuple(m * math.pi / 12 for m in range(4))
_ATAN_P = tuple((-1.0) ** (m + 1) / (2 * m + 3) for m in range(8))   # atan u = u + u z P(z)


@kernel(**_JIT)
def _atan2(y, x):
    """atan2(y, x) in (−π, π], within 2 ulp of libm's: one division, no branch on the data
    (libm's mispredicted branches cost ~20 ns a call on scattered attitudes)."""
    ay, ax = abs(y), abs(x)
    lo, hi = min(ay, ax), max(ay, ax)
    lo = lo if y == y and x == x else np.nan
    m = (lo > _RED_T[0] * hi) + (lo > _RED_T[1] * hi) + (lo > _RED_T[2] * hi)
    c = _RED_C[0] if m == 0 else (_RED_C[1] if m == 1 else (_RED_C[2] if m == 2 else _RED_C[3]))
    a0 = _RED_A[0] if m == 0 else (_RED_A[1] if m == 1 else (_RED_A[2] if m == 2 else _RED_A[3]))
    u = (lo - c * hi) / (hi + c * lo + (hi == 0.0))  # tan(atan(lo/hi) − mπ/12); 0/0 → 0
    z = u * u                            # Σ_m _ATAN_P[m] zᵐ by Estrin's scheme (latency)
    z2, pc = z * z, _ATAN_P
    p = ((pc[0] + pc[1] * z) + (pc[2] + pc[3] * z) * z2
         + ((pc[4] + pc[5] * z) + (pc[6] + pc[7] * z) * z2) * (z2 * z2))
    a = a0 + (u + u * z * p)
    a = 0.5 * math.pi - a if ay > ax else a
    a = math.pi - a if math.copysign(1.0, x) < 0.0 else a
    return a if math.copysign(1.0, y) > 0.0 or a == math.pi else -a


@kernel(**_JIT)
def _atan2_small(y, x):
    """_atan2, by atan's series to t⁷ (rest < 1.2e-17 t) for |y| ≤ 0.01 x (small errors)."""
    if x > 0.0 and abs(y) <= 0.01 * x:
        t = y / x
        t2 = t * t
        return t + t * t2 * (-1.0 / 3.0 + t2 * (0.2 - t2 * (1.0 / 7.0)))
    return _atan2(y, x)


@kernel(**_JIT)
def _errors(a, e, mount, has_mount, pairs, qc, w_euler, w_angle):
    """(err_yaw, err_pitch, err_roll, err_angle) of the computed attitude (angle pairs,
    quaternion qc) against the unit quaternion a (turned by the mount when has_mount)."""
    ey = ep = er = ea = np.nan
    if a[0] != a[0]:                     # no truth / no fix (or a zero row)
        return ey, ep, er, ea
    g = _dcm(a) if w_euler or has_mount else mount
    g = _mul(g, mount) if has_mount else g
    if w_euler:
        ps, cp, rs, rc, hp, lock = _pitch_roll(g, e)
        yy, yx = _yaw_pair(g, e, ps, cp, rs, rc, hp, lock)
        rs, rc = (0.0, 1.0) if lock else (rs, rc)
        (ya, xa), (pa, qa), (ra, sa) = pairs            # wrap(a − b) from the pairs
        ey = _atan2_small(ya * yx - xa * yy, xa * yx + ya * yy)
        ep = _atan2_small(pa * cp - qa * ps, qa * cp + pa * ps)
        er = _atan2_small(ra * rc - sa * rs, sa * rc + ra * rs)
    if w_angle:
        if has_mount:                    # Shepperd of the true DCM dcm(q) M, as numpy
            a = _shepperd(g)
        s0, v1, v2, v3 = _qmul((qc[0], -qc[1], -qc[2], -qc[3]), a)     # q* ⊗ q_true
        ea = 2.0 * _atan2_small(math.sqrt(v1 * v1 + v2 * v2 + v3 * v3), abs(s0))
    return ey, ep, er, ea


@kernel(**_JIT)
def _put(out, sl, base, values, n):
    """out[sl[base + d], n] = values[d] for the wanted ones (sl ≥ 0)."""
    for d in range(len(values)):
        if sl[base + d] >= 0:
            out[sl[base + d], n] = values[d]


@kernel(("f8[:,::1]", "UniTuple(i8,9)", "UniTuple(i8,3)", "f8", "f8[:,::1]", "b1",
         "UniTuple(f8,9)", "UniTuple(f8,4)", "b1", "f8[:,::1]", "b1", "f8[:,::1]", "b1",
         "i8[::1]", "f8[:,::1]"), **_JIT)
def _kernel(c9, p, qi, e, quat, has_quat, mount, qm, has_mount, tq, has_t, rq, has_r,
            sl, out):
    """Fill out[sl[col], n] for every wanted column (sl[col] ≥ 0) and update n.

    In relabelled axes, the sequence (i, j, k) = σ as (0, 1, 2): g_ab = C[σa, σb] (c9[n,
    p[3a + b]]), so the Euler formulas use fixed elements with the parity e a factor, and
    quaternions as conjugated by the permutation (det e): (q0, e q[qi[0]], e q[qi[1]],
    e q[qi[2]]), qi = 1 + σ. The polar factor and Shepperd's rows commute with this; ``sl``
    maps relabelled columns to rows of ``out``."""
    w_dcm, w_q = np.any(sl[_C:_C + 9] >= 0), np.any(sl[_Q:_Q + 4] >= 0)
    te, re = has_t and np.any(sl[_ERR:_ERR + 3] >= 0), has_r and np.any(sl[_REF:_REF + 3] >= 0)
    ta, ra = has_t and sl[_EANG] >= 0, has_r and sl[_RANG] >= 0
    w_qc, w_angles = w_q or ta or ra, np.any(sl[_YAW:_ROLL + 1] >= 0) or te or re
    w_ortho = w_angles or (w_qc and not has_quat)
    pairs, qc = ((0.0, 1.0), (0.0, 1.0), (0.0, 1.0)), (1.0, 0.0, 0.0, 0.0)
    x = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)
    for n in range(c9.shape[0]):
        b = (c9[n, p[0]], c9[n, p[1]], c9[n, p[2]], c9[n, p[3]], c9[n, p[4]], c9[n, p[5]],
             c9[n, p[6]], c9[n, p[7]], c9[n, p[8]])
        if has_mount:                    # the body's raw DCM C M
            b = _mul(b, mount)
        if w_dcm:
            _put(out, sl, _C, b, n)
        if w_ortho:
            x = _polar(b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7], b[8])
        if w_angles:
            ps, cp, rs, rc, hp, lock = _pitch_roll(x, e)
            if cp > _FREE_COS * hp:      # cos(pitch) > 1e-6: the raw yaw, + 0.0: no −0
                yy, yx = -e * b[5] + 0.0, b[8]
            else:                        # near gimbal lock: the orthonormal DCM's yaw
                yy, yx = _yaw_pair(x, e, ps, cp, rs, rc, hp, lock)
            pairs = ((yy, yx), (ps, cp), (0.0, 1.0) if lock else (rs, rc))
            if sl[_YAW] >= 0:                    # the raw yaw is −π only for y = −0
                out[sl[_YAW], n] = _atan2(yy, yx)
            if sl[_PITCH] >= 0:
                out[sl[_PITCH], n] = _atan2(ps, cp)
            if sl[_ROLL] >= 0:
                out[sl[_ROLL], n] = 0.0 if lock else _atan2(rs, rc)
        if w_qc:
            if has_quat:                 # the method's own, normalised, sign kept
                qc = _unit(quat[n, 0], e * quat[n, qi[0]], e * quat[n, qi[1]],
                           e * quat[n, qi[2]])
                qc = _qmul(qc, qm) if has_mount else qc
            else:
                qc = _shepperd(x)
            _put(out, sl, _Q, (qc[0], e * qc[1], e * qc[2], e * qc[3]), n)
        if te or ta:
            a = _unit(tq[n, 0], e * tq[n, qi[0]], e * tq[n, qi[1]], e * tq[n, qi[2]])
            _put(out, sl, _ERR, _errors(a, e, mount, has_mount, pairs, qc, te, ta), n)
        if re or ra:
            a = _unit(rq[n, 0], e * rq[n, qi[0]], e * rq[n, qi[1]], e * rq[n, qi[2]])
            _put(out, sl, _REF, _errors(a, e, mount, False, pairs, qc, re, ra), n)

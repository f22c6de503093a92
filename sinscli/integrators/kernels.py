"""Compiled per-update kernels (numba). Each maps one update's gyro data to the update's
transition: a 3×3 matrix A (Poisson: C_{k+1} = C_k A_k), a quaternion a
(q_{k+1} = q_k ⊗ a_k) or a rotation vector φ (q_{k+1} = q_k ⊗ q(φ_k)).

The Poisson and quaternion equations are linear in the attitude, so every method's
update is a transition that depends on the gyro data only; the chain of products is
:func:`chain_dcm` / :func:`chain_quat`, where a rotating reference frame enters exactly
as a constant left factor.
"""

from __future__ import annotations

import numpy as np

from sinscli.integrators.picard_kernel import _is_identity, poisson_picard_into
from sinscli.compiled import kernel
from sinscli.numba_cache import cache_setting

# cache=True where numba can write its cache (a read-only install or home folder falls back
# to a private temporary folder, or to no cache): see sinscli/numba_cache.py
_JIT = dict(cache=cache_setting(__file__), nogil=True, fastmath={"contract", "arcp", "nsz"})


@kernel(**_JIT)
def _poly_coeffs(v, L, c):
    """c[m] = Σ_i L[m, i] v[i] (rate polynomial per unit of normalised time)."""
    p, s = L.shape
    for m in range(p):
        for q in range(3):
            acc = 0.0
            for i in range(s):
                acc += L[m, i] * v[i, q]
            c[m, q] = acc


def poisson_picard(v, L, n):
    """Transitions A (M, 3, 3) of the Poisson Picard method, C_{k+1} = C_k A_k.

    v: (M, s, 3) rad, the updates' gyro data; L: (p, s), the rate-polynomial fit;
    n: approximations. The compiled kernel is :mod:`sinscli.integrators.picard_kernel`;
    the result is allocated here by numpy (large arrays get transparent huge pages,
    which numba's allocator does not ask for), so this and :func:`poisson_picard_chain`
    are plain Python functions: compiled code calls ``picard_kernel.poisson_picard_blocks``
    (same results), and a caller with a buffer to reuse ``poisson_picard_into``.
    """
    v = _c(v)                           # the kernel reads the data flat
    out = np.empty((v.shape[0], 3, 3))
    poisson_picard_into(v, _c(L), int(n), _EYE, _EYE, False, out)
    return out


def poisson_picard_chain(v, L, n, c0, left):
    """Attitudes (M + 1, 3, 3) of the Poisson Picard method, C_0 = c0,
    C_{k+1} = left (C_k A_k), the chain fused into the compiled pass (see
    :func:`poisson_picard`). Bit for bit the same however the record is cut into calls,
    when each call's c0 is the previous call's last attitude."""
    v = _c(v)
    out = np.empty((v.shape[0] + 1, 3, 3))
    poisson_picard_into(v, _c(L), int(n), _c(c0), _c(left), True, out)
    return out


_EYE = np.eye(3)


def _c(a):
    # the built kernel takes C-contiguous float64 only (sinscli.compiled.guard)
    return np.ascontiguousarray(a, dtype=np.float64)


@kernel(**_JIT)
def _qmul_pure(a, c, out):
    """out = a ⊗ [0, c] for a quaternion a (scalar first) and a vector c."""
    out[0] = -(a[1] * c[0] + a[2] * c[1] + a[3] * c[2])
    out[1] = a[0] * c[0] + a[2] * c[2] - a[3] * c[1]
    out[2] = a[0] * c[1] + a[3] * c[0] - a[1] * c[2]
    out[3] = a[0] * c[2] + a[1] * c[1] - a[2] * c[0]


@kernel(("f8[:,:,::1]", "f8[:,::1]", "i8"), **_JIT)
def quat_picard(v, L, n):
    """Picard's approximations for dq/dx = ½ q ⊗ ω̃(x): a = Σ_{j≤n} Q_j(1),
    Q_j(x) = ∫₀ˣ Q_{j−1} ⊗ ½ω̃. v: (M, s, 3) rad; returns (M, 4)."""
    M = v.shape[0]
    p = L.shape[0]
    maxdeg = n * p + 1
    out = np.empty((M, 4))
    c = np.empty((p, 3))
    prev = np.zeros((maxdeg, 4))
    new = np.zeros((maxdeg, 4))
    tmp = np.empty(4)
    for k in range(M):
        _poly_coeffs(v[k], L, c)
        c *= 0.5
        prev[:] = 0.0
        prev[0, 0] = 1.0
        a = out[k]
        a[:] = 0.0
        a[0] = 1.0
        deg = 0
        for j in range(1, n + 1):
            new[: deg + p + 1] = 0.0
            for d in range(deg + 1):
                for m in range(p):
                    _qmul_pure(prev[d], c[m], tmp)
                    f = 1.0 / (d + m + 1)
                    for q in range(4):
                        new[d + m + 1, q] += f * tmp[q]
            deg = deg + p
            for d in range(deg + 1):
                for q in range(4):
                    prev[d, q] = new[d, q]
                    a[q] += new[d, q]
    return out


@kernel(**_JIT)
def _cross_poly(a, da, b, db, out, f):
    """out += f · (a × b) for vector polynomials a (degree da), b (degree db)."""
    for i in range(da + 1):
        for j in range(db + 1):
            out[i + j, 0] += f * (a[i, 1] * b[j, 2] - a[i, 2] * b[j, 1])
            out[i + j, 1] += f * (a[i, 2] * b[j, 0] - a[i, 0] * b[j, 2])
            out[i + j, 2] += f * (a[i, 0] * b[j, 1] - a[i, 1] * b[j, 0])


@kernel(**_JIT)
def _integrate_poly(src, deg, dst):
    """dst(x) = ∫₀ˣ src: dst[d+1] = src[d]/(d+1), dst[0] = 0."""
    dst[0, :] = 0.0
    for d in range(deg + 1):
        for q in range(3):
            dst[d + 1, q] = src[d, q] / (d + 1)


@kernel(("f8[:,:,::1]", "f8[:,::1]", "i8"), **_JIT)
def bortz_picard(v, L, n):
    """Picard's method for the Bortz equation, graded by amplitude order (n ≤ 4):

        dφ/dx = ω̃ + ½ φ×ω̃ + (1/12) φ×(φ×ω̃)   (Bortz coefficient to second order in φ)

    with φ = φ₁ + φ₂ + φ₃ + φ₄, φ_k homogeneous of degree k in ω̃:
    φ₁ = ∫ω̃, φ₂ = ½∫φ₁×ω̃, φ₃ = ½∫φ₂×ω̃ + (1/12)∫φ₁×(φ₁×ω̃),
    φ₄ = ½∫φ₃×ω̃ + (1/12)∫[φ₁×(φ₂×ω̃) + φ₂×(φ₁×ω̃)].
    v: (M, s, 3) rad; returns φ(1), (M, 3).
    """
    M = v.shape[0]
    p = L.shape[0]
    D = 4 * p + 2
    out = np.empty((M, 3))
    c = np.empty((p, 3))
    f1 = np.zeros((D, 3))
    f2 = np.zeros((D, 3))
    f3 = np.zeros((D, 3))
    f4 = np.zeros((D, 3))
    rhs = np.zeros((D, 3))
    t1 = np.zeros((D, 3))
    for k in range(M):
        _poly_coeffs(v[k], L, c)
        f1[:] = 0.0
        f2[:] = 0.0
        f3[:] = 0.0
        f4[:] = 0.0
        _integrate_poly(c, p - 1, f1)                         # degree p
        if n >= 2:
            rhs[:] = 0.0
            _cross_poly(f1, p, c, p - 1, rhs, 0.5)            # degree 2p-1
            _integrate_poly(rhs, 2 * p - 1, f2)               # degree 2p
        if n >= 3:
            rhs[:] = 0.0
            _cross_poly(f2, 2 * p, c, p - 1, rhs, 0.5)
            t1[:] = 0.0
            _cross_poly(f1, p, c, p - 1, t1, 1.0)             # φ₁×ω̃
            _cross_poly(f1, p, t1, 2 * p - 1, rhs, 1.0 / 12.0)
            _integrate_poly(rhs, 3 * p - 1, f3)
        if n >= 4:
            rhs[:] = 0.0
            _cross_poly(f3, 3 * p, c, p - 1, rhs, 0.5)
            t1[:] = 0.0
            _cross_poly(f2, 2 * p, c, p - 1, t1, 1.0)         # φ₂×ω̃
            _cross_poly(f1, p, t1, 3 * p - 1, rhs, 1.0 / 12.0)
            t1[:] = 0.0
            _cross_poly(f1, p, c, p - 1, t1, 1.0)             # φ₁×ω̃
            _cross_poly(f2, 2 * p, t1, 2 * p - 1, rhs, 1.0 / 12.0)
            _integrate_poly(rhs, 4 * p - 1, f4)
        for q in range(3):
            acc = 0.0
            for d in range(D):
                acc += f1[d, q] + f2[d, q] + f3[d, q] + f4[d, q]
            out[k, q] = acc
    return out


@kernel(("f8[:,:,::1]", "f8[:,::1]"), **_JIT)
def coning_rotvec(v, K):
    """φ = Σ_i v_i + Σ_{i<j} K[i, j] v_i × v_j (multi-sample coning algorithms)."""
    M, s = v.shape[0], v.shape[1]
    out = np.zeros((M, 3))
    for k in range(M):
        for i in range(s):
            for q in range(3):
                out[k, q] += v[k, i, q]
            for j in range(i + 1, s):
                f = K[i, j]
                if f != 0.0:
                    a = v[k, i]
                    b = v[k, j]
                    out[k, 0] += f * (a[1] * b[2] - a[2] * b[1])
                    out[k, 1] += f * (a[2] * b[0] - a[0] * b[2])
                    out[k, 2] += f * (a[0] * b[1] - a[1] * b[0])
    return out


@kernel(("f8[:,::1]", "f8[:,:,::1]", "f8[:,::1]"), **_JIT)
def chain_dcm(c0, A, B):
    """C_0 = c0, C_{k+1} = B C_k A_k (the product with B skipped when B = I).
    A: (M, 3, 3); returns (M + 1, 3, 3)."""
    M = A.shape[0]
    out = np.empty((M + 1, 3, 3))
    out[0] = c0
    tmp = np.empty((3, 3))
    left = not _is_identity(B)
    for k in range(M):
        C = out[k]
        Ak = A[k]
        nxt = out[k + 1]
        dst = tmp if left else nxt
        for r in range(3):
            for q in range(3):
                dst[r, q] = C[r, 0] * Ak[0, q] + C[r, 1] * Ak[1, q] + C[r, 2] * Ak[2, q]
        if left:
            for r in range(3):
                for q in range(3):
                    nxt[r, q] = B[r, 0] * tmp[0, q] + B[r, 1] * tmp[1, q] + B[r, 2] * tmp[2, q]
    return out


@kernel(**_JIT)
def _qmul(p, q, out):
    out[0] = p[0] * q[0] - p[1] * q[1] - p[2] * q[2] - p[3] * q[3]
    out[1] = p[0] * q[1] + p[1] * q[0] + p[2] * q[3] - p[3] * q[2]
    out[2] = p[0] * q[2] - p[1] * q[3] + p[2] * q[0] + p[3] * q[1]
    out[3] = p[0] * q[3] + p[1] * q[2] - p[2] * q[1] + p[3] * q[0]


@kernel(("f8[::1]", "f8[:,::1]", "f8[::1]"), **_JIT)
def chain_quat(q0, a, b):
    """q_0 = q0, q_{k+1} = b ⊗ q_k ⊗ a_k. a: (M, 4); returns (M + 1, 4)."""
    M = a.shape[0]
    out = np.empty((M + 1, 4))
    out[0] = q0
    tmp = np.empty(4)
    for k in range(M):
        _qmul(out[k], a[k], tmp)
        _qmul(b, tmp, out[k + 1])
    return out

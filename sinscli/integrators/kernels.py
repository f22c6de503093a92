"""Compiled per-update kernels (numba). Each maps one update's gyro data to the update's
transition: a 3×3 matrix A (Poisson: C_{k+1} = C_k A_k), a quaternion a
(q_{k+1} = q_k ⊗ a_k) or a rotation vector φ (q_{k+1} = q_k ⊗ q(φ_k)).

The Poisson and quaternion equations are linear in the attitude, so every method's
update is a transition that depends on the gyro data only; the chain of products is
:func:`chain_dcm` / :func:`chain_quat`, where a rotating reference frame enters exactly
as a constant left factor.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from sinscli.numba_cache import cache_setting

# cache=True where numba can write its cache (a read-only install or home folder falls back
# to a private temporary folder, or to no cache): see sinscli/numba_cache.py
_JIT = dict(cache=cache_setting(__file__), nogil=True, fastmath={"contract", "arcp", "nsz"})


@nb.njit(**_JIT)
def _poly_coeffs(v, L, c):
    """c[m] = Σ_i L[m, i] v[i] (rate polynomial per unit of normalised time)."""
    p, s = L.shape
    for m in range(p):
        for q in range(3):
            acc = 0.0
            for i in range(s):
                acc += L[m, i] * v[i, q]
            c[m, q] = acc


_BLOCK = 64  # updates processed together: the innermost loops run over them (SIMD)


@nb.njit(**_JIT)
def _is_identity(m):
    for r in range(3):
        for q in range(3):
            if m[r, q] != (1.0 if r == q else 0.0):
                return False
    return True


@nb.njit(**_JIT)
def _acc_right_skew(src, i, c, m, f, dst, o, nb):
    """dst[o] += f · src[i] @ [c_m×] for a block of 3×3 matrices stored as (9, block):
    row r of the product is row r of src × c."""
    for r in range(3):
        for b in range(nb):
            c0 = f * c[m, 0, b]
            c1 = f * c[m, 1, b]
            c2 = f * c[m, 2, b]
            a0 = src[i, 3 * r, b]
            a1 = src[i, 3 * r + 1, b]
            a2 = src[i, 3 * r + 2, b]
            dst[o, 3 * r, b] += a1 * c2 - a2 * c1
            dst[o, 3 * r + 1, b] += a2 * c0 - a0 * c2
            dst[o, 3 * r + 2, b] += a0 * c1 - a1 * c0


@nb.njit(**_JIT)
def _poisson_picard_impl(v, L, n, c0, left, chain):
    """Picard's successive approximations for dC/dx = C [ω̃(x)×] over x ∈ [0, 1].

    P_0 = I, P_j(x) = ∫₀ˣ P_{j−1}(u) [ω̃(u)×] du with ω̃ the rate polynomial c = L v, so
    A = Σ_{j=0}^{n} P_j(1) (n approximations). Polynomials are exact; P_j has terms of
    degree j … j·p only, and the last level is evaluated at x = 1 alone. Updates are
    processed in blocks, structure-of-arrays, so that the arithmetic vectorises.
    v: (M, s, 3) rad; L: (p, s). With ``chain`` the block's transitions are chained at
    once, C_{k+1} = left C_k A_k (returns (M + 1, 3, 3)), else returns A (M, 3, 3).
    """
    M = v.shape[0]
    s = v.shape[1]
    p = L.shape[0]
    B = _BLOCK
    maxdeg = n * p + 2
    out = np.empty((M + 1, 3, 3)) if chain else np.empty((M, 3, 3))
    if chain:
        out[0] = c0
    tmp = np.empty((3, 3))
    use_left = not _is_identity(left)
    c = np.empty((p, 3, B))
    prev = np.zeros((maxdeg, 9, B))
    new = np.zeros((maxdeg, 9, B))
    acc = np.zeros((1, 9, B))
    A = np.zeros((1, 9, B))
    for start in range(0, M, B):
        nb = min(B, M - start)
        for m in range(p):
            for q in range(3):
                for b in range(nb):
                    x = 0.0
                    for i in range(s):
                        x += L[m, i] * v[start + b, i, q]
                    c[m, q, b] = x
        A[0, :, :nb] = 0.0
        for b in range(nb):
            A[0, 0, b] = 1.0
            A[0, 4, b] = 1.0
            A[0, 8, b] = 1.0
        # P_1(x) = Σ_m [c_m×] x^{m+1}/(m+1): skew coefficients, written directly
        for m in range(p):
            f = 1.0 / (m + 1)
            d = m + 1
            for b in range(nb):
                x = f * c[m, 0, b]
                y = f * c[m, 1, b]
                z = f * c[m, 2, b]
                prev[d, 0, b] = 0.0
                prev[d, 1, b] = -z
                prev[d, 2, b] = y
                prev[d, 3, b] = z
                prev[d, 4, b] = 0.0
                prev[d, 5, b] = -x
                prev[d, 6, b] = -y
                prev[d, 7, b] = x
                prev[d, 8, b] = 0.0
                A[0, 1, b] -= z
                A[0, 2, b] += y
                A[0, 3, b] += z
                A[0, 5, b] -= x
                A[0, 6, b] -= y
                A[0, 7, b] += x
        lo, hi = 1, p
        for j in range(2, n + 1):
            if j < n:
                for d in range(lo + 1, hi + p + 1):
                    new[d, :, :nb] = 0.0
                for d in range(lo, hi + 1):
                    for m in range(p):
                        _acc_right_skew(prev, d, c, m, 1.0 / (d + m + 1), new, d + m + 1, nb)
                lo, hi = lo + 1, hi + p
                for d in range(lo, hi + 1):
                    for q in range(9):
                        for b in range(nb):
                            prev[d, q, b] = new[d, q, b]
                            A[0, q, b] += new[d, q, b]
            else:
                # only P_n(1) = Σ_m (Σ_d prev[d] / (d + m + 1)) [c_m×] is needed
                for m in range(p):
                    acc[0, :, :nb] = 0.0
                    for d in range(lo, hi + 1):
                        f = 1.0 / (d + m + 1)
                        for q in range(9):
                            for b in range(nb):
                                acc[0, q, b] += f * prev[d, q, b]
                    _acc_right_skew(acc, 0, c, m, 1.0, A, 0, nb)
        if not chain:
            for b in range(nb):
                for r in range(3):
                    for q in range(3):
                        out[start + b, r, q] = A[0, 3 * r + q, b]
            continue
        for b in range(nb):
            C = out[start + b]
            nxt = out[start + b + 1]
            dst = tmp if use_left else nxt
            for r in range(3):
                for q in range(3):
                    dst[r, q] = (C[r, 0] * A[0, q, b] + C[r, 1] * A[0, 3 + q, b]
                                 + C[r, 2] * A[0, 6 + q, b])
            if use_left:
                for r in range(3):
                    for q in range(3):
                        nxt[r, q] = (left[r, 0] * tmp[0, q] + left[r, 1] * tmp[1, q]
                                     + left[r, 2] * tmp[2, q])
    return out


@nb.njit(**_JIT)
def poisson_picard(v, L, n):
    """Transitions A (M, 3, 3) of the Poisson Picard method (see the implementation)."""
    return _poisson_picard_impl(v, L, n, np.eye(3), np.eye(3), False)


@nb.njit(**_JIT)
def poisson_picard_chain(v, L, n, c0, left):
    """Attitudes (M + 1, 3, 3) of the Poisson Picard method, chained block by block
    while the transitions are still in cache: C_{k+1} = left C_k A_k."""
    return _poisson_picard_impl(v, L, n, c0, left, True)


@nb.njit(**_JIT)
def _qmul_pure(a, c, out):
    """out = a ⊗ [0, c] for a quaternion a (scalar first) and a vector c."""
    out[0] = -(a[1] * c[0] + a[2] * c[1] + a[3] * c[2])
    out[1] = a[0] * c[0] + a[2] * c[2] - a[3] * c[1]
    out[2] = a[0] * c[1] + a[3] * c[0] - a[1] * c[2]
    out[3] = a[0] * c[2] + a[1] * c[1] - a[2] * c[0]


@nb.njit(**_JIT)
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


@nb.njit(**_JIT)
def _cross_poly(a, da, b, db, out, f):
    """out += f · (a × b) for vector polynomials a (degree da), b (degree db)."""
    for i in range(da + 1):
        for j in range(db + 1):
            out[i + j, 0] += f * (a[i, 1] * b[j, 2] - a[i, 2] * b[j, 1])
            out[i + j, 1] += f * (a[i, 2] * b[j, 0] - a[i, 0] * b[j, 2])
            out[i + j, 2] += f * (a[i, 0] * b[j, 1] - a[i, 1] * b[j, 0])


@nb.njit(**_JIT)
def _integrate_poly(src, deg, dst):
    """dst(x) = ∫₀ˣ src: dst[d+1] = src[d]/(d+1), dst[0] = 0."""
    dst[0, :] = 0.0
    for d in range(deg + 1):
        for q in range(3):
            dst[d + 1, q] = src[d, q] / (d + 1)


@nb.njit(**_JIT)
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


@nb.njit(**_JIT)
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


@nb.njit(**_JIT)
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


@nb.njit(**_JIT)
def _qmul(p, q, out):
    out[0] = p[0] * q[0] - p[1] * q[1] - p[2] * q[2] - p[3] * q[3]
    out[1] = p[0] * q[1] + p[1] * q[0] + p[2] * q[3] - p[3] * q[2]
    out[2] = p[0] * q[2] - p[1] * q[3] + p[2] * q[0] + p[3] * q[1]
    out[3] = p[0] * q[3] + p[1] * q[2] - p[2] * q[1] + p[3] * q[0]


@nb.njit(**_JIT)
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

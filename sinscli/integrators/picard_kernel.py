"""The Poisson Picard kernel: Picard's successive approximations of dC/dx = C [ω̃(x)×]
over one update, for many updates at once, optionally chained (numba).

Layout. Updates are processed in blocks of ``_B`` lanes, structure-of-arrays: every
working array is flat, row r (one scalar of every lane) at [r·_B, (r+1)·_B), and every
arithmetic loop runs over the full ``range(_B)`` — a compile-time constant, so LLVM
vectorises it with no remainder loop. Each helper takes one slice per operand and reads it
at constant row offsets: LLVM then sees a handful of pointer groups, few enough for its
run-time alias checks (a 2-D array's runtime row stride, or one pointer per row, would
exceed its limit and leave the loop scalar). The block's data are first *copied*
(transposed) into a zero-padded buffer; a last, partial block computes padding lanes that
are thrown away. The chain C_{k+1} = left (C_k A_k) is fused into the block loop while
the transitions are in cache, with the attitude carried in registers.

Lane independence (bit for bit). A vector loop and a scalar remainder loop may round
differently (FMA contraction is decided per instruction form), so an update's transition
could depend on where it falls in a block, and hence on how a record is cut into calls.
Here the only loops whose length depends on the number of updates M are exact copies
(data in, transitions out) and the chain, which is sequential and runs the same scalar
code for every update; all arithmetic on transitions runs over whole blocks, every lane
in the same vector instructions. (The scalar fall-back LLVM keeps behind its alias checks
is never taken: the working arrays are distinct allocations.) A streaming caller that cuts
a record anywhere, carrying the last attitude as the next ``c0``, therefore reproduces a
one-shot call bit for bit (tests/test_kernels_streaming.py).

Operation order. Each level sums in the order of the previous kernel (64-update blocks,
one matrix × skew product per (degree, term) pair accumulated into memory, degrees
ascending); terms summed in registers keep that order, and no product is summed where
contraction could fuse it differently (see :func:`_block`). The results are bit for bit
those of the previous kernel on the machine this was measured on (all s, n, random data;
benchmarks/bench_kernel.py prints the check), and equal to rounding in any case.
"""

from __future__ import annotations

import numpy as np

from sinscli.compiled import kernel
from sinscli.numba_cache import cache_setting

_JIT = dict(cache=cache_setting(__file__), nogil=True, fastmath={"contract", "arcp", "nsz"})

#: lanes per block: a multiple of the widest vector (8 doubles). Larger blocks spread each
#: helper call's overhead over more lanes, smaller ones keep the degree buffers
#: (2 × 90 rows × _B doubles for SAKS3h4) near the L1 cache: measured here, 64 is a few
#: per cent faster than 32 and 128, 16 is 10 % slower
_B = 64


@kernel(**_JIT)
def _right_skew(P, pr, cf, m, f, N, nr, first):
    """N[nr:nr+9] (=, or += when not ``first``) P[pr:pr+9] @ [(f c_m)×] for a block.

    P, N: flat (rows · _B,), a 3×3 matrix per lane stored row-major in 9 consecutive
    rows of _B lanes; cf: c_m in rows 3m..3m+2. Row r of the product is
    (row r of P) × (f c_m). One slice per operand, indexed at constant row offsets, so
    that LLVM sees three pointer groups (two run-time alias checks) and vectorises.
    """
    X = P[pr * _B:]
    C = cf[3 * m * _B:]
    Y = N[nr * _B:]
    if first:
        for b in range(_B):
            c0 = f * C[b]
            c1 = f * C[_B + b]
            c2 = f * C[2 * _B + b]
            a0, a1, a2 = X[b], X[_B + b], X[2 * _B + b]
            Y[b] = a1 * c2 - a2 * c1
            Y[_B + b] = a2 * c0 - a0 * c2
            Y[2 * _B + b] = a0 * c1 - a1 * c0
            a0, a1, a2 = X[3 * _B + b], X[4 * _B + b], X[5 * _B + b]
            Y[3 * _B + b] = a1 * c2 - a2 * c1
            Y[4 * _B + b] = a2 * c0 - a0 * c2
            Y[5 * _B + b] = a0 * c1 - a1 * c0
            a0, a1, a2 = X[6 * _B + b], X[7 * _B + b], X[8 * _B + b]
            Y[6 * _B + b] = a1 * c2 - a2 * c1
            Y[7 * _B + b] = a2 * c0 - a0 * c2
            Y[8 * _B + b] = a0 * c1 - a1 * c0
    else:
        for b in range(_B):
            c0 = f * C[b]
            c1 = f * C[_B + b]
            c2 = f * C[2 * _B + b]
            a0, a1, a2 = X[b], X[_B + b], X[2 * _B + b]
            Y[b] += a1 * c2 - a2 * c1
            Y[_B + b] += a2 * c0 - a0 * c2
            Y[2 * _B + b] += a0 * c1 - a1 * c0
            a0, a1, a2 = X[3 * _B + b], X[4 * _B + b], X[5 * _B + b]
            Y[3 * _B + b] += a1 * c2 - a2 * c1
            Y[4 * _B + b] += a2 * c0 - a0 * c2
            Y[5 * _B + b] += a0 * c1 - a1 * c0
            a0, a1, a2 = X[6 * _B + b], X[7 * _B + b], X[8 * _B + b]
            Y[6 * _B + b] += a1 * c2 - a2 * c1
            Y[7 * _B + b] += a2 * c0 - a0 * c2
            Y[8 * _B + b] += a0 * c1 - a1 * c0


@kernel(**_JIT)
def _right_skew2(P, pr, cf, m, f, N, nr, first):
    """Two terms of one degree at once, accumulated in registers in the order of
    :func:`_right_skew` (so bit for bit the same as two calls):
    N[nr:nr+9] (=, +=) P[pr:pr+9] @ [(f c_m)×] + P[pr+9:pr+18] @ [(f c_{m−1})×]."""
    X = P[pr * _B:]
    C = cf[3 * (m - 1) * _B:]
    Y = N[nr * _B:]
    for b in range(_B):
        c0 = f * C[3 * _B + b]
        c1 = f * C[4 * _B + b]
        c2 = f * C[5 * _B + b]
        d0 = f * C[b]
        d1 = f * C[_B + b]
        d2 = f * C[2 * _B + b]
        for r in range(3):
            a0, a1, a2 = X[3 * r * _B + b], X[(3 * r + 1) * _B + b], X[(3 * r + 2) * _B + b]
            e0 = X[(9 + 3 * r) * _B + b]
            e1 = X[(10 + 3 * r) * _B + b]
            e2 = X[(11 + 3 * r) * _B + b]
            o = 3 * r * _B + b
            if first:
                y0 = a1 * c2 - a2 * c1
                y1 = a2 * c0 - a0 * c2
                y2 = a0 * c1 - a1 * c0
            else:
                y0 = Y[o] + (a1 * c2 - a2 * c1)
                y1 = Y[o + _B] + (a2 * c0 - a0 * c2)
                y2 = Y[o + 2 * _B] + (a0 * c1 - a1 * c0)
            Y[o] = y0 + (e1 * d2 - e2 * d1)
            Y[o + _B] = y1 + (e2 * d0 - e0 * d2)
            Y[o + 2 * _B] = y2 + (e0 * d1 - e1 * d0)


@kernel(**_JIT)
def _add9(A, N, e):
    """A[0:9] += N[e:e+9] (flat rows of _B lanes)."""
    Y = N[e * _B:]
    for b in range(_B):
        for q in range(9):
            A[q * _B + b] += Y[q * _B + b]


@kernel(**_JIT)
def _axpy9(acc, f, g, h, k, P, d, first):
    """acc[0:9] (=, or += when not ``first``) f P_d + g P_{d+1} + h P_{d+2}, the first
    k ≤ 3 terms, accumulated in registers in order (flat rows of _B lanes, P_d at 9d)."""
    X = P[d * _B:]
    for b in range(_B):
        for q in range(9):
            o = q * _B + b
            y = f * X[o] if first else acc[o] + f * X[o]
            if k > 1:
                y += g * X[o + 9 * _B]
            if k > 2:
                y += h * X[o + 18 * _B]
            acc[o] = y


@kernel(**_JIT)
def _block(vt, L, n, rec, cf, P, N, acc, A):
    """Transitions of one block: A (9 rows of _B lanes) = Σ_{j≤n} P_j(1) from the data
    vt (3s rows: v_i component q in row 3i + q).

    P_j(x) = ∫₀ˣ P_{j−1}(u) [ω̃(u)×] du, P_0 = I, with ω̃(x) = Σ_m c_m x^m, c = L v. P_j
    has the degrees j … j·p; its coefficient of degree d is the 9 rows from 9d of P or N
    (swapped level by level). rec[k] = 1/k. All arrays are flat, row r at [r·_B, (r+1)·_B).
    """
    p, s = L.shape
    # rate polynomial c_m = Σ_i L[m, i] v_i, summed in order i
    for m in range(p):
        for q in range(3):
            C = cf[(3 * m + q) * _B:]
            f = L[m, 0]
            X = vt[q * _B:]
            for b in range(_B):
                C[b] = f * X[b]
            for i in range(1, s):
                f = L[m, i]
                X = vt[(3 * i + q) * _B:]
                for b in range(_B):
                    C[b] += f * X[b]
    # P_1(x) = Σ_m [c_m×] x^{m+1}/(m+1), and A = I + P_1(1)
    for b in range(_B):
        for q in range(9):
            A[q * _B + b] = 1.0 if q % 4 == 0 else 0.0
    for m in range(p):
        f = rec[m + 1]
        C = cf[3 * m * _B:]
        Y = P[9 * (m + 1) * _B:]
        for b in range(_B):
            x = f * C[b]
            y = f * C[_B + b]
            z = f * C[2 * _B + b]
            A[_B + b] -= z
            A[2 * _B + b] += y
            A[3 * _B + b] += z
            A[5 * _B + b] -= x
            A[6 * _B + b] -= y
            A[7 * _B + b] += x
            Y[b] = 0.0
            Y[_B + b] = -z
            Y[2 * _B + b] = y
            Y[3 * _B + b] = z
            Y[4 * _B + b] = 0.0
            Y[5 * _B + b] = -x
            Y[6 * _B + b] = -y
            Y[7 * _B + b] = x
            Y[8 * _B + b] = 0.0
    lo, hi = 1, p
    for j in range(2, n):
        # degree e of P_j = Σ_{d + m + 1 = e} (degree d of P_{j−1}) [c_m×] / e, d ascending
        for e in range(lo + 1, hi + p + 1):
            f = rec[e]
            d = max(lo, e - p)
            dend = min(hi, e - 1)
            first = True
            while d <= dend:
                if d < dend:
                    _right_skew2(P, 9 * d, cf, e - d - 1, f, N, 9 * e, first)
                    d += 2
                else:
                    _right_skew(P, 9 * d, cf, e - d - 1, f, N, 9 * e, first)
                    d += 1
                first = False
            _add9(A, N, 9 * e)
        lo, hi = lo + 1, hi + p
        P, N = N, P
    if n > 1:
        # the last level at x = 1 only: P_n(1) = Σ_m (Σ_d P_{n−1,d} / (d + m + 1)) [c_m×]
        for m in range(p):
            # the first term alone: f·P + g·Q could be contracted either way round
            _axpy9(acc, rec[lo + m + 1], 0.0, 0.0, 1, P, 9 * lo, True)
            for d in range(lo + 1, hi + 1, 3):
                k = min(3, hi + 1 - d)
                _axpy9(acc, rec[d + m + 1], rec[d + m + 2], rec[min(d + m + 3, n * p + 1)],
                       k, P, 9 * d, False)
            _right_skew(acc, 0, cf, m, 1.0, A, 0, False)


@kernel(**_JIT)
def _load(vf, w, start, nb_, vt):
    """Row k = 3i + q of vt, lane b = datum k of update start + b, for b < nb_, zero
    beyond (an exact copy: how it is done cannot change a bit). vf: the data flat, w = 3s
    per update."""
    if nb_ < _B:
        vt[:] = 0.0
    base = start * w
    for k in range(w):
        X = vt[k * _B:]
        src = vf[base + k:]
        if nb_ == _B:
            for b in range(_B):
                X[b] = src[b * w]
        else:
            for b in range(nb_):
                X[b] = src[b * w]


@kernel(**_JIT)
def poisson_picard_blocks(v, L, n, c0, left, chain):
    """Allocating form of :func:`poisson_picard_into`."""
    out = np.empty((v.shape[0] + 1, 3, 3)) if chain else np.empty((v.shape[0], 3, 3))
    poisson_picard_into(v, L, n, c0, left, chain, out)
    return out


@kernel(("f8[:,:,::1]", "f8[:,::1]", "i8", "f8[:,::1]", "f8[:,::1]", "b1", "f8[:,:,::1]"),
        **_JIT)
def poisson_picard_into(v, L, n, c0, left, chain, out):
    """Poisson Picard transitions, or their chain, for M updates.

    Parameters
    ----------
    v : (M, s, 3) rad, the updates' gyro data, C-contiguous (read flat).
    L : (p, s), the rate-polynomial fit, c = L v (:mod:`sinscli.integrators.polynomial`).
    n : int ≥ 1, number of Picard approximations.
    c0 : (3, 3), initial attitude (used with ``chain``).
    left : (3, 3), constant left factor per update (a rotating reference frame).
    chain : bool.

    out : (M + 1, 3, 3), filled with the attitudes C_0 = c0, C_{k+1} = left · (C_k · A_k)
        with ``chain``, else (M, 3, 3), filled with the transitions A_k.
    """
    M = v.shape[0]
    s = v.shape[1]
    p = L.shape[0]
    rows = 9 * (max(n - 1, 1) * p + 1)   # degrees 0 … (n − 1) p of the stored levels
    rec = np.empty(n * p + 2)
    rec[0] = 0.0
    for k in range(1, n * p + 2):
        rec[k] = 1.0 / k
    vt = np.zeros(3 * s * _B)
    cf = np.empty(3 * p * _B)
    P = np.empty(rows * _B)
    N = np.empty(rows * _B)
    acc = np.empty(9 * _B)
    A = np.empty(9 * _B)
    use_left = not _is_identity(left)
    vf = v.reshape(M * s * 3)
    # the attitude is carried in scalars (registers) from update to update
    k00, k01, k02 = c0[0, 0], c0[0, 1], c0[0, 2]
    k10, k11, k12 = c0[1, 0], c0[1, 1], c0[1, 2]
    k20, k21, k22 = c0[2, 0], c0[2, 1], c0[2, 2]
    l00, l01, l02 = left[0, 0], left[0, 1], left[0, 2]
    l10, l11, l12 = left[1, 0], left[1, 1], left[1, 2]
    l20, l21, l22 = left[2, 0], left[2, 1], left[2, 2]
    if chain:
        out[0] = c0
    for start in range(0, M, _B):
        nb_ = min(_B, M - start)
        _load(vf, 3 * s, start, nb_, vt)
        _block(vt, L, n, rec, cf, P, N, acc, A)
        if not chain:
            for b in range(nb_):
                for r in range(3):
                    for q in range(3):
                        out[start + b, r, q] = A[(3 * r + q) * _B + b]
            continue
        for b in range(nb_):
            a00, a01, a02 = A[0 * _B + b], A[1 * _B + b], A[2 * _B + b]
            a10, a11, a12 = A[3 * _B + b], A[4 * _B + b], A[5 * _B + b]
            a20, a21, a22 = A[6 * _B + b], A[7 * _B + b], A[8 * _B + b]
            t00 = k00 * a00 + k01 * a10 + k02 * a20
            t01 = k00 * a01 + k01 * a11 + k02 * a21
            t02 = k00 * a02 + k01 * a12 + k02 * a22
            t10 = k10 * a00 + k11 * a10 + k12 * a20
            t11 = k10 * a01 + k11 * a11 + k12 * a21
            t12 = k10 * a02 + k11 * a12 + k12 * a22
            t20 = k20 * a00 + k21 * a10 + k22 * a20
            t21 = k20 * a01 + k21 * a11 + k22 * a21
            t22 = k20 * a02 + k21 * a12 + k22 * a22
            if use_left:
                k00 = l00 * t00 + l01 * t10 + l02 * t20
                k01 = l00 * t01 + l01 * t11 + l02 * t21
                k02 = l00 * t02 + l01 * t12 + l02 * t22
                k10 = l10 * t00 + l11 * t10 + l12 * t20
                k11 = l10 * t01 + l11 * t11 + l12 * t21
                k12 = l10 * t02 + l11 * t12 + l12 * t22
                k20 = l20 * t00 + l21 * t10 + l22 * t20
                k21 = l20 * t01 + l21 * t11 + l22 * t21
                k22 = l20 * t02 + l21 * t12 + l22 * t22
            else:
                k00, k01, k02 = t00, t01, t02
                k10, k11, k12 = t10, t11, t12
                k20, k21, k22 = t20, t21, t22
            o = out[start + b + 1]
            o[0, 0], o[0, 1], o[0, 2] = k00, k01, k02
            o[1, 0], o[1, 1], o[1, 2] = k10, k11, k12
            o[2, 0], o[2, 1], o[2, 2] = k20, k21, k22


@kernel(**_JIT)
def _is_identity(m):
    for r in range(3):
        for q in range(3):
            if m[r, q] != (1.0 if r == q else 0.0):
                return False
    return True

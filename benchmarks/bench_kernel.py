"""Throughput of the Poisson Picard kernel (:mod:`sinscli.integrators.picard_kernel`),
near the hardware.

Prints, on the thesis coning (half-angles 0.1, 0.1 rad, 1 Hz, phase π/2) sampled as
increments at h = 5e-4 s, the chained SAKS3h4 (``poisson-picard-s3n4``) throughput in gyro
samples per second (median of repeats after a warm-up), left factor identity and not,
beside

- the previous kernel (64-update blocks; kept here only, as ``_reference_*``);
- a plain C-like loop of the same algorithm, one update at a time (scalar, no blocks);
- the memory-copy ceiling: np.copyto bandwidth, turned into samples/s for the kernel's
  unavoidable traffic (read the increments, write the attitudes);

then every Picard s × n method (increments and rate samples). Wall-clock figures on a
shared machine are noisy: the per-thread CPU time figure is printed beside them, and the
ratios are taken on it.
Prints only, never asserts (benchmarks/run.py).
"""

from __future__ import annotations

import statistics
import time

import numba as nb
import numpy as np

SIZES = (1_200_000, 7_200_000)      # increments (gyro samples)
H = 5e-4                             # s, sample interval
REPEATS = 5

# the previous kernel, verbatim but for the names (not cached: it is compiled here once)
_REF_JIT = dict(cache=False, nogil=True, fastmath={"contract", "arcp", "nsz"})


_REF_BLOCK = 64


@nb.njit(**_REF_JIT)
def _reference_is_identity(m):
    for r in range(3):
        for q in range(3):
            if m[r, q] != (1.0 if r == q else 0.0):
                return False
    return True


@nb.njit(**_REF_JIT)
def _reference_acc_right_skew(src, i, c, m, f, dst, o, nb):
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


@nb.njit(**_REF_JIT)
def _reference_poisson_picard_impl(v, L, n, c0, left, chain):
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
    B = _REF_BLOCK
    maxdeg = n * p + 2
    out = np.empty((M + 1, 3, 3)) if chain else np.empty((M, 3, 3))
    if chain:
        out[0] = c0
    tmp = np.empty((3, 3))
    use_left = not _reference_is_identity(left)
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
                        _reference_acc_right_skew(prev, d, c, m, 1.0 / (d + m + 1), new, d + m + 1, nb)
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
                    _reference_acc_right_skew(acc, 0, c, m, 1.0, A, 0, nb)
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





@nb.njit(**_REF_JIT)
def _c_like_right_skew(src, c, m, f, dst):
    """dst += src @ [(f c_m)×] for one 3×3 matrix: row r of the product is row r × f c_m."""
    c0, c1, c2 = f * c[m, 0], f * c[m, 1], f * c[m, 2]
    for r in range(3):
        a0, a1, a2 = src[r, 0], src[r, 1], src[r, 2]
        dst[r, 0] += a1 * c2 - a2 * c1
        dst[r, 1] += a2 * c0 - a0 * c2
        dst[r, 2] += a0 * c1 - a1 * c0


@nb.njit(**_REF_JIT)
def c_like_chain(v, L, n, c0, left):
    """The same algorithm as a plain C loop runs it: one update at a time, scalar 3×3
    matrices, no blocks (the baseline the blocked kernels are measured against)."""
    M, s = v.shape[0], v.shape[1]
    p = L.shape[0]
    maxdeg = n * p + 2
    c = np.empty((p, 3))
    prev = np.zeros((maxdeg, 3, 3))
    new = np.zeros((maxdeg, 3, 3))
    acc = np.empty((3, 3))
    A = np.empty((3, 3))
    tmp = np.empty((3, 3))
    out = np.empty((M + 1, 3, 3))
    out[0] = c0
    use_left = not _reference_is_identity(left)
    for k in range(M):
        for m in range(p):
            for q in range(3):
                x = 0.0
                for i in range(s):
                    x += L[m, i] * v[k, i, q]
                c[m, q] = x
        A[:] = 0.0
        A[0, 0] = A[1, 1] = A[2, 2] = 1.0
        for m in range(p):
            f = 1.0 / (m + 1)
            x, y, z = f * c[m, 0], f * c[m, 1], f * c[m, 2]
            P = prev[m + 1]
            P[0, 0], P[0, 1], P[0, 2] = 0.0, -z, y
            P[1, 0], P[1, 1], P[1, 2] = z, 0.0, -x
            P[2, 0], P[2, 1], P[2, 2] = -y, x, 0.0
            A[0, 1] -= z
            A[0, 2] += y
            A[1, 0] += z
            A[1, 2] -= x
            A[2, 0] -= y
            A[2, 1] += x
        lo, hi = 1, p
        for j in range(2, n):
            new[lo + 1:hi + p + 1] = 0.0
            for d in range(lo, hi + 1):
                for m in range(p):
                    _c_like_right_skew(prev[d], c, m, 1.0 / (d + m + 1), new[d + m + 1])
            lo, hi = lo + 1, hi + p
            for d in range(lo, hi + 1):
                prev[d] = new[d]
                A += new[d]
        if n > 1:
            for m in range(p):
                acc[:] = 0.0
                for d in range(lo, hi + 1):
                    f = 1.0 / (d + m + 1)
                    for r in range(3):
                        for q in range(3):
                            acc[r, q] += f * prev[d, r, q]
                _c_like_right_skew(acc, c, m, 1.0, A)
        C = out[k]
        nxt = out[k + 1]
        for r in range(3):
            for q in range(3):
                tmp[r, q] = C[r, 0] * A[0, q] + C[r, 1] * A[1, q] + C[r, 2] * A[2, q]
        if use_left:
            for r in range(3):
                for q in range(3):
                    nxt[r, q] = (left[r, 0] * tmp[0, q] + left[r, 1] * tmp[1, q]
                                 + left[r, 2] * tmp[2, q])
        else:
            nxt[:] = tmp
    return out


def reference_chain(v, L, n, c0, left):
    """The previous kernel (before picard_kernel.py), chained."""
    return _reference_poisson_picard_impl(v, L, n, c0, left, True)


def _rate(fn, samples, repeats=REPEATS):
    """Median samples/s over ``repeats`` calls, by the wall clock and by this thread's CPU
    time (the machine may be shared), after one warm-up call."""
    fn()
    wall, cpu = [], []
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.thread_time()
        fn()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.thread_time() - c0)
    return samples / statistics.median(wall), samples / statistics.median(cpu)


def _copy_bandwidth(nbytes=256 * 2 ** 20):
    """Memory-copy bandwidth (bytes read + written per second) of np.copyto."""
    src = np.ones(nbytes // 8)
    dst = np.empty_like(src)
    wall, _ = _rate(lambda: np.copyto(dst, src), 1.0)
    return 2 * nbytes * wall


def _frame_step(T):
    """A left factor ≠ I: the Earth rate's frame rotation over one update."""
    from sinscli.attitude import dcm_from_rotvec
    return dcm_from_rotvec(-np.array([0.0, 5.3e-5, 4.2e-5]) * T)


def main() -> None:
    from sinscli.integrators import REGISTRY, kernels, windows
    from sinscli.integrators import polynomial as poly
    from sinscli.integrators.picard_kernel import _B
    from sinscli.motion import ThesisConing, gyro_samples

    motion = ThesisConing(0.1, 0.1, 1.0, np.pi / 2)
    bw = _copy_bandwidth()
    print(f"np.copyto bandwidth: {bw / 1e9:.2f} GB/s (read + write); block of {_B} lanes")
    L = poly.as_array(poly.increment_fit(3))
    left = _frame_step(3 * H)
    for N in SIZES:
        inc = gyro_samples(motion, H, N, "increment")
        v = np.ascontiguousarray(inc[: N - N % 3].reshape(-1, 3, 3))
        M = len(v)
        # the kernel's unavoidable traffic: read the increments, write the attitudes
        ceiling = N * bw / (v.nbytes + (M + 1) * 9 * 8)
        print(f"\nSAKS3h4 chained, {N:.2e} increments ({M} updates); "
              f"memory-copy ceiling {ceiling:.3e} samples/s")
        print(f"  {'kernel':<34} {'left':<5} {'samples/s':>11} {'(CPU time)':>11} "
              f"{'/ old':>7} {'/ C-like':>8} {'/ ceiling':>9}")
        for lname, lf in (("I", np.eye(3)), ("frame", left)):
            rates = {}
            for name, fn in (("new (picard_kernel)", kernels.poisson_picard_chain),
                             ("old (64-update blocks, reference)", reference_chain),
                             ("C-like scalar loop", c_like_chain)):
                rates[name] = _rate(lambda: fn(v, L, 4, np.eye(3), lf), N)
            old, c_like = rates["old (64-update blocks, reference)"], rates["C-like scalar loop"]
            for name, (wall, cpu) in rates.items():
                # ratios by CPU time: the wall clock also counts other processes' turns
                print(f"  {name:<34} {lname:<5} {wall:11.3e} {cpu:11.3e} {cpu / old[1]:7.2f} "
                      f"{cpu / c_like[1]:8.2f} {cpu / ceiling:9.3f}")
        new = kernels.poisson_picard_chain(v, L, 4, np.eye(3), left)
        ref = reference_chain(v, L, 4, np.eye(3), left)
        print(f"  new vs old: max |ΔC| = {np.abs(new - ref).max():.1e}, bitwise equal: "
              f"{np.array_equal(new, ref)}")

    N = SIZES[0]
    inc = gyro_samples(motion, H, N, "increment")
    rate = gyro_samples(motion, H, N + 1, "rate")
    print(f"\nevery Picard method, chained, left = I, {N:.2e} samples (wall / CPU time, "
          "ratio to the previous kernel)")
    for m in REGISTRY.values():
        if m.family not in ("poisson-picard", "poisson-picard-rate"):
            continue
        fit = (poly.increment_fit(m.span) if m.input == "increment"
               else poly.rate_fit(tuple(int(x) for x in m.nodes), m.span))
        Lm = poly.as_array(fit)
        v = np.ascontiguousarray(windows(inc if m.input == "increment" else rate, m)
                                 * (1.0 if m.input == "increment" else H))
        wall, cpu = _rate(lambda: kernels.poisson_picard_chain(v, Lm, m.order, np.eye(3),
                                                               np.eye(3)), N)
        _, old = _rate(lambda: reference_chain(v, Lm, m.order, np.eye(3), np.eye(3)), N, 3)
        alias = f" ({m.aliases[0]})" if m.aliases else ""
        print(f"  {m.name + alias:<36} {wall:11.3e} {cpu:11.3e}  {cpu / old:5.2f}x old")


if __name__ == "__main__":
    main()

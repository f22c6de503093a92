"""Compiled Cauchy product of jets of 3×3 matrices (:func:`sinscli.drift.jets.matmul`).

The laws' jets are stacks of 3×3 matrices over (μ, phase) grids of a few hundred to a few
thousand points; numpy's matmul on such small matrices spends most of its time per call
and per 3×3 product (~85 ns each), and the drift of one method takes ~70 such Cauchy
products. One loop over coefficient pairs and points, summing each out_r over ascending
i as :func:`sinscli.drift.jets.mul` does, takes 4–6× less (``make bench``:
bench_costs prints advise's time).
"""

from __future__ import annotations

import numpy as np

from sinscli.compiled import kernel
from sinscli.numba_cache import cache_setting

_JIT = dict(cache=cache_setting(__file__), nogil=True)


@kernel(("f8[:,:,:,::1]", "f8[:,:,:,::1]", "i8[::1]", "i8[::1]", "i8"), **_JIT)
def cauchy33(a, b, ia, ib, last):
    """Σ_{i+j=r} a_i b_j for r ≤ ``last``: ``a`` (Ja, N, 3, 3), ``b`` (Jb, N, 3, 3)
    float64, ``ia``/``ib`` the indices of their nonzero coefficients (ascending);
    returns (last + 1, N, 3, 3)."""
    n = a.shape[1]
    out = np.zeros((last + 1, n, 3, 3))
    for i in ia:
        for j in ib:
            r = i + j
            if r > last:
                break
            for m in range(n):
                for p in range(3):
                    a0, a1, a2 = a[i, m, p, 0], a[i, m, p, 1], a[i, m, p, 2]
                    for q in range(3):
                        out[r, m, p, q] += a0 * b[j, m, 0, q] + a1 * b[j, m, 1, q] \
                            + a2 * b[j, m, 2, q]
    return out

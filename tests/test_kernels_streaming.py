"""Bitwise lane independence of the Poisson Picard kernel
(:mod:`sinscli.integrators.picard_kernel`).

A streaming engine calls the kernel on consecutive pieces of a record, carrying the last
attitude as the next piece's c0, and must reproduce a one-shot call bit for bit. So an
update's transition (and its chained attitude) may not depend on the number of updates
in a call nor on where the update falls in a block of lanes: pieces of 1, 63, 65, 127 …
updates exercise partial blocks at every offset.
"""

import numpy as np
import pytest

from sinscli.integrators import kernels
from sinscli.integrators import picard_kernel as pk
from sinscli.integrators import polynomial as poly

# (kind, s, n): kind "increment" (the SAKS family) or "rate" (s + 1 samples per update)
METHODS = [("increment", 3, 4), ("increment", 4, 4), ("increment", 1, 1), ("increment", 2, 3),
           ("increment", 3, 2), ("rate", 2, 4), ("rate", 4, 3)]

# piece lengths in updates: not multiples of the block (1, 63, 65, 127 …), and a few
# whole blocks, so that updates land at every lane of a block
PIECES = [1, 63, 65, 127, 2, pk._B, 3 * pk._B + 5, 1, 40, 64, 129, 7]


def _fit(kind, s):
    fit = poly.increment_fit(s) if kind == "increment" else poly.rate_fit(tuple(range(s + 1)), s)
    return poly.as_array(fit)


def _data(L, M, seed):
    rng = np.random.default_rng(seed)
    # increments of a coning-like motion plus noise: realistic magnitudes (1e-3 rad)
    k = np.arange(M * L.shape[1])
    base = 1e-3 * np.stack([np.cos(0.01 * k), np.sin(0.01 * k), 0.3 + 0 * k], axis=1)
    v = base + 1e-4 * rng.standard_normal(base.shape)
    return np.ascontiguousarray(v.reshape(M, L.shape[1], 3))


def _left(seed):
    q, _ = np.linalg.qr(np.random.default_rng(seed).standard_normal((3, 3)))
    return q


@pytest.mark.parametrize("kind,s,n", METHODS)
@pytest.mark.parametrize("use_left", [False, True])
def test_chain_in_pieces_is_bitwise_one_shot(kind, s, n, use_left):
    L = _fit(kind, s)
    M = sum(PIECES)
    v = _data(L, M, seed=s * 10 + n)
    c0 = _left(1)
    left = _left(2) if use_left else np.eye(3)
    whole = kernels.poisson_picard_chain(v, L, n, c0, left)
    assert whole.shape == (M + 1, 3, 3)
    pieces = [c0[None]]
    start, c = 0, c0
    for size in PIECES:
        part = kernels.poisson_picard_chain(v[start:start + size], L, n, c, left)
        assert np.array_equal(part[0], c)
        pieces.append(part[1:])
        c = part[-1].copy()
        start += size
    assert np.array_equal(np.concatenate(pieces), whole)


@pytest.mark.parametrize("kind,s,n", METHODS)
def test_transition_independent_of_position(kind, s, n):
    """The same update gives the same transition at every lane of a block and in calls of
    every length (shifting a record by one update moves each update one lane on)."""
    L = _fit(kind, s)
    v = _data(L, 3 * pk._B + 3, seed=7)
    ref = kernels.poisson_picard(v, L, n)
    for shift in range(1, pk._B + 2):
        shifted = kernels.poisson_picard(v[shift:], L, n)
        assert np.array_equal(shifted, ref[shift:])
    for k in range(len(v)):
        assert np.array_equal(kernels.poisson_picard(v[k:k + 1], L, n)[0], ref[k])


@pytest.mark.parametrize("kind,s,n", METHODS)
def test_chain_matches_transitions(kind, s, n):
    """The fused chain is the chain of the transitions (chain_dcm), bit for bit."""
    L = _fit(kind, s)
    v = _data(L, 2 * pk._B + 9, seed=3)
    c0, left = _left(4), _left(5)
    A = kernels.poisson_picard(v, L, n)
    for lf in (np.eye(3), left):
        assert np.array_equal(kernels.poisson_picard_chain(v, L, n, c0, lf),
                              kernels.chain_dcm(c0, A, lf))

"""The fast law evaluator (sinscli.drift.law_table): its tabulated coefficient functions,
interpolated in ln μ and summed over the harmonics of ε, against the direct Floquet
evaluation at μ and ε off the table's grids; the shipped table against the registry; the
trapezoidal rule's words past degree 4 against its kernel; the validity flags; the time."""

import math
import time

import numpy as np
import pytest

from sinscli.drift import law_table as T
from sinscli.drift import laws_fourth as L4
from sinscli.drift.laws import has_law
from sinscli.integrators import REGISTRY, get_method

A = 0.1


@pytest.mark.parametrize("name,tol", [("SAKS4h4", 1e-3), ("bortz-opt-s4", 1e-3),
                                      ("quat-picard-s3n4", 1e-3),
                                      ("poisson-picard-rate-s2n3", 1e-3),
                                      ("poisson-rect", 5e-2), ("poisson-trap", 5e-2)])
def test_table_matches_direct_evaluation_off_grid(name, tol):
    """Midway between grid nodes (worst for the interpolation) and at ε off the 15 phases
    the table was made at: each term within ``tol`` of the sum of the terms' magnitudes
    (+ 1e-14, the jets' rounding in O(1) quantities). Measured over all methods when
    written: median 2e-4; worst 3 % for the one-sample methods (the 121-point grid is too
    coarse for them — a known gap of the fast path; the sweep and the accuracy tests use
    the direct evaluation)."""
    m = get_method(name)
    g = np.log(T.mu_grid())
    mid = np.exp(0.5 * (g[1:] + g[:-1]))
    mu = mid[(mid > 0.01) & (mid < 0.5)][::7]
    for eps in (0.3, 1.9, 4.0):
        fast = T.law_terms(m, mu, eps, A, A)
        slow = L4.thesis_terms(m, mu, eps, A, A, order=8)
        scale = sum(np.abs(t) for t in slow)
        for k, ref in zip(("d2", "d4", "d6", "d8"), slow):
            assert np.all(np.abs(fast[k] - ref) <= tol * scale + 1e-14), (k, eps)


def test_unequal_amplitudes_and_out_of_range_mu_are_evaluated_directly():
    m = get_method("SAKS3h4")
    mu = np.array([5e-4, 0.2, 1.5])
    fast = T.law_terms(m, mu, 0.7, 0.1, 0.05)
    slow = L4.thesis_terms(m, mu, 0.7, 0.1, 0.05, order=8)
    for k, ref in zip(("d4", "d6", "d8"), slow[1:]):
        np.testing.assert_allclose(fast[k], ref, rtol=1e-12, atol=0)


def test_shipped_table_covers_the_registry():
    """Every method with a law has an entry with its current fingerprint (else each
    process would tabulate it anew, ~15 s): rerun tools/make_law_table.py."""
    ship = T._shipped()
    stale = [n for n, m in REGISTRY.items()
             if has_law(m) and f"{n}|{T.fingerprint(m)}" not in ship]
    assert not stale


def test_trapezoid_words_beyond_degree_four_reproduce_its_kernel():
    """Its transition is not a polynomial: with the words to degree 8 the jets reproduce
    the kernel to the degree-9 terms (~1e-10 at 0.2 rad), against ~1e-6 with 4 words."""
    from sinscli.drift.measure import gyro_for
    from sinscli.integrators.integrate import windows
    from sinscli.motion import ThesisConing

    m = get_method("poisson-trap")
    a, mu, eps = 0.2, 0.3, 0.4
    v = windows(gyro_for(m, ThesisConing(a, a, 1.0, eps), mu, 8), m) * mu
    exact = m.transition(v, mu)
    k = np.arange(1, 6)
    err = {}
    for order in (4, 8):
        jet = L4.transition(m, L4.method_data(m, L4.ThesisMotionJet(a, a, eps, order=order),
                                              [mu], k * mu))
        err[order] = np.abs(jet.sum(axis=0)[0] - exact[k]).max()
    assert err[8] < 1e-9 < 1e-7 < err[4]


def test_validity_flags():
    m = get_method("SAKS4h4")
    mu = np.array([0.05, 0.52, 0.7])              # κ = 0.2; 3κ ≈ 2π; κ > 2
    v = T.validity(m, mu, math.pi / 2, A)
    assert v["valid"].tolist() == [True, False, False]
    # at 0.6 rad the series is no longer carried far enough at μ = 0.05
    assert not T.validity(m, np.array([0.05]), math.pi / 2, 0.6)["valid"][0]


def test_design_tool_evaluation_is_fast():
    """54 methods × 10 sample rates × 3 coning components (own μ, ε each), warm: measured
    ~0.1 s when written; bound 2 s for a loaded machine."""
    methods = [m for m in REGISTRY.values() if has_law(m)]
    rates = np.geomspace(0.01, 0.4, 10)
    comps = ((1.0, 0.3, 0.05), (2.5, 1.2, 0.02), (0.4, 2.8, 0.1))   # (scale of μ, ε, a)
    for m in methods:
        T.method_table(m)
    t0 = time.perf_counter()
    for m in methods:
        for s, e, a in comps:
            T.law_terms(m, s * rates, e, a)
    assert time.perf_counter() - t0 < 2.0

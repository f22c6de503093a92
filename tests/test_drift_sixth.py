"""The drift law to eighth order in the amplitudes (sinscli.drift.law_table.law_terms, the
law sweep-coning prints) against simulation of the thesis coning at θ_m = φ_m = 0.1 rad:
within 1 % at every point the simulation resolves (sinscli.drift.models.law_resolved) of
the Fig. 5-type grid μ = 0.01…0.5, ε = 0°, 45°, 90°, for every registered method.

The fast test uses the Fig. 5 record (10 periods) on 10 μ; the slow one 20 periods on 12 μ.
Measured when written: 10 periods — 1,650 points, 1,211 resolved, 0 misses (the two-term
law δ₂ + δ₄ misses 193 of them, the sixth-order law 2, poisson-picard-s4n4 and its rate
twin at ε = 45°, μ = 0.136, by 3.1 %). 20 periods: judged inside the law's stated range
only (the points near a resonance 6κ ≈ 2π beat over the record; the slow test's docstring
has the numbers)."""

import math

import numpy as np
import pytest

from sinscli.drift import coning_drift
from sinscli.drift.law_table import law_terms, validity
from sinscli.drift.models import law_resolved
from sinscli.integrators import REGISTRY, get_method

A = 0.1
EPS_DEG = (0, 45, 90)
TOL = 0.01


def _check(name, mus, periods, in_range_only=False):
    m = get_method(name)
    misses, worst, n_res, n_valid_res = [], 0.0, 0, 0
    for e in EPS_DEG:
        eps = math.radians(e)
        t = law_terms(m, np.asarray(mus), eps, A, A, exact=True)
        law = t["d2"] + t["d4"] + t["d6"] + t["d8"]
        ok_range = validity(m, np.asarray(mus), eps, A, A)["valid"]
        for i, mu in enumerate(mus):
            r = coning_drift(m, A, A, 1.0, eps, float(mu), periods=periods)
            if not law_resolved([r.delta], [r.drift], [r.drift_stderr], [r.orthonormality],
                                A, A, periods)[0]:
                continue
            n_res += 1
            n_valid_res += bool(ok_range[i])
            rel = abs(r.delta / law[i] - 1)
            if in_range_only and not ok_range[i]:
                continue
            worst = max(worst, rel)
            if rel > TOL:
                misses.append(f"ε={e}° μ={mu:.4g}: δ={r.delta:.6g} law={law[i]:.6g}")
    return misses, worst, n_res, n_valid_res


@pytest.mark.parametrize("name", list(REGISTRY))
def test_eighth_order_law_within_one_percent_fig5_record(name):
    misses, worst, n_res, _ = _check(name, np.geomspace(0.01, 0.5, 10), 10)
    assert n_res >= 6, f"only {n_res} of 30 points resolved"
    assert not misses, "\n".join(misses)


@pytest.mark.slow
@pytest.mark.parametrize("name", list(REGISTRY))
def test_eighth_order_law_within_one_percent_long_record(name):
    """Judged inside the law's stated range (law_table.validity): at μ = 0.3504 (κ = 1.051
    for span 3, 6κ − 2π = 0.023 rad, inside RESONANCE_BAND) the simulated δ of
    poisson-picard-s3n4 is −7.25e-7, −7.57e-7, −8.60e-7 over 10, 20, 40 periods (beats:
    no long-record drift to compare), the law −8.41e-7. The one-approximation methods
    leave the linear regime sooner: 5 of 36 points resolved (poisson-picard-s4n1)."""
    misses, worst, n_res, n_valid = _check(name, np.geomspace(0.01, 0.5, 12), 20, True)
    assert n_res >= 5 and n_valid >= 4
    assert not misses, "\n".join(misses)


def test_sixth_order_is_not_enough_at_one_point():
    """The eighth-order term is needed: poisson-picard-s4n4 (SAKS4h4) at ε = 45°, μ =
    0.136 is resolved, the law to sixth order misses by > 2 %, the eighth-order law is
    within 1 %."""
    m = get_method("SAKS4h4")
    mu, eps = float(np.geomspace(0.01, 0.5, 10)[6]), math.radians(45)
    r = coning_drift(m, A, A, 1.0, eps, mu, periods=10)
    assert law_resolved([r.delta], [r.drift], [r.drift_stderr], [r.orthonormality], A, A, 10)[0]
    t = {k: float(v[0]) for k, v in law_terms(m, np.array([mu]), eps, A, A, exact=True).items()}
    six = t["d2"] + t["d4"] + t["d6"]
    assert abs(r.delta / six - 1) > 0.02
    assert r.delta == pytest.approx(six + t["d8"], rel=TOL)

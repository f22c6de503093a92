"""Coning drift: simulations against the closed-form small-amplitude laws derived in
sinscli.drift.laws, fitted orders, and the sweep config's refusals."""

import numpy as np
import pytest

from sinscli.drift import coning_drift, drift_slope
from sinscli.drift.laws import delta_law, has_law, leading_coefficient, small_amplitude_delta
from sinscli.integrators import REGISTRY, get_method

A = 1e-4        # rad: small enough that fourth-order amplitude terms are < 1e-4 relative
MU = 0.3
WITH_LAW = [n for n, m in REGISTRY.items() if has_law(m)]
ODD_POISSON = [n for n in WITH_LAW if n.startswith("poisson-picard-s") and n[-1] in "13"]


def test_every_method_has_a_law():
    assert WITH_LAW == list(REGISTRY)


@pytest.mark.parametrize("name", WITH_LAW)
@pytest.mark.parametrize("eps_deg", [90, 45, 0])
def test_drift_matches_closed_form_law(name, eps_deg):
    """Within 1 %, plus 0.15·A² for the terms of fourth order in amplitude that the law
    omits (largest for n = 2, whose −Φ³/6 defect gives up to 0.13·A² at ε = 0); the
    second-order cos ε terms are ~0.07 (n = 1), so a wrong one cannot hide in the slack."""
    m = get_method(name)
    eps = np.radians(eps_deg)
    r = coning_drift(m, A, A, 1.0, eps, MU, periods=40)
    law = small_amplitude_delta(m, MU, eps, A, A)
    assert abs(r.delta - law) <= 0.01 * abs(law) + 0.15 * A * A


@pytest.mark.parametrize("name", ODD_POISSON)
def test_odd_order_non_orthonormal_drift_at_zero_phase(name):
    """At ε = 0 the coning term vanishes; odd-n Poisson methods still drift through their
    symmetric defect (law term 4), which is what makes them peak at ε = 0. For n = 3 that
    defect is of fourth order in amplitude (the two-term law, :func:`delta_law`)."""
    m = get_method(name)
    a = 1e-2 if m.order == 3 else A   # the n = 3 term is itself of relative order a²
    r = coning_drift(m, a, a, 1.0, 0.0, MU, periods=40)
    law = delta_law(m, MU, 0.0, a, a)
    assert r.delta == pytest.approx(law, rel=0.01)


@pytest.mark.parametrize("name,order", [("bortz-2sample", 4), ("SAKS3h4", 4),
                                        ("bortz-opt-s3", 6), ("bortz-1sample", 2),
                                        ("poisson-picard-s2n2", 4)])
def test_fitted_order_from_slope(name, order):
    """δ(μ) slope on log–log axes equals the law's leading power."""
    m = get_method(name)
    mus = np.array([0.1, 0.2])
    d = [coning_drift(m, 1e-3, 1e-3, 1.0, np.pi / 2, mu, periods=8).delta for mu in mus]
    slope = np.log(abs(d[1] / d[0])) / np.log(2)
    assert leading_coefficient(m)[0] == order
    assert slope == pytest.approx(order, abs=0.1)


@pytest.mark.parametrize("name,order", [("poisson-rect", 2), ("poisson-trap", 2),
                                        ("poisson-heun", 2), ("poisson-rk4", 4),
                                        ("poisson-rk4-exact", 4), ("quat-rk4", 4)])
def test_rate_methods_order_is_their_nominal_order(name, order):
    """Rate-sample rules, by simulation alone: the drift at ε = 90° falls as μ^p with p
    the rule's order of accuracy (2 for rectangles: its first-order error is symmetric
    and only shows at ε ≠ 90°). Their laws are checked in
    test_drift_matches_closed_form_law."""
    m = get_method(name)
    d = [coning_drift(m, 1e-3, 1e-3, 1.0, np.pi / 2, mu, periods=8).delta for mu in (0.05, 0.1)]
    assert np.log2(d[1] / d[0]) == pytest.approx(order, abs=0.1)


def test_two_sample_law_leading_term_is_minus_one_sixtieth():
    # hand expansion of the law for k12 = 2/3: δ = −μ⁴/60 + O(μ⁶)
    n, k = leading_coefficient(get_method("bortz-2sample"))
    assert n == 4 and k == pytest.approx(-1 / 60, rel=1e-3)


def test_drift_slope_ignores_periodic_error():
    t = np.linspace(0, 10 * 2 * np.pi, 5001)
    slope, se = drift_slope(t, 1e-3 * np.sin(t) + 2e-7 * t, 2 * np.pi)
    assert slope == pytest.approx(2e-7, rel=1e-6)


@pytest.mark.parametrize("setting,msg", [
    ("methods=[nope]", "key 'methods': unknown method 'nope'"),
    ("mu.min=0", "key 'mu.min' must be > 0"),
    ("mu.min=-1", "key 'mu.min' must be > 0"),
    ("amplitude_deg=[60]", "key 'amplitude_deg' must be <= 45 (got 60)"),
    ("periods=0", "key 'periods' must be >= 1"),
])
def test_bad_sweep_config_refused_before_work(run, tmp_path, setting, msg):
    out = tmp_path / "s.parquet"
    r = run("sweep-coning", "-c", "configs/thesis/fig5.yaml", "--set", setting, "-o", out)
    assert r.exit_code == 1, r.output
    assert msg in r.output
    assert not out.exists()


def test_sweep_cli_writes_table_and_fits(run, tmp_path):
    from sinscli.io import read_table, read_yaml_artefact

    out = tmp_path / "s.parquet"
    r = run("sweep-coning", "-c", "configs/thesis/fig5.yaml", "--method", "bortz-2sample",
            "--set", "mu.points=7", "--set", "mu.min=0.01", "-o", out)
    assert r.exit_code == 0, r.output
    table = read_table(out)
    assert len(table.data) == 7 and table.meta["config"]["periods"] == 10
    fits = read_yaml_artefact(out.with_suffix(".fits.yaml"), "coning_fits")
    entry = fits["fits"]["bortz-2sample"][0]
    assert entry["N"] == pytest.approx(4, abs=0.05)
    assert entry["k"] == pytest.approx(-1 / 60, rel=0.02)


def test_saks3h4_law_leading_term_is_one_eightieth():
    # hand expansion with k = 57/80, 57/80, 33/80: 4 sin²(μ/2)[…] = 9/4 μ³ − 0.975 μ⁵,
    # ½(3μ − sin 3μ) = 9/4 μ³ − 1.0125 μ⁵, so δ = (3/80) μ⁵ / (3μ) = μ⁴/80
    n, k = leading_coefficient(get_method("SAKS3h4"))
    assert n == 4 and k == pytest.approx(1 / 80, rel=1e-3)

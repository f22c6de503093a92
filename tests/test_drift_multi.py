"""The multi-component drift law (sinscli.drift.laws_multi): its lattice against direct
evaluation of trigonometric polynomials, its one-component case against laws_fourth,
and its predictions against simulation of the exact MultiConing motion (cross terms,
sixth order at 0.2 rad, resonances, commensurate frequencies)."""

import math

import numpy as np
import pytest

from sinscli.advise.environment import Component
from sinscli.advise.checks import check_commensurate
from sinscli.advise.predict import component_drift_deg_h
from sinscli.advise.verify import simulate
from sinscli.drift import laws_multi as LM
from sinscli.drift.laws_fourth import thesis_terms
from sinscli.errors import ConfigError
from sinscli.integrators import REGISTRY, get_method


def comp(theta, phi, f_hz, eps):
    return Component(theta, phi, 2 * math.pi * f_hz, eps)


@pytest.mark.parametrize("K", [2, 3])
def test_lattice_mean_and_shift_are_exact_on_degree_four(K):
    # a random trigonometric polynomial with every harmonic |n|₁ ≤ 4: its mean is its
    # constant term and its shift by κ its value at φ + κ, evaluated directly
    lat = LM.lattice(K)
    s = LM.harmonics(K, 4)
    rng = np.random.default_rng(1)
    c = rng.normal(size=len(s)) + 1j * rng.normal(size=len(s))

    def f(phi):                                       # real part of Σ c_n e^{i n·φ}
        return (np.exp(1j * phi @ s.T) @ c).real
    x = f(lat.points)
    const = c[np.all(s == 0, axis=1)][0].real
    assert np.mean(x) == pytest.approx(const, abs=1e-13 * np.abs(c).sum())
    kappa = rng.uniform(0, 2 * np.pi, size=(2, K))
    got = LM._shift(np.stack([x, x]), lat, kappa, axis=1)
    want = np.stack([f(lat.points + k) for k in kappa])
    assert np.allclose(got, want, rtol=0, atol=1e-12 * np.abs(c).sum())
    # and q(φ + κ) − q(φ) = x − mean x for the solved q
    q = LM._solve(np.stack([x, x]), lat, kappa, axis=1)
    assert np.allclose(LM._shift(q, lat, kappa, axis=1) - q, x - const, atol=1e-11)


def test_one_component_is_laws_fourth_to_rounding():
    # the torus code at K = 1 against the single-phase normal form, every method
    w, th, ph, eps = 2 * math.pi * 10, 0.1, 0.07, 0.6
    mu = np.array([0.02, 0.1, 0.3, 0.5])
    for m in REGISTRY.values():
        if m.input == "analytic" or m.law is None:
            continue
        r = LM.multi_drift(m, [Component(th, ph, w, eps)], mu / w)
        for got, want in zip(r.terms / (th * ph * w), thesis_terms(m, mu, eps, th, ph)):
            # the rounding floor of δ: ~1e-16 of the data (laws_fourth docstring)
            assert np.allclose(got, want, rtol=1e-9, atol=1e-15), m.name


#: (components, rate Hz): 2 and 3 components at 0.05–0.2 rad, no resonance to order 4
CASES = {
    "2a": ([comp(0.1, 0.1, 10.0, 1.57), comp(0.05, 0.08, 37.3, 0.7)], 400.0),
    "2c": ([comp(0.11, 0.18, 6.2, 2.0), comp(0.14, 0.08, 15.6, 0.5)], 200.0),
    "3a": ([comp(0.1, 0.05, 3.1, 0.4), comp(0.05, 0.1, 11.7, 1.9),
            comp(0.08, 0.06, 29.3, -2.2)], 400.0),
}


@pytest.mark.parametrize("name", ["SAKS3h4", "bortz-2sample", "poisson-rk4",
                                  "poisson-picard-s3n2", "bortz-opt-s4"])
@pytest.mark.parametrize("case", list(CASES))
def test_law_against_simulation_of_the_exact_motion(name, case):
    m = get_method(name)
    cs, rate = CASES[case]
    law = LM.multi_drift(m, cs, [1 / rate])
    assert law.valid[0]
    sim = simulate(m, cs, rate)["drift_deg_h"]
    assert law.drift_deg_h[0] == pytest.approx(sim, rel=0.05)


def test_cross_term_where_the_sum_of_the_components_is_forty_times_off():
    # bortz-opt-s4 at 10.3 kHz, 1° at 12 Hz + 0.1°/0.05° at 85 Hz (tests/test_advise.py)
    m = get_method("bortz-opt-s4")
    d = math.pi / 180
    cs = [comp(d, d, 12.0, math.pi / 2), comp(0.1 * d, 0.05 * d, 85.0, 40 * d)]
    rate = 10255.0
    alone = sum(component_drift_deg_h(m, c, [rate])[0] for c in cs)
    sim = simulate(m, cs, rate)["drift_deg_h"]
    law = LM.multi_drift(m, cs, [1 / rate]).drift_deg_h[0]
    assert abs(sim) > 10 * abs(alone)
    assert law == pytest.approx(sim, rel=0.05)


def test_sixth_order_at_a_fifth_of_a_radian():
    # SAKS3h4, 0.2/0.15 rad at 6.2 Hz + 0.14/0.08 rad at 15.6 Hz, 200 Hz: the fourth-order
    # law misses by ~4 %, the sixth-order term takes most of it out
    m = get_method("SAKS3h4")
    cs = [comp(0.2, 0.15, 6.2, 0.3), comp(0.14, 0.08, 15.6, -1.2)]
    sim = simulate(m, cs, 200.0)["drift_deg_h"]
    four = LM.multi_drift(m, cs, [1 / 200.0]).drift_deg_h[0]
    six = LM.multi_drift(m, cs, [1 / 200.0], order=6).drift_deg_h[0]
    assert abs(six / sim - 1) < abs(four / sim - 1) / 5


def test_resonance_and_commensurate_frequencies_are_flagged():
    m = get_method("bortz-opt-s4")                     # span 4: T = 20 ms at 200 Hz
    # 3·19.3 Hz − 7.9 Hz = 50 Hz = 1/T: n = (0, −1, 3), n·κ = 2π
    cs = [comp(0.2, 0.1, 2.3, 1.0), comp(0.1, 0.2, 7.9, -0.6), comp(0.15, 0.15, 19.3, 2.5)]
    r = LM.multi_drift(m, cs, [1 / 200.0, 1 / 400.0])
    assert not r.valid[0] and r.valid[1]
    assert abs(abs(int(np.dot(r.resonance[0], [2.3, 7.9, 19.3]) * 0.02)) - 1) < 1e-9
    # ω2 = 3 ω1: commensurate, no phase-averaged law; advise refuses it by name
    cs = [comp(0.1, 0.1, 5.0, 0.3), comp(0.05, 0.05, 15.0, 1.0)]
    assert LM.commensurate([c.frequency for c in cs]) in ((3, -1), (-3, 1))
    assert not LM.multi_drift(m, cs, [1 / 400.0]).valid[0]
    with pytest.raises(ConfigError, match="commensurate"):
        check_commensurate(cs)

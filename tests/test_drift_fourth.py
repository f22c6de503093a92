"""The two-term drift law (second + fourth order in the amplitudes, sinscli.drift.laws,
sinscli.drift.laws_fourth) against simulation of the thesis motion at θ_m = φ_m = 0.1 rad
and of the classical cone, its second-order term against the closed-form law derived
independently, the transition words against the methods' own kernels, and a closed-form
coefficient derived with sympy."""

import math

import numpy as np
import pytest

from sinscli.drift import coning_drift, drift_slope
from sinscli.drift import laws_fourth as L4
from sinscli.drift.laws import delta_law, fourth_order_delta, small_amplitude_delta
from sinscli.drift.models import resolved
from sinscli.integrators import REGISTRY, get_method

A = 0.1
EPS_DEG = (0, 45, 90)
MUS = (0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5)
PERIODS = 20
FLOOR = 1e-12          # the sweeps' rounding floor (fit.floor)
TOL = 0.01

#: (ε in degrees, μ) where the two-term law misses the simulation by more than 1 % at
#: 0.1 rad, by reason, found by sweeping every method over EPS_DEG × MUS. "sixth": a term
#: of sixth order in the amplitudes (test_excluded_points_are_explained: the residual
#: δ − δ_law scales as a⁴, and the sixth-order term, laws_fourth to λ⁶, removes most of
#: it); these are where the method's second- and fourth-order terms are small — ε = 0 for
#: even-n Poisson Picard and SAKS4h4 at every μ, the optimal 3- and 4-sample sets and the
#: 4-sample Picard/polynomial sets at small μ, points near a zero of δ. "record":
#: first-order methods whose yaw error over the 20-period record is not small
#: (δ θ_m φ_m ω·20 periods ≳ 0.1 rad), so the measured slope depends on the record's
#: length (it moves by more than 0.5 % between 20 and 80 periods; the error's square, ∝ a⁴
#: in δ, mimics a sixth-order term, which does not remove it): not a property of the law.
EXCLUDED = {
    "poisson-rect": {"record": ((0, 0.5),)},
    "poisson-rk4-hold": {"sixth": ((0, 0.5),)},
    "poisson-picard-s1n1": {"record": ((0, 0.5),)},
    "poisson-picard-s1n4": {"sixth": ((0, 0.5),)},
    "poisson-picard-s2n1": {"record": ((0, 0.3), (0, 0.5), (45, 0.5))},
    "poisson-picard-s2n4": {"sixth": ((0, 0.05), (0, 0.1), (0, 0.2), (0, 0.3), (0, 0.5))},
    "poisson-picard-s3n1": {"record": ((0, 0.2), (0, 0.3), (0, 0.5), (45, 0.3), (45, 0.5))},
    "poisson-picard-s3n3": {"sixth": ((45, 0.2), (45, 0.3), (45, 0.5))},
    "poisson-picard-s3n4": {"sixth": ((0, 0.05), (0, 0.1), (0, 0.2), (0, 0.3), (0, 0.5))},
    "poisson-picard-s4n1": {"record": ((0, 0.2), (0, 0.3), (0, 0.5), (45, 0.2), (45, 0.3), (45, 0.5))},
    "poisson-picard-s4n2": {"record": ((90, 0.5),)},
    "poisson-picard-s4n3": {"sixth": ((0, 0.5), (45, 0.2), (45, 0.3), (45, 0.5))},
    "poisson-picard-s4n4": {"sixth": ((0, 0.02), (0, 0.05), (0, 0.1), (0, 0.2), (0, 0.3), (0, 0.5), (45, 0.02), (45, 0.05), (45, 0.1), (45, 0.2), (45, 0.3), (45, 0.5), (90, 0.01), (90, 0.02), (90, 0.05), (90, 0.1), (90, 0.2), (90, 0.3), (90, 0.5))},
    "poisson-picard-rate-s1n1": {"record": ((0, 0.5),)},
    "poisson-picard-rate-s2n1": {"record": ((0, 0.3), (0, 0.5), (45, 0.5))},
    "poisson-picard-rate-s2n4": {"sixth": ((0, 0.05), (0, 0.1), (0, 0.2), (0, 0.3), (0, 0.5))},
    "poisson-picard-rate-s3n1": {"record": ((0, 0.2), (0, 0.3), (0, 0.5), (45, 0.3), (45, 0.5))},
    "poisson-picard-rate-s3n3": {"sixth": ((45, 0.2), (45, 0.3), (45, 0.5))},
    "poisson-picard-rate-s3n4": {"sixth": ((0, 0.05), (0, 0.1), (0, 0.2), (0, 0.3))},
    "poisson-picard-rate-s4n1": {"record": ((0, 0.2), (0, 0.3), (0, 0.5), (45, 0.2), (45, 0.3), (45, 0.5))},
    "poisson-picard-rate-s4n2": {"record": ((90, 0.5),)},
    "poisson-picard-rate-s4n3": {"sixth": ((0, 0.5), (45, 0.2), (45, 0.3), (45, 0.5))},
    "poisson-picard-rate-s4n4": {"sixth": ((0, 0.02), (0, 0.05), (0, 0.1), (0, 0.2), (0, 0.3), (0, 0.5), (45, 0.02), (45, 0.05), (45, 0.1), (45, 0.2), (45, 0.3), (45, 0.5), (90, 0.01), (90, 0.02), (90, 0.05), (90, 0.1), (90, 0.2), (90, 0.3), (90, 0.5))},
    "bortz-opt-s3": {"sixth": ((45, 0.02), (45, 0.05), (45, 0.1), (45, 0.2), (45, 0.3), (90, 0.02), (90, 0.05), (90, 0.1), (90, 0.2), (90, 0.3))},
    "bortz-poly-s4": {"sixth": ((45, 0.02), (45, 0.05), (45, 0.1), (45, 0.2), (45, 0.3), (45, 0.5), (90, 0.02), (90, 0.05), (90, 0.1), (90, 0.2), (90, 0.3), (90, 0.5))},
    "bortz-opt-s4": {"sixth": ((45, 0.02), (45, 0.05), (45, 0.1), (45, 0.2), (45, 0.3), (90, 0.02), (90, 0.05), (90, 0.1), (90, 0.2), (90, 0.3))},
    "bortz-opt-s4-even": {"sixth": ((45, 0.02), (45, 0.05), (45, 0.1), (45, 0.2), (45, 0.3), (90, 0.02), (90, 0.05), (90, 0.1), (90, 0.2), (90, 0.3))},
    "quat-picard-s4n4": {"sixth": ((45, 0.05), (45, 0.1), (45, 0.2), (90, 0.05), (90, 0.1), (90, 0.2))},
}


def _excluded(name, eps_deg, mu):
    for reason, points in EXCLUDED.get(name, {}).items():
        if (eps_deg, mu) in points:
            return reason
    return None


@pytest.mark.parametrize("name", list(REGISTRY))
def test_second_order_term_is_the_closed_form_law(name):
    """The λ² term of the Floquet evaluation equals the closed-form second-order law of
    sinscli.drift.laws (two derivations: phase sums and gain vs chained jets)."""
    m = get_method(name)
    mu = np.array([0.02, 0.1, 0.3, 0.5])
    for eps in (0.0, 0.7, math.pi / 2):
        d2, _ = L4.thesis_terms(m, mu, eps, A, A)
        law = small_amplitude_delta(m, mu, eps)
        np.testing.assert_allclose(d2, law, rtol=1e-6, atol=1e-13)


@pytest.mark.parametrize("name", list(REGISTRY))
def test_words_reproduce_the_transition(name):
    """The words a method declares (its transition to degree 4) against its own kernel on
    the gyro data of the motion: equal up to the terms of degree ≥ 5 the law leaves out."""
    from sinscli.attitude import dcm_from_quat, dcm_from_rotvec
    from sinscli.drift.measure import gyro_for
    from sinscli.integrators.integrate import windows
    from sinscli.motion import ThesisConing

    m = get_method(name)
    a, mu, eps = 2e-3, 0.3, 0.4
    data = gyro_for(m, ThesisConing(a, a, 1.0, eps), mu, 8)
    v = data * mu if m.input == "analytic" else \
        windows(data, m) * (mu if m.input == "rate" else 1.0)
    exact = m.transition(v, mu)
    exact = {"quat": dcm_from_quat, "rotvec": dcm_from_rotvec}.get(m.output, np.asarray)(exact)
    k = np.arange(1, 6)                   # from the second update (a previous sample exists)
    phases = k * m.span * mu
    jet = L4.transition(m, L4.method_data(m, L4.ThesisMotionJet(a, a, eps), [mu], phases))
    np.testing.assert_allclose(jet.sum(axis=0)[0], exact[k], rtol=0, atol=1e-13)


def _sim(m, a, eps_deg, mu, periods=PERIODS):
    r = coning_drift(m, a, a, 1.0, math.radians(eps_deg), mu, periods=periods)
    return r, bool(resolved([r.delta], [r.drift], [r.drift_stderr], FLOOR)[0])


@pytest.mark.parametrize("name", list(REGISTRY))
def test_two_term_law_within_one_percent_at_a_tenth_of_a_radian(name):
    m = get_method(name)
    misses, listed_but_fine = [], []
    for e in EPS_DEG:
        law = delta_law(m, np.array(MUS), math.radians(e), A, A)
        for mu, lw in zip(MUS, law):
            r, ok = _sim(m, A, e, mu)
            if not ok:
                continue
            rel = abs(r.delta / lw - 1) if lw else math.inf
            reason = _excluded(name, e, mu)
            if reason is None and rel > TOL:
                misses.append(f"ε={e}° μ={mu}: δ={r.delta:.6g} law={lw:.6g} ratio={r.delta / lw:.5g}")
            if reason is not None and rel <= TOL:
                listed_but_fine.append((e, mu))
    assert not misses, "\n".join(misses)
    assert not listed_but_fine, f"excluded points that hold to 1 %: {listed_but_fine}"


@pytest.mark.parametrize("name", list(EXCLUDED))
def test_excluded_points_are_explained(name):
    """Each excluded point: "sixth" — the residual δ − δ_law at a = 0.1 over that at 0.05
    is 2⁴ = 16 (within 12…21), and adding the sixth-order term (laws_fourth.thesis_terms
    with order 6) cuts the miss at least threefold (records of 80 periods at μ ≥ 0.3, where
    κ = sμ is near a resonance 3κ or 4κ ≈ 2π and a short record does not sample the phases
    evenly); "record" — δ/δ_law moves by more than 0.5 % between 20 and 80 periods."""
    m = get_method(name)
    bad = []
    for reason, points in EXCLUDED[name].items():
        for e, mu in points:
            eps = math.radians(e)
            if reason == "sixth":
                periods = 80 if mu >= 0.3 else PERIODS
                sims = [_sim(m, a, e, mu, periods)[0].delta for a in (A, A / 2)]
                res = [d - float(delta_law(m, mu, eps, a, a)) for d, a in zip(sims, (A, A / 2))]
                d2, d4, d6 = (x[0] for x in L4.thesis_terms(m, [mu], eps, A, A, order=6))
                miss4, miss6 = abs(sims[0] / (d2 + d4) - 1), abs(sims[0] / (d2 + d4 + d6) - 1)
                if not 12 <= res[0] / res[1] <= 21:
                    bad.append(f"{e}° μ={mu}: residual ratio {res[0] / res[1]:.3g}")
                if not miss6 <= miss4 / 3:
                    bad.append(f"{e}° μ={mu}: sixth-order term leaves {miss6:.3g} of {miss4:.3g}")
            else:
                law = float(delta_law(m, mu, eps, A, A))
                r20, r80 = (_sim(m, A, e, mu, p)[0].delta / law for p in (20, 80))
                if abs(r20 - r80) <= 0.005:
                    bad.append(f"{e}° μ={mu}: record-length change {r20 - r80:.3g}")
    assert not bad, "\n".join(bad)


def test_the_sixth_order_term_resolves_saks4h4():
    """SAKS4h4 at 0.1 rad, ε = 90°, where the two-term law fails (a sixth-order term
    dominates): with the sixth-order term the law holds to 0.2 % at μ = 0.01, 0.05, 0.2
    (at μ = 0.1, next to the zero of δ, to 1.8 %: the eighth order)."""
    m = get_method("SAKS4h4")
    mus = (0.01, 0.05, 0.2)
    terms = L4.thesis_terms(m, np.array(mus), math.pi / 2, A, A, order=6)
    for i, mu in enumerate(mus):
        r, ok = _sim(m, A, 90, mu)
        assert ok
        assert r.delta == pytest.approx(sum(t[i] for t in terms), rel=2e-3)


CONE_METHODS = ("bortz-1sample", "bortz-2sample", "bortz-poly-s3", "bortz-opt-s3",
                "bortz-poly-s4", "bortz-opt-s4", "bortz-opt-s4-even")


def _cone_drift(m, half_angle, rate, h, periods=40):
    """Simulated drift (rad/s) about z of the error rotation C_computed C_trueᵀ."""
    from sinscli.integrators import integrate
    from sinscli.motion import ClassicalCone, gyro_samples

    motion = ClassicalCone(half_angle, rate)
    n = int(round(periods * motion.period_s / (h * m.span))) * m.span
    hist = integrate(gyro_samples(motion, h, n, "increment"), h, m, "increment",
                     initial_dcm=motion.dcm(0.0))
    err = hist.dcm @ np.swapaxes(motion.dcm(hist.t), -1, -2)
    return drift_slope(hist.t, 0.5 * (err[:, 1, 0] - err[:, 0, 1]), motion.period_s)[0]


@pytest.mark.parametrize("name", CONE_METHODS)
def test_classical_cone_one_degree_two_hertz_ten_ms(name):
    from sinscli.drift.laws import cone_drift_law

    m = get_method(name)
    a, rate, h = math.radians(1.0), 2 * math.pi * 2.0, 0.01
    _, law = cone_drift_law(m, a, rate, h)
    sim = _cone_drift(m, a, rate, h)
    assert sim == pytest.approx(law[0], rel=TOL)


def test_the_two_four_sample_sets_differ_by_their_fourth_order_terms():
    """Same second-order law, drifts 35 % apart on the 1° cone: the fourth-order terms
    (which dominate there) say so, within 1 % of the simulated ratio."""
    a, rate, h = math.radians(1.0), 2 * math.pi * 2.0, 0.01
    laws = [L4.cone_terms(get_method(n), a, rate, h) for n in ("bortz-opt-s4", "bortz-opt-s4-even")]
    assert laws[0][0][0] == pytest.approx(laws[1][0][0], rel=1e-6)
    sims = [_cone_drift(get_method(n), a, rate, h) for n in ("bortz-opt-s4", "bortz-opt-s4-even")]
    two_term = [d2[0] + d4[0] for d2, d4 in laws]
    assert sims[1] / sims[0] == pytest.approx(0.65, abs=0.02)
    assert two_term[1] / two_term[0] == pytest.approx(sims[1] / sims[0], rel=TOL)


def test_sympy_fourth_order_coefficient_of_three_approximations_at_zero_phase():
    """Poisson Picard with n = 3 keeps a symmetric defect S = −Φ⁴/24 per update (from
    AᵀA = I − Φ⁴/12 for A = Σ_{k≤3} Φ^k/k!), read in the yaw as −S₀₁; at ε = 0 its
    mean is the whole fourth-order drift. With the exact first-order increment over the
    update Φ = 2 sin(κ/2) (θ_m cos ψ, φ_m cos ψ, 0), sympy gives the closed form
    δ₄ = −(θ_m² + φ_m²) sin⁴(κ/2) / (4κ); the Floquet evaluation must agree for every s."""
    sp = pytest.importorskip("sympy")
    th, ph, kap, psi, lam = sp.symbols("theta phi kappa psi lambda", positive=True)
    f = 2 * sp.sin(kap / 2)
    v = lam * sp.Matrix([th * f * sp.cos(psi), ph * f * sp.cos(psi), 0])
    W = sp.Matrix([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    A3 = sp.eye(3) + W + W ** 2 / 2 + W ** 3 / 6
    defect = (A3.T * A3 - sp.eye(3)).applyfunc(sp.expand)
    # symmetric part per update, its term of degree 4 in the amplitudes
    S01 = sp.Rational(1, 2) * sp.expand(defect[0, 1]).coeff(lam, 4)
    mean = sp.integrate(sp.expand(S01), (psi, 0, 2 * sp.pi)) / (2 * sp.pi)
    delta4 = sp.simplify(-mean / (kap * th * ph))
    closed = -(th ** 2 + ph ** 2) * sp.sin(kap / 2) ** 4 / (4 * kap)
    assert sp.simplify(delta4 - closed) == 0
    value = sp.lambdify((th, ph, kap), closed)
    for s in (1, 2, 3, 4):
        m = get_method(f"poisson-picard-s{s}n3")
        for mu in (0.05, 0.2, 0.5):
            for t, p in ((0.1, 0.1), (0.1, 0.03)):
                assert fourth_order_delta(m, mu, 0.0, t, p) == pytest.approx(
                    value(t, p, s * mu), rel=1e-7)


def test_model13_series_of_the_law_for_saks3h4():
    """The law's series at small amplitude is the hand expansion of the second-order law,
    δ = μ⁴/80 − (13/1680) μ⁶ + … (configs/thesis/README.md); at 1° the fourth-order terms
    move k and g by −(3/8)a² of themselves (derived by the series fit, checked here
    against the two-term law at μ = 0.05, where the third term is 1e-6 relative)."""
    from sinscli.drift.laws_model13 import implied_model13

    m = get_method("SAKS3h4")
    a = math.radians(1.0)
    s = implied_model13(m, math.pi / 2, a, a)
    assert s["N"] == 4
    assert s["k2"] == pytest.approx(1 / 80, rel=1e-8)
    assert s["g2"] == pytest.approx(-13 / 1680, rel=1e-6)
    mu = 0.05
    assert float(delta_law(m, mu, math.pi / 2, a, a)) == pytest.approx(
        s["k"] * mu ** 4 + s["g"] * mu ** 6, rel=1e-5)
    assert s["g"] - s["g2"] == pytest.approx(-0.375 * a * a * s["g2"], rel=1e-3)


TOY_FILE = '''
"""A toy family: A = I + V + V²/2 + V³/6 per increment (exp truncated after the cube)."""
import numpy as np
from sinscli.attitude import skew
from sinscli.integrators.method import Method, SecondOrderForm
from sinscli.integrators.registry import register


def _transition(v, h):
    w = skew(v[:, 0])
    return np.eye(3) + w + 0.5 * w @ w + w @ w @ w / 6.0


register(Method(name="toy-expm3", equation="poisson", input="increment", span=1, nodes=(0,),
                order=3, order_means="approximations", output="dcm",
                description="Toy: exp([Δθ×]) to third order.", transition=_transition,
                law=SecondOrderForm(tau=(0.5,), alpha=(1.0,), gamma=[[0.5]],
                                    cubic=[[[1 / 6]]], data="increment",
                                    symmetric_defect=True)))
'''


def test_a_method_declared_in_one_file_gets_its_fourth_order_law(tmp_path):
    """The fourth-order law of a new method follows from the words it declares: a toy
    with A = Σ_{k≤3} V^k/k! has the law of Picard s1n3 (the same transition), and at
    ε = 0, where its whole drift is of fourth order (the cubic word's symmetric defect),
    the law matches its simulation at 0.1 rad."""
    import sys
    import textwrap

    from sinscli.integrators import load_methods, methods
    from sinscli.integrators import registry as reg

    (tmp_path / "toy_fourth.py").write_text(textwrap.dedent(TOY_FILE))
    methods.__path__.append(str(tmp_path))
    try:
        load_methods()
        toy = get_method("toy-expm3")
        mu = np.array([0.05, 0.2, 0.5])
        for eps in (0.0, 0.8):
            np.testing.assert_allclose(delta_law(toy, mu, eps, A, A),
                                       delta_law(get_method("poisson-picard-s1n3"), mu, eps, A, A),
                                       rtol=1e-10)
        assert small_amplitude_delta(toy, 0.2, 0.0) == pytest.approx(0.0, abs=1e-15)
        r = coning_drift(toy, A, A, 1.0, 0.0, 0.2, periods=PERIODS)
        assert r.delta == pytest.approx(float(delta_law(toy, 0.2, 0.0, A, A)), rel=TOL)
    finally:
        methods.__path__.remove(str(tmp_path))
        REGISTRY.pop("toy-expm3", None)
        reg._LOADED.discard("sinscli.integrators.methods.toy_fourth")
        sys.modules.pop("sinscli.integrators.methods.toy_fourth", None)


@pytest.mark.parametrize("name,cases", [
    ("poisson-picard-s2n2", ((0.1, 0.05, 45), (0.05, 0.12, 90), (0.12, 0.06, 0))),
    ("poisson-picard-s1n3", ((0.1, 0.05, 45), (0.05, 0.12, 90), (0.12, 0.06, 0))),
    ("poisson-picard-rate-s3n2", ((0.1, 0.05, 45), (0.05, 0.12, 90), (0.12, 0.06, 0))),
    ("SAKS3h4", ((0.1, 0.05, 45), (0.05, 0.12, 90))),
    ("bortz-2sample", ((0.1, 0.05, 45), (0.05, 0.12, 90))),
    ("bortz-picard-s3n4", ((0.1, 0.05, 45), (0.05, 0.12, 90))),
    ("quat-rk4", ((0.1, 0.05, 45), (0.05, 0.12, 90))),
])
def test_two_term_law_with_unequal_amplitudes(name, cases):
    """θ_m ≠ φ_m: the fourth-order terms are not a function of θ_m φ_m alone (for n = 2
    the second-order law is off by factors of −2 to −90 here, the two-term law by < 1 %)."""
    m = get_method(name)
    for th, ph, e in cases:
        for mu in (0.05, 0.2):
            r = coning_drift(m, th, ph, 1.0, math.radians(e), mu, periods=PERIODS)
            assert r.delta == pytest.approx(float(delta_law(m, mu, math.radians(e), th, ph)),
                                            rel=TOL), (th, ph, e, mu)


def _sympy_words(sp, letters, terms):
    """{word: Fraction} of an expanded sympy expression in noncommutative letters at x = 1."""
    from fractions import Fraction

    out = {}
    for term in sp.Add.make_args(sp.expand(terms)):
        c, nc = term.args_cnc()
        coef = sp.Mul(*c).subs("x", 1)
        word = []
        for f in nc:
            base, exp = f.as_base_exp()
            word += [letters.index(base)] * int(exp)
        out[tuple(word)] = out.get(tuple(word), 0) + Fraction(str(coef))
    return out


def _integral(sp, expr, x):
    """∫₀ˣ of a polynomial in x with noncommutative coefficients, term by term."""
    total = 0
    for term in sp.Add.make_args(sp.expand(expr)):
        c, nc = term.args_cnc()
        cpart = sp.Mul(*c)
        k = sp.degree(cpart, x) if cpart.has(x) else 0
        total += cpart / x ** k * x ** (k + 1) / (k + 1) * sp.Mul(*nc)
    return total


@pytest.mark.parametrize("s", [2, 3])
def test_sympy_words_of_picard_and_bortz(s):
    """The words the registry declares, against Picard's iterations carried out by sympy
    on noncommutative letters: X' = X W (Poisson, quaternion) and the Bortz equation
    φ' = W + ½[φ, W] + (1/12)[φ, [φ, W]] graded as the kernel grades it."""
    sp = pytest.importorskip("sympy")
    from sinscli.integrators import polynomial as poly
    from sinscli.integrators.picard import bortz_picard_words, picard_words

    x = sp.Symbol("x")
    V = sp.symbols(f"V0:{s}", commutative=False)
    fit = poly.increment_fit(s)
    W = sum(x ** m * sum(sp.Rational(fit[m][i].numerator, fit[m][i].denominator) * V[i]
                         for i in range(s)) for m in range(s))
    # linear equation: P_j = ∫ P_{j−1} W
    P, linear = sp.Integer(1), []
    for _ in range(4):
        P = _integral(sp, P * W, x)
        linear.append(_sympy_words(sp, list(V), P))
    ours = picard_words(fit, 4)
    # a word is a sum of float products of O(1) coefficients (words up to 1.4): its rounding
    # is in ulps of 1, not of itself (s = 3: 8.3e-17 seen on a word of -0.027)
    tol = 4 * np.spacing(1.0)
    for r in range(4):
        for word, value in linear[r].items():
            assert ours[r][word] == pytest.approx(float(value), rel=1e-15, abs=tol), word

    def c(a, b):
        return sp.expand(a * b - b * a)
    p1 = _integral(sp, W, x)
    p2 = _integral(sp, c(p1, W) / 2, x)
    p3 = _integral(sp, c(p2, W) / 2 + c(p1, c(p1, W)) / 12, x)
    p4 = _integral(sp, c(p3, W) / 2 + (c(p1, c(p2, W)) + c(p2, c(p1, W))) / 12, x)
    lie = bortz_picard_words(fit, 4)
    for r, p in enumerate((p1, p2, p3, p4)):
        words = _sympy_words(sp, list(V), p)
        for idx in np.ndindex(*lie[r].shape):
            assert lie[r][idx] == pytest.approx(float(words.get(idx, 0)), rel=1e-15, abs=tol), idx


@pytest.mark.parametrize("sa,sb", [((5, 3, 3), (5, 4, 7, 3, 3)), ((3, 10, 1, 16, 3, 3),
                                                                  (5, 1, 4, 16, 3, 3)),
                                   ((5, 2, 3, 3), (2, 2, 3, 3))])
def test_compiled_matrix_cauchy_product_is_the_pairwise_one(sa, sb):
    """jets.matmul (the compiled loop) against Σ_{i+j=r} a_i @ b_j by numpy, pair by pair,
    for operands of different axes and orders (leading zero coefficients included)."""
    from sinscli.drift import jets

    rng = np.random.default_rng(3)
    a, b = rng.standard_normal(sa), rng.standard_normal(sb)
    a[0] = 0.0
    got = jets.matmul(a, b)
    want = np.zeros_like(got)
    for i in range(len(a)):
        for j in range(len(b)):
            if i + j < len(a):
                want[i + j] += np.matmul(a[i], b[j])
    assert np.allclose(got, want, rtol=0, atol=8 * np.finfo(float).eps * np.abs(want).max())

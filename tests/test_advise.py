"""sinscli advise: the drift formula, the multi-component truth and its additivity, the
advice and its Pareto front, the coning estimate from a record, Fig. 7's question, and
random environments (slow) — every prediction checked by simulation on exact motion."""

import math

import numpy as np
import pytest
from click.testing import CliRunner

from sinscli.advise.advice import advise, frequency_limit, pareto_front
from sinscli.advise.costs import load_costs
from sinscli.advise.environment import Component, environment_from_dict
from sinscli.advise.predict import component_drift_deg_h
from sinscli.advise.record import components_from_rates
from sinscli.advise.verify import simulate
from sinscli.cli.main import cli
from sinscli.drift.laws_multi import multi_drift
from sinscli.drift.measure import coning_drift
from sinscli.integrators import get_method
from sinscli.motion import MultiConing, ThesisConing, gyro_samples

DEG = math.pi / 180


def comp(theta, phi, f_hz, eps):
    return Component(theta, phi, 2 * math.pi * f_hz, eps)


def test_one_component_multiconing_is_the_thesis_coning():
    a = MultiConing((0.1,), (0.07,), (3.0,), (0.6,))
    b = ThesisConing(0.1, 0.07, 3.0, 0.6)
    t = np.linspace(0, 5, 101)
    assert np.allclose(a.dcm(t), b.dcm(t), atol=1e-15)
    assert np.allclose(a.rate(t), b.rate(t), atol=1e-14)
    assert np.allclose(a.increments(t[:-1], t[1:]), b.increments(t[:-1], t[1:]), atol=1e-15)


def test_multiconing_rate_is_the_derivative_of_its_attitude():
    # Cᵀ dC/dt = [w×] by central differences, for a sum of three components
    m = MultiConing((0.1, 0.03, 0.2), (0.05, 0.1, 0.02), (2.0, 17.0, 41.0), (1.0, -0.4, 2.0))
    t = np.linspace(0.1, 2, 40)
    d = 1e-6
    dc = (m.dcm(t + d) - m.dcm(t - d)) / (2 * d)
    w = np.einsum("nji,njk->nik", m.dcm(t), dc)
    got = np.stack([w[:, 2, 1], w[:, 0, 2], w[:, 1, 0]], axis=1)
    assert np.allclose(got, m.rate(t), rtol=0, atol=1e-7 * np.abs(m.rate(t)).max())
    from scipy.integrate import quad

    inc = m.increments(t[:-1], t[1:])            # against adaptive quadrature of the rate
    ref = [[quad(lambda s: m.rate(np.array([s]))[0, k], a, b, epsabs=1e-14, epsrel=1e-14)[0]
            for k in range(3)] for a, b in zip(t[:-1:4], t[1::4])]
    assert np.allclose(inc[::4], ref, rtol=0, atol=1e-13)


def test_degrees_per_hour_from_delta_is_the_sweep_measurement():
    # D = δ θφω (rad/s) from measure.py; the law's δ against a simulated drift
    m = get_method("SAKS3h4")
    c = comp(1 * DEG, 1 * DEG, 10.0, math.pi / 2)
    r = coning_drift(m, c.theta, c.phi, c.frequency, c.epsilon, 1 / 200, 20)
    measured = math.degrees(r.drift) * 3600
    assert component_drift_deg_h(m, c, [200.0])[0] == pytest.approx(measured, rel=1e-3)
    assert measured == pytest.approx(1.296e6 * r.delta * c.theta * c.phi * 10.0, rel=1e-12)


@pytest.mark.parametrize("name", ["SAKS3h4", "bortz-2sample", "poisson-rk4"])
def test_two_components_drift_is_the_sum_of_their_drifts(name):
    m = get_method(name)
    c1, c2 = comp(1 * DEG, 1 * DEG, 10.0, math.pi / 2), comp(0.05, 0.08, 37.3, 0.7)
    rate = 400.0
    both = simulate(m, [c1, c2], rate)["drift_deg_h"]
    alone = sum(simulate(m, [c], rate)["drift_deg_h"] for c in (c1, c2))
    law = sum(component_drift_deg_h(m, c, [rate])[0] for c in (c1, c2))
    assert both == pytest.approx(alone, rel=2e-3)
    assert both == pytest.approx(law, rel=5e-3)


def _env(**kw):
    raw = {"components": [{"theta_deg": 1.0, "phi_deg": 1.0, "frequency_hz": 12.0,
                           "epsilon_deg": 90},
                          {"theta_deg": 0.1, "phi_deg": 0.05, "frequency_hz": 85.0,
                           "epsilon_deg": 40}],
           "budget_deg_h": 1e-2, "rates_hz": [200, 400, 1000, 2000, 4000]}
    raw.update(kw)
    return environment_from_dict(raw)


def test_advice_is_the_cheapest_option_within_budget_and_the_front_is_a_front():
    adv = advise(_env(), load_costs())
    o = adv.options
    assert adv.best is not None and adv.best["bound_deg_h"] <= adv.budget_deg_h
    assert adv.best["core_pct"] == pytest.approx(o[o["meets"]]["core_pct"].min())
    p = adv.pareto
    assert np.all(np.diff(p["core_pct"]) >= 0) and np.all(np.diff(p["bound_deg_h"]) < 0)
    for _, r in o[o["in_range"]].iterrows():    # nothing in range beats a front point on both
        beats = (p["core_pct"] >= r["core_pct"]) & (p["bound_deg_h"] > r["bound_deg_h"])
        strictly = beats & ((p["core_pct"] > r["core_pct"]) | (p["bound_deg_h"] > r["bound_deg_h"]))
        assert not np.any(strictly & (p["core_pct"] > r["core_pct"]))
    assert len(pareto_front(o)) == len(p)
    # the bound is (1 + tol)(Σ|D_k| + |X|): the components' laws and the cross term X,
    # the whole motion's law less their sum, each with its sixth-order term
    m = get_method(adv.best["method"])
    cs, r = _env().components, adv.best["rate_hz"]
    d = [multi_drift(m, [c], [1 / r], order=6).drift_deg_h[0] for c in cs]
    x = multi_drift(m, cs, [1 / r], order=6).drift_deg_h[0] - sum(d)
    if not adv.best["compensated"]:
        assert adv.best["bound_deg_h"] == pytest.approx(1.05 * (sum(map(abs, d)) + abs(x)),
                                                        rel=1e-9)


def test_no_method_meets_the_budget_the_rate_needed_is_solved_from_the_law():
    env = environment_from_dict({"components": [{"theta_deg": 1.0, "phi_deg": 1.0,
                                                 "frequency_hz": 12.0}],
                                 "budget_deg_h": 1e-9, "rates_hz": [100, 200],
                                 "methods": ["SAKS3h4", "bortz-opt-s4"]})
    adv = advise(env, load_costs(), compensation=False)
    assert adv.best is None and adv.needed is not None and len(adv.needed)
    n = adv.needed.iloc[0]
    m = get_method(n["method"])

    def bound(r):
        return 1.05 * sum(abs(component_drift_deg_h(m, c, [r])[0]) for c in env.components)
    assert bound(n["rate_hz"]) <= 1e-9 < bound(0.99 * n["rate_hz"])
    # and a simulation at that rate meets it
    s = simulate(m, env.components, n["rate_hz"], periods=10)
    assert abs(s["drift_deg_h"]) <= 1e-9


def test_fourth_order_cross_term_between_components_is_not_in_the_laws():
    # A known limit of D = Σ D_k: bortz-opt-s4 at 10.3 kHz, 1° at 12 Hz + 0.1°/0.05° at
    # 85 Hz drifts 3.8e-8 °/h where the components' laws sum to 9.5e-10 (each component
    # alone matches its law). The excess scales as (a₁ a₂)²: a fourth-order cross term.
    m = get_method("bortz-opt-s4")

    def excess(a1, a2):
        cs = [comp(a1 * DEG, a1 * DEG, 12.0, math.pi / 2),
              comp(0.1 * a2 * DEG, 0.05 * a2 * DEG, 85.0, 40 * DEG)]
        law = sum(component_drift_deg_h(m, c, [10255.0])[0] for c in cs)
        return simulate(m, cs, 10255.0)["drift_deg_h"] - law, law
    e11, law = excess(1, 1)
    assert e11 > 10 * law
    assert excess(0.5, 1)[0] == pytest.approx(e11 / 4, rel=0.05)
    assert excess(1, 0.5)[0] == pytest.approx(e11 / 4, rel=0.05)


def test_components_estimated_from_the_gyros_of_a_two_component_motion():
    truth = [comp(0.02, 0.03, 7.0, 1.1), comp(0.004, 0.002, 31.0, -0.5)]
    m = MultiConing(*zip(*[(c.theta, c.phi, c.frequency, c.epsilon) for c in truth]))
    h = 1e-3
    inc = gyro_samples(m, h, 20000, "increment")
    found, ests = components_from_rates(np.arange(1, 20001) * h, inc / h, "increment", h)
    assert len(found) == 2
    for f, c in zip(found, truth):
        assert f.frequency == pytest.approx(c.frequency, rel=1e-4)
        assert f.theta == pytest.approx(c.theta, rel=2e-2)
        assert f.phi == pytest.approx(c.phi, rel=2e-2)
        assert f.epsilon == pytest.approx(c.epsilon, abs=2e-2)


def test_fig7_question_answered_and_checked_by_simulation():
    # SAKS3h4 at 200 Hz, 1°, ε = 90°, budget 1e-3 °/h: the law's limit, then simulation
    m = get_method("SAKS3h4")
    c = comp(1 * DEG, 1 * DEG, 1.0, math.pi / 2)
    f = frequency_limit(m, c, 200.0, 1e-3, 0.0)
    assert 2.5 < f < 3.3                          # configs/thesis/README.md: 1e-3 at 2.9 Hz
    below = simulate(m, [comp(1 * DEG, 1 * DEG, 0.97 * f, math.pi / 2)], 200.0)
    above = simulate(m, [comp(1 * DEG, 1 * DEG, 1.03 * f, math.pi / 2)], 200.0)
    assert abs(below["drift_deg_h"]) < 1e-3 < abs(above["drift_deg_h"])
    # at 60 Hz: the advised method and rate meet it in simulation
    env = environment_from_dict({"components": [{"theta_deg": 1, "phi_deg": 1,
                                                 "frequency_hz": 60, "epsilon_deg": 90}],
                                 "budget_deg_h": 1e-3,
                                 "rates_hz": [200, 400, 800, 1000, 1600, 2000, 3200, 4000]})
    adv = advise(env, load_costs())
    b = adv.best
    s = simulate(get_method(b["method"]), env.components, b["rate_hz"], b["compensated"])
    assert abs(s["drift_deg_h"]) <= 1e-3
    assert s["drift_deg_h"] == pytest.approx(b["drift_deg_h"], rel=0.05) or b["compensated"]


def test_compensation_advised_where_only_it_meets_the_budget_and_checked_by_simulation():
    """SAKS3h4 at 200 Hz on 1° at 10 Hz plus 0.2°/0.1° at 17 Hz: the budget between the
    compensated and the uncompensated bound; compensation is advised, the compensated
    simulation meets the budget and equals the prediction (what is left: the weak
    component and the cross term) to 1 %, the uncompensated one does not meet it."""
    raw = {"components": [{"theta_deg": 1, "phi_deg": 1, "frequency_hz": 10, "epsilon_deg": 90},
                          {"theta_deg": 0.2, "phi_deg": 0.1, "frequency_hz": 17.0,
                           "epsilon_deg": 40}],
           "budget_deg_h": 1.0, "rates_hz": [200], "methods": ["SAKS3h4"]}
    o = advise(environment_from_dict(raw), load_costs()).options.set_index("compensated")
    raw["budget_deg_h"] = float(np.sqrt(o.loc[False, "bound_deg_h"] * o.loc[True, "bound_deg_h"]))
    env = environment_from_dict(raw)
    b = advise(env, load_costs()).best
    assert b is not None and b["compensated"]
    m = get_method(b["method"])
    comp = simulate(m, env.components, 200.0, compensated=True)["drift_deg_h"]
    plain = simulate(m, env.components, 200.0)["drift_deg_h"]
    assert abs(comp) <= env.budget_deg_h < abs(plain)
    assert comp == pytest.approx(b["drift_deg_h"], rel=0.01)


def test_psd_environment_is_its_bands_as_coning_and_its_advice_holds_in_simulation():
    """Two triangular peaks of the rate PSD (deg²/s²/Hz): a triangle of height S and base
    b holds σ² = S b / 2, a sinusoid of rate amplitude A = θ ω holds A²/2, so the peak
    S = (θ ω)² / b at 12 Hz (b = 1 Hz) is θ = 1°, and at 40 Hz 0.3°."""
    from sinscli.advise.environment import load_environment
    from sinscli.advise.session import verify

    w12, w40 = 2 * math.pi * 12, 2 * math.pi * 40
    assert 5685 == pytest.approx((1 * w12) ** 2, rel=1e-3)          # the example's peaks
    assert 5685 == pytest.approx((0.3 * w40) ** 2, rel=1e-3)
    env = load_environment("configs/advise/psd_example.yaml")
    (a, b) = env.components
    s = 5685 * DEG ** 2                     # the exact amplitudes of the file's peaks
    assert (a.frequency_hz, b.frequency_hz) == (pytest.approx(12, rel=1e-12),
                                                pytest.approx(40, rel=1e-12))
    assert a.theta == pytest.approx(math.sqrt(s) / w12, rel=1e-9) == a.phi
    assert b.theta == pytest.approx(math.sqrt(s) / w40, rel=1e-9) == b.phi
    assert a.epsilon == pytest.approx(math.pi / 2)
    adv = advise(env, load_costs())
    (c,) = verify(adv, env)
    assert abs(c["simulated_deg_h"]) <= env.budget_deg_h
    assert c["simulated_deg_h"] == pytest.approx(c["predicted_deg_h"], rel=0.05)


def test_cli_advise_writes_its_outputs_and_names_a_bad_key(tmp_path):
    env = tmp_path / "env.yaml"
    env.write_text("components:\n  - {theta_deg: 1, phi_deg: 1, frequency_hz: 20}\n"
                   "budget_deg_h: 0.01\nrates_hz: [400, 1000]\n")
    r = CliRunner().invoke(cli, ["advise", "-e", str(env), "-o", str(tmp_path / "a.yaml"),
                                 "--table", str(tmp_path / "a.parquet"),
                                 "--figure", str(tmp_path / "a.png")])
    assert r.exit_code == 0, r.output
    assert "advice:" in r.output
    from sinscli.io.parquet import read_table
    from sinscli.io.yaml_io import read_yaml_artefact

    doc = read_yaml_artefact(tmp_path / "a.yaml", "advise")
    t = read_table(tmp_path / "a.parquet", "advise_options").data
    assert doc["best"]["method"] in set(t["method"]) and t["pareto"].sum() == len(doc["pareto"])
    assert (tmp_path / "a.png").stat().st_size > 10000
    env.write_text("components:\n  - {theta_deg: 1, phi_deg: 1, frequncy_hz: 20}\n"
                   "budget_deg_h: 0.01\nrates_hz: [400]\n")
    r = CliRunner().invoke(cli, ["advise", "-e", str(env)])
    assert r.exit_code == 1
    line = r.output.strip().splitlines()[-1]
    assert str(env) in line and "components[0].frequncy_hz" in line


def test_cli_advise_names_a_wrong_extension_and_writes_all_or_none(tmp_path, monkeypatch):
    env = tmp_path / "env.yaml"
    env.write_text("components:\n  - {theta_deg: 1, phi_deg: 1, frequency_hz: 20}\n"
                   "budget_deg_h: 0.01\nrates_hz: [400, 1000]\n")
    out = [tmp_path / "a.yaml", tmp_path / "a.parquet"]
    r = CliRunner().invoke(cli, ["advise", "-e", str(env), "-o", str(out[0]), "--table",
                                 str(out[1]), "--figure", str(tmp_path / "a.xyz")])
    assert r.exit_code == 2 and "'--figure'" in r.output and ".png, .svg, .pdf" in r.output
    import sinscli.advise.report as rep

    def broken(*a, **k):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(rep, "write_parquet", broken)     # the second file fails: neither
    r = CliRunner().invoke(cli, ["advise", "-e", str(env), "-o", str(out[0]), "--table",
                                 str(out[1])])
    assert r.exit_code != 0 and not any(p.exists() for p in out)
    assert sorted(x.name for x in tmp_path.iterdir()) == ["env.yaml"]


@pytest.mark.parametrize("text,args,code,words", [
    ("budget_deg_h: 0.01\nbudget_deg_h: 1000\n", [], 1, "'budget_deg_h' given twice"),
    ("budget_deg_h: 0.01\n", ["--budget-deg-h", "0"], 2, "'--budget-deg-h'"),
    ("budget_deg_h: 0.01\n", ["--budget-deg-h", "nan"], 2, "'--budget-deg-h'"),
    ("budget_deg_h: 0.01\n", ["--budget-deg-h", "inf"], 2, "'--budget-deg-h'"),
    ("budget_deg_h: 0.01\n", ["--rates-hz", "inf"], 2, "'--rates-hz'"),
    ("budget_deg_h: 0.01\n", ["--rates-hz", "10,20"], 1, "option '--rates-hz': every rate"),
    ("budget_deg_h: 0.01\nmethods: []\n", [], 1, "key 'methods': no method"),
    ("budget_deg_h: 0.01\nmethods: [rk99]\n", [], 1, "env.yaml: key 'methods': unknown"),
    ("budget_deg_h: 0.01\n", ["--frequency-limit", "poisson-rk4-exact"], 1,
     "option '--frequency-limit': 'poisson-rk4-exact' needs the analytic rate"),
])
def test_cli_advise_refuses_bad_input_by_name(tmp_path, text, args, code, words):
    env = tmp_path / "env.yaml"
    env.write_text("components:\n  - {theta_deg: 1, phi_deg: 1, frequency_hz: 20}\n"
                   "rates_hz: [400, 1000]\n" + text)
    r = CliRunner().invoke(cli, ["advise", "-e", str(env), "-o", str(tmp_path / "a.yaml")]
                           + args)
    assert r.exit_code == code, r.output
    assert words in r.output and "internal error" not in r.output
    assert not (tmp_path / "a.yaml").exists()


def test_cli_advise_does_not_overwrite_the_environments_cost_table(tmp_path):
    import shutil

    shutil.copy("configs/advise/costs.yaml", tmp_path / "costs.yaml")
    env = tmp_path / "env.yaml"
    env.write_text("components:\n  - {theta_deg: 1, phi_deg: 1, frequency_hz: 20}\n"
                   "rates_hz: [400, 1000]\nbudget_deg_h: 0.01\ncosts: costs.yaml\n")
    before = (tmp_path / "costs.yaml").read_bytes()
    r = CliRunner().invoke(cli, ["advise", "-e", str(env), "-o", str(tmp_path / "costs.yaml"),
                                 "--force"])
    assert r.exit_code == 1 and "the same file as the input" in r.output, r.output
    assert (tmp_path / "costs.yaml").read_bytes() == before


def test_amplitudes_past_the_checked_range_are_refused_by_key():
    from sinscli.errors import ConfigError

    raw = {"components": [{"theta_deg": 30, "phi_deg": 30, "frequency_hz": 12}],
           "budget_deg_h": 0.01, "rates_hz": [1000]}
    with pytest.raises(ConfigError, match=r"components\[0\]\.theta_deg' must be <= 11\.459"):
        environment_from_dict(raw)


def test_a_psd_line_is_one_band_wherever_it_lies():
    # one triangle 11–13 Hz: one component at 12 Hz holding all its power, however the
    # grid extends either side (a fixed log split would cut it at 11.45 Hz in two)
    for lo, hi in ((5, 60), (1, 40), (11, 13)):
        raw = {"psd": {"frequency_hz": sorted({lo, 11, 12, 13, hi}),
                       "x": [5685 if f == 12 else 0 for f in sorted({lo, 11, 12, 13, hi})],
                       "y": [5685 if f == 12 else 0 for f in sorted({lo, 11, 12, 13, hi})],
                       "units": "deg^2/s^2/Hz"},
               "budget_deg_h": 0.01, "rates_hz": [1000]}
        (c,) = environment_from_dict(raw).components
        assert c.frequency_hz == pytest.approx(12.0, rel=1e-12)
        assert c.theta == pytest.approx(math.sqrt(2 * 5685 * DEG ** 2) / (2 * math.pi * 12),
                                        rel=1e-12)


def test_advice_needs_and_closest_stay_inside_the_laws_range():
    # 10 + 40 Hz: commensurate at |n|₁ = 5 (4·f1 − f2 = 0): the fourth-order law stands,
    # so something is advised; an impossible budget: the closest option and every rate
    # named as needed are inside the laws' range
    raw = {"components": [{"theta_deg": 1, "phi_deg": 1, "frequency_hz": 10},
                          {"theta_deg": 0.3, "phi_deg": 0.3, "frequency_hz": 40}],
           "budget_deg_h": 0.01, "rates_hz": [1000, 2000, 4000]}
    adv = advise(environment_from_dict(raw), load_costs())
    assert adv.best is not None and adv.best["in_range"]
    raw["budget_deg_h"] = 1e-9
    adv = advise(environment_from_dict(raw), load_costs())
    assert adv.best is None and adv.closest["in_range"]
    assert adv.pareto["in_range"].all()
    from sinscli.advise.advice import _in_range
    from sinscli.advise.predict import drifts, summarise

    env = environment_from_dict(raw)
    for _, r in adv.needed.head(3).iterrows():
        m = get_method(r["method"])
        s = summarise(drifts(m, env.components, [r["rate_hz"]]), adv.dominant, env.law_tolerance)
        assert _in_range(m, env.components, [r["rate_hz"]], s["bound_deg_h"])[0]
        key = "bound_comp_deg_h" if r["compensated"] else "bound_deg_h"
        assert s[key][0] <= 1e-9


def test_cli_from_record(tmp_path):
    cfg = tmp_path / "m.yaml"
    cfg.write_text("motion: {kind: coning, theta_m: 0.01, phi_m: 0.01, omega_hz: 20, "
                   "epsilon_deg: 90}\nsample_interval: 0.001\nduration: 2.0\n"
                   "gyro_kind: increment\n")
    rec = tmp_path / "rec.parquet"
    r = CliRunner().invoke(cli, ["simulate", "motion", "-c", str(cfg), "-o", str(rec)])
    assert r.exit_code == 0, r.output
    r = CliRunner().invoke(cli, ["advise", "--from-record", str(rec), "--budget-deg-h",
                                 "1e-3", "--rates-hz", "200,1000", "--verify"])
    assert r.exit_code == 0, r.output
    assert "record pass 1: component: 20 Hz" in r.output
    assert "verify" in r.output


def test_orthogonality_defect_is_that_of_the_integrated_attitude_and_bounds_the_law():
    """A first-order Poisson method leaves the rotations (AᵀA = I + |Φ|²I − ΦΦᵀ); the
    defect estimated from the transitions is that of the integrated C (Cᵀ C − I, traceless
    part) to first order, the law misses the simulated drift by ~0.4 × the defect, and
    advise keeps an option out of range where the defect passes LINEAR_RAD."""
    from sinscli.advise.advice import LINEAR_PERIODS, LINEAR_RAD
    from sinscli.advise.defect import defect_growth
    from sinscli.advise.verify import motion_of
    from sinscli.integrators import integrate

    c = Component(0.0174, 0.1222, 2 * math.pi * 2.41, 1.1176)
    record = LINEAR_PERIODS / 2.41
    seen = {}
    for name, rate in (("poisson-picard-s3n1", 100.0), ("poisson-picard-s3n1", 800.0),
                       ("poisson-picard-s3n2", 100.0)):
        m, h = get_method(name), 1 / rate
        d = defect_growth(m, [c], rate, record)
        n = int(record / (m.span * h)) * m.span
        mot = motion_of([c])
        C = integrate(gyro_samples(mot, h, n, m.input), h, m, m.input,
                      initial_dcm=mot.dcm(0.0)).dcm[-1]
        e = C.T @ C - np.eye(3)
        integrated = np.linalg.norm(e - np.trace(e) / 3 * np.eye(3), 2)
        assert d == pytest.approx(integrated, rel=0.25 if d > 0.1 else 0.06)
        law = component_drift_deg_h(m, c, [rate])[0]
        sim = simulate(m, [c], rate)["drift_deg_h"]
        seen[(name, rate)] = (d, abs(sim / law - 1))
    big, small, n2 = seen.values()
    assert big[0] > 0.2 and big[1] > 0.08              # 11 % off at a defect of 0.28
    assert small[0] < LINEAR_RAD and small[1] < 0.02   # 1.3 % at 0.034
    assert n2[0] < 1e-3 and n2[1] < 1e-3               # two approximations: no defect to speak of
    env = environment_from_dict({"components": [{"theta": c.theta, "phi": c.phi,
                                                 "frequency_hz": 2.41, "epsilon": c.epsilon}],
                                 "budget_deg_h": 1e3, "rates_hz": [100, 800]})
    o = advise(env, load_costs()).options.set_index(["method", "rate_hz", "compensated"])
    assert not o.loc[("poisson-picard-s3n1", 100.0, False), "in_range"]
    assert o.loc[("poisson-picard-s3n1", 800.0, False), "in_range"]


@pytest.mark.slow
def test_random_environments_advice_holds_in_simulation():
    """20 environments: 1–3 components, 0.01–0.2 rad, 1–200 Hz, rates 100–4000 Hz; the
    budget set at 1–3× the bound of some option inside the laws' range. The advised option's
    simulated drift is within the budget and, uncompensated, within 5 % of the predicted
    drift (a compensated prediction of one component is ~0: its bound is checked instead)."""
    rng = np.random.default_rng(7)
    grid = [100, 200, 400, 500, 800, 1000, 1600, 2000, 3200, 4000]
    costs = load_costs()
    failures = []
    for case in range(20):
        n = int(rng.integers(1, 4))
        comps = [{"theta": float(rng.uniform(0.01, 0.2)), "phi": float(rng.uniform(0.01, 0.2)),
                  "frequency_hz": float(np.exp(rng.uniform(0, np.log(200)))),
                  "epsilon": float(rng.uniform(-np.pi, np.pi))} for _ in range(n)]
        top = max(c["frequency_hz"] for c in comps)
        rates = sorted({4000, *[r for r in rng.choice(grid, 4, replace=False).tolist()
                                if 2 * np.pi * top / r <= 1.0]})
        raw = {"components": comps, "budget_deg_h": 1.0, "rates_hz": rates}
        probe = advise(environment_from_dict(raw), costs)
        inside = probe.options[probe.options["in_range"]]      # a budget some valid option meets
        pick = inside.iloc[int(rng.integers(len(inside)))]
        raw["budget_deg_h"] = float(pick["bound_deg_h"] * rng.uniform(1, 3))
        env = environment_from_dict(raw)
        b = advise(env, costs).best
        if b is None:                     # the picked option meets the budget: some must
            failures.append((case, "no advice", env.budget_deg_h, comps))
            continue
        m = get_method(b["method"])
        s = simulate(m, env.components, b["rate_hz"], compensated=bool(b["compensated"]))
        rel = s["drift_deg_h"] / b["drift_deg_h"] - 1 if b["drift_deg_h"] else float("nan")
        ok = abs(s["drift_deg_h"]) <= env.budget_deg_h and (b["compensated"] or abs(rel) < 0.05)
        if not ok:
            failures.append((case, b["method"], b["rate_hz"], bool(b["compensated"]),
                             env.budget_deg_h, b["drift_deg_h"], s["drift_deg_h"], comps))
    assert not failures, failures

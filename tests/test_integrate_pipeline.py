"""`sinscli integrate` as the pipeline's end: rate-to-increment conversion against
closed forms, increment methods on rate gyros against the closed-form drift law, the time
base of real stamps, initial attitudes as quaternion/DCM, a given mounting, a static-window
bias, sections and windows, and a calibration applied against the simulation's truth."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import yaml

from sinscli.attitude import dcm_from_euler, dcm_from_quat, quat_from_dcm
from sinscli.io import read_table, write_table
from sinscli.pipeline.conversion import leading_error_estimate, rates_to_increments

A, OM, PHASE = 0.7, 3.0, 0.4          # w(t) = A sin(Ω t + φ) per axis (rad/s, rad/s, rad)


def _sine(t):
    w = A * np.sin(OM * t + PHASE)
    return np.repeat(w[:, None], 3, axis=1) * np.array([1.0, -0.5, 2.0])


def _exact(t):
    c = np.cos(OM * t + PHASE)
    return (A / OM * (c[:-1] - c[1:]))[:, None] * np.array([1.0, -0.5, 2.0])


def _jittered(h, n, frac, seed=1):
    rng = np.random.default_rng(seed)
    return h * (np.arange(n) + rng.uniform(-frac, frac, n))


# ------------------------------------------------------------------ conversion: closed forms
@pytest.mark.parametrize("frac", [0.0, 0.2])
def test_trapezoid_error_is_h3_w2_over_12(frac):
    """ε_k = +h_k³ w''(t̄)/12 on any grid (the interval's own h_k)."""
    t = _jittered(0.01, 400, frac)
    err = rates_to_increments(_sine(t), t, "trapezoid") - _exact(t)
    hk, mid = np.diff(t), 0.5 * (t[1:] + t[:-1])
    w2 = -A * OM ** 2 * np.sin(OM * mid + PHASE)
    lead = (hk ** 3 * w2 / 12.0)[:, None] * np.array([1.0, -0.5, 2.0])
    big = np.abs(lead) > 0.1 * np.abs(lead).max()
    assert err[big] / lead[big] == pytest.approx(1.0, abs=2e-3)


def test_cubic_error_is_11_over_720_h5_w4_on_a_uniform_grid():
    h = 0.01
    t = h * np.arange(400)
    err = rates_to_increments(_sine(t), t, "cubic") - _exact(t)
    mid = 0.5 * (t[1:] + t[:-1])
    ax = np.array([1.0, -0.5, 2.0])
    w4 = (A * OM ** 4 * np.sin(OM * mid + PHASE))[:, None] * ax
    lead = -11.0 / 720.0 * h ** 5 * w4
    inner = slice(1, -1)
    big = np.abs(lead[inner]) > 0.1 * np.abs(lead).max()
    assert err[inner][big] / lead[inner][big] == pytest.approx(1.0, abs=5e-3)
    # the end intervals: quadratic, ∓ h⁴ w'''/24 (w''' at the interval's mid-time)
    w3 = (-A * OM ** 3 * np.cos(OM * mid + PHASE))[:, None] * ax
    assert err[0] / (-h ** 4 * w3[0] / 24) == pytest.approx(1.0, abs=0.02)
    assert err[-1] / (h ** 4 * w3[-1] / 24) == pytest.approx(1.0, abs=0.02)


def test_cubic_on_a_jittered_grid_has_its_node_polynomial_remainder():
    """Non-uniform stamps: ε_k = −w''''/24 ∫ Π_j (t − t_j) dt over the interval."""
    t = _jittered(0.01, 300, 0.2)
    err = rates_to_increments(_sine(t), t, "cubic") - _exact(t)
    x, wq = np.polynomial.legendre.leggauss(4)
    lead = np.zeros(len(t) - 1)
    for k in range(1, len(t) - 2):
        a, b = t[k], t[k + 1]
        s = a + (b - a) * 0.5 * (x + 1)
        prod = np.prod(s[:, None] - t[k - 1:k + 3][None, :], axis=1)
        w4 = A * OM ** 4 * np.sin(OM * 0.5 * (a + b) + PHASE)
        lead[k] = -w4 / 24.0 * 0.5 * (b - a) * (wq @ prod)
    inner = slice(1, -1)
    big = np.abs(lead[inner]) > 0.1 * np.abs(lead).max()
    # ξ taken at the mid-time: on an uneven grid the next term is O(Ω h), not O((Ω h)²)
    ratio = err[inner, 0][big] / lead[inner][big]
    assert ratio == pytest.approx(1.0, abs=0.03)
    assert np.median(ratio) == pytest.approx(1.0, abs=1e-3)


@pytest.mark.parametrize("rule,order", [("trapezoid", 3), ("cubic", 5)])
def test_conversion_error_falls_with_its_order(rule, order):
    errs = []
    for h in (0.02, 0.01):
        t = h * np.arange(int(4 / h))
        e = rates_to_increments(_sine(t), t, rule) - _exact(t)
        errs.append(np.abs(e[2:-2]).max())
    assert np.log2(errs[0] / errs[1]) == pytest.approx(order, abs=0.05)


def test_error_estimate_bounds_the_true_error():
    t = 0.01 * np.arange(400)
    for rule in ("trapezoid", "cubic"):
        e = rates_to_increments(_sine(t), t, rule) - _exact(t)
        est = leading_error_estimate(_sine(t), t, rule)
        true_max = np.abs(e[1:-1]).max()
        assert 0.9 * true_max < est["estimated_max_per_interval_rad"] < 1.2 * true_max


# ------------------------------------------------------------------ SAKS3h4 on rate gyros
def _gain(rule, mu):
    """The conversion's response to a sinusoid of μ = ω h (an interior interval)."""
    t = np.arange(64.0)
    w = np.exp(1j * mu * t)[:, None] * np.ones(3)
    inc = rates_to_increments(w.real, t, rule) + 1j * rates_to_increments(w.imag, t, rule)
    exact = (np.exp(1j * mu * t[1:]) - np.exp(1j * mu * t[:-1])) / (1j * mu)
    return inc[32, 0] / exact[32]


@pytest.mark.parametrize("rule,h", [("cubic", 0.2), ("cubic", 0.1), ("trapezoid", 0.1)])
def test_saks3h4_on_converted_rates_drifts_as_the_closed_form_says(run, tmp_path, rule, h):
    """The converted increments of the coning's sinusoids are the exact ones times a real
    gain g (the stencil is symmetric about the interval), so the data are the increments of
    the coning with amplitudes g θ_m, g φ_m — except the mean body z rate (second order,
    −½ θ_m φ_m ω sin ε), which is converted exactly instead of scaled by g². Hence
    δ = g² δ_law(μ) − ½ (1 − g²) sin ε, with δ_law the method's own closed-form law;
    g − 1 ≈ −(11/720) μ⁴ (cubic), −μ²/12 (trapezoid)."""
    from sinscli.drift.laws import small_amplitude_delta
    from sinscli.drift.measure import drift_slope
    from sinscli.integrators import get_method

    amp, om = 0.01, 1.0
    imu, att = tmp_path / "imu.parquet", tmp_path / "att.parquet"
    r = run("simulate", "motion", "-c", "configs/thesis/fig4.yaml", "--set", f"motion.theta_m={amp}",
            "--set", f"motion.phi_m={amp}", "--set", f"sample_interval={h}", "--set",
            "duration=2000", "-o", imu, "-q")
    assert r.exit_code == 0, r.output
    r = run("integrate", imu, "-m", "SAKS3h4", "--initial", "truth", "--rate-to-increment",
            rule, "-o", att, "-q")
    assert r.exit_code == 0, r.output
    a = read_table(att).data
    slope, _ = drift_slope(a["t"].to_numpy(), a["err_yaw"].to_numpy(), 2 * np.pi / om)
    g2 = abs(_gain(rule, om * h)) ** 2
    law = small_amplitude_delta(get_method("SAKS3h4"), om * h, np.pi / 2)
    assert slope / (amp * amp * om) == pytest.approx(g2 * law - 0.5 * (1 - g2), rel=2e-3)
    assert (abs(_gain(rule, 0.1)) - 1) / {"cubic": -11 / 720 * 1e-4, "trapezoid": -1e-2 / 12}[rule] \
        == pytest.approx(1.0, abs=0.01)


def test_rates_refused_for_an_increment_method_unless_converted(run, tmp_path):
    imu = tmp_path / "imu.parquet"
    run("simulate", "motion", "--set", "duration=1", "--set", "gyro_kind=rate", "-o", imu)
    r = run("integrate", imu, "-m", "SAKS3h4", "-o", tmp_path / "a.parquet")
    assert r.exit_code == 1 and "takes gyro increments, the data are rates" in r.output
    assert "--rate-to-increment" in r.output
    r = run("integrate", imu, "-m", "SAKS3h4", "--rate-to-increment", "cubic", "-o",
            tmp_path / "a.parquet")
    assert r.exit_code == 0, r.output
    meta = read_table(tmp_path / "a.parquet").meta
    assert meta["rate_to_increment"]["rule"] == "cubic"
    assert "11/720" in meta["rate_to_increment"]["leading_error"]


# ------------------------------------------------------------------ time base
def _imu(t, gyro, meta_extra=None, kind="rate"):
    df = pd.DataFrame({"t": t, "gyro_x": gyro[:, 0], "gyro_y": gyro[:, 1], "gyro_z": gyro[:, 2]})
    unit = "rad/s" if kind == "rate" else "rad"
    tb = (meta_extra or {}).get("time_base") or {}
    h = tb.get("sample_interval_s") or float(np.polyfit(np.arange(len(t)), t, 1)[0])
    meta = {"gyro_kind": kind, "accel_kind": "specific_force", "sample_interval_s": h,
            "frame": "enu-rfu", **(meta_extra or {})}
    return df, {"t": "s", "gyro_x": unit, "gyro_y": unit, "gyro_z": unit}, meta


def test_jittered_stamps_within_the_import_tolerance_are_integrated_over_their_intervals(
        run, tmp_path):
    """Samples taken at jittered instants (stamps exact): the cubic rule over the actual
    intervals gives the closed-form angle ∫ w dt; the nominal interval would not."""
    h = 0.01
    t = _jittered(h, 2001, 0.15, seed=3)
    t -= t[0]
    w = np.zeros((len(t), 3))
    w[:, 2] = 0.5 + 0.3 * np.sin(2.0 * t)                  # about z only: angles add
    k = np.arange(len(t))
    hh, a0 = np.polyfit(k, t, 1)
    r = t - (a0 + hh * k)
    tb = {"sample_interval_s": float(hh), "fit_intercept_s": float(a0),
          "jitter_tolerance": 0.25, "jitter_tolerance_s": 0.25 * float(hh),
          "residual_max_s": float(np.abs(r).max()), "gaps": []}
    df, units, meta = _imu(t, w, {"time_base": tb})
    write_table(tmp_path / "j.parquet", df, "imu", units, meta)
    r = run("integrate", tmp_path / "j.parquet", "-m", "SAKS3h4", "--rate-to-increment", "cubic",
            "-o", tmp_path / "a.parquet")
    assert r.exit_code == 0, r.output
    out = read_table(tmp_path / "a.parquet")
    exact = 0.5 * out.data["t"].to_numpy() + 0.15 * (1 - np.cos(2.0 * out.data["t"].to_numpy()))
    yaw = np.unwrap(out.data["yaw"].to_numpy())
    # the first interval's third-order term (h⁴ |w'''|/24 ≈ 1e-9), then fourth-order terms
    # of an uneven grid over 2000 intervals
    assert np.abs(yaw - exact).max() < 3e-8
    # the nominal interval h instead of the actual ones errs by |w| |h_k − h| per sample
    nominal = np.cumsum(w[:-1, 2] * hh)
    assert np.abs(nominal[-1] - exact[-1]) > 1e-4
    tbm = out.meta["time_base"]
    assert tbm["max_offset_s"] <= tbm["tolerance_s"] and "fitted grid" in tbm["criterion"]
    # a stamp beyond the tolerance is refused, naming the row
    t2 = t.copy()
    t2[700:] += 0.4 * hh
    df, units, meta = _imu(t2, w, {"time_base": tb})
    write_table(tmp_path / "bad.parquet", df, "imu", units, meta)
    r = run("integrate", tmp_path / "bad.parquet", "-m", "SAKS3h4", "--rate-to-increment",
            "cubic", "-o", tmp_path / "b.parquet")
    assert r.exit_code == 1 and "off the import's fitted time grid at row" in r.output
    # without an import time base a jittered record is refused as not uniform
    df, units, meta = _imu(t, w)
    write_table(tmp_path / "nometa.parquet", df, "imu", units, meta)
    r = run("integrate", tmp_path / "nometa.parquet", "-m", "SAKS3h4", "--rate-to-increment",
            "cubic", "-o", tmp_path / "c.parquet")
    assert r.exit_code == 1 and "is not uniformly sampled" in r.output
    assert not (tmp_path / "b.parquet").exists() and not (tmp_path / "c.parquet").exists()


# ------------------------------------------------------------------ initial attitude, mounting
@pytest.fixture(scope="module")
def stand(tmp_path_factory):
    """A noiseless stand session with rotations about x, y, z and a coning stretch."""
    from click.testing import CliRunner

    from sinscli.cli.main import cli

    d = tmp_path_factory.mktemp("stand")
    cfg = {"name": "turns", "site": {"latitude_deg": 50.45}, "sample_rate_hz": 200.0,
           "gyro_kind": "increment", "accel_kind": "specific_force",
           "initial_euler_deg": [20.0, 1.0, -2.0],
           "segments": [{"kind": "static", "duration_s": 5.0},
                        {"kind": "rotation", "duration_s": 1.0, "rate_deg_s": [60, 0, 0]},
                        {"kind": "rotation", "duration_s": 1.0, "rate_deg_s": [0, 45, 0]},
                        {"kind": "rotation", "duration_s": 1.0, "rate_deg_s": [0, 0, 90]},
                        {"kind": "coning", "duration_s": 2.0, "theta_m_deg": 2.0,
                         "phi_m_deg": 2.0, "omega_hz": 1.0, "epsilon_deg": 90.0},
                        {"kind": "static", "duration_s": 2.0}]}
    (d / "turns.yaml").write_text(yaml.safe_dump(cfg))
    res = CliRunner().invoke(cli, ["simulate", "stand", "-c", str(d / "turns.yaml"), "--seed",
                                   "1", "-o", str(d / "turns.parquet"), "-q"])
    assert res.exit_code == 0, res.output
    return d


def test_initial_quaternion_and_dcm_give_the_truth_run(run, stand, tmp_path):
    imu = stand / "turns.parquet"
    q0 = read_table(imu).meta["truth_initial_q"]
    c0 = dcm_from_quat(np.asarray(q0))
    runs = {"truth": ["--initial", "truth"],
            "q": ["--initial-quaternion", *map(str, np.round(q0, 6))],
            "dcm": ["--initial-dcm", *map(str, c0.ravel())]}
    out = {}
    for name, args in runs.items():
        r = run("integrate", imu, *args, "--earth-rate", "--latitude-deg", "50.45",
                "-o", tmp_path / f"{name}.parquet")
        assert r.exit_code == 0, r.output
        out[name] = read_table(tmp_path / f"{name}.parquet")
    # the method's own error (rate jumps between segments inside an update) is small; the
    # start from a quaternion or DCM reproduces the truth run
    assert np.abs(out["truth"].data["err_angle"]).max() < 1e-5
    q = {k: v.data[["q0", "q1", "q2", "q3"]].to_numpy() for k, v in out.items()}
    assert np.abs(q["dcm"] - q["truth"]).max() < 1e-12
    assert np.abs(q["q"] - q["truth"]).max() < 1e-5            # 6 digits typed
    assert out["q"].meta["initial_attitude"]["source"] == "--initial-quaternion"
    r = run("integrate", imu, "--initial-quaternion", "1", "0", "0", "0.1", "-o", tmp_path / "x.parquet")
    assert r.exit_code == 1 and "--initial-quaternion: |q| = 1.00499" in r.output
    r = run("integrate", imu, "--initial-dcm", *["1", "0", "0"] * 3, "-o", tmp_path / "x.parquet")
    assert r.exit_code == 1 and "--initial-dcm: not a rotation" in r.output


def test_a_given_mounting_turns_the_output_and_its_truth(run, stand, tmp_path):
    """B = C M: the body's attitude is the IMU's times the mounting; the errors compare
    the body with the truth turned alike (still exact); given angles are the body's."""
    imu = stand / "turns.parquet"
    mount = [3.0, -2.0, 1.5]
    r = run("integrate", imu, "--initial", "truth", "--mounting-euler-deg", *map(str, mount),
            "--earth-rate", "--latitude-deg", "50.45", "-o", tmp_path / "m.parquet")
    assert r.exit_code == 0, r.output
    r = run("integrate", imu, "--initial", "truth", "--earth-rate", "--latitude-deg", "50.45",
            "-o", tmp_path / "p.parquet")
    body, plain = read_table(tmp_path / "m.parquet"), read_table(tmp_path / "p.parquet")
    m = dcm_from_euler(np.radians(mount))
    c_imu = dcm_from_quat(plain.data[["q0", "q1", "q2", "q3"]].to_numpy())
    c_body = dcm_from_quat(body.data[["q0", "q1", "q2", "q3"]].to_numpy())
    assert np.abs(c_body - c_imu @ m).max() < 1e-12
    assert body.data["err_angle"].to_numpy() == pytest.approx(plain.data["err_angle"], abs=1e-12)
    assert body.meta["mounting"]["euler_deg"] == pytest.approx(mount)
    # the body's initial angles given: the IMU starts at B₀ Mᵀ, the body's attitude is B₀
    b0 = quat_from_dcm(c_body[0])
    r = run("integrate", imu, "--initial-quaternion", *map(str, b0), "--mounting-euler-deg",
            *map(str, mount), "--earth-rate", "--latitude-deg", "50.45", "-o",
            tmp_path / "g.parquet")
    given = read_table(tmp_path / "g.parquet")
    assert given.data["q0"].to_numpy() == pytest.approx(body.data["q0"], abs=1e-9)
    assert given.meta["initial_attitude"]["q"] == pytest.approx(b0, abs=1e-12)


def test_bias_window_removes_a_gyro_bias(run, stand, tmp_path):
    """A stand session with a 0.5 °/h bias per axis: the bias measured on the static
    window (Earth's rate taken out with the attitude there) is the simulated bias, and the
    attitude then stays at the truth."""
    from click.testing import CliRunner

    from sinscli.cli.main import cli

    cfg = {"name": "biased", "site": {"latitude_deg": 50.45}, "sample_rate_hz": 100.0,
           "gyro_kind": "increment", "accel_kind": "specific_force",
           "initial_euler_deg": [30.0, 0.5, -0.3],
           "segments": [{"kind": "static", "duration_s": 120.0}],
           "gyro": {"bias_deg_h": [0.5, -0.5, 0.3]}}
    (tmp_path / "b.yaml").write_text(yaml.safe_dump(cfg))
    imu = tmp_path / "b.parquet"
    res = CliRunner().invoke(cli, ["simulate", "stand", "-c", str(tmp_path / "b.yaml"),
                                   "--seed", "1", "-o", str(imu), "-q"])
    assert res.exit_code == 0, res.output
    args = ("--initial", "truth", "--earth-rate", "--latitude-deg", "50.45")
    r = run("integrate", imu, *args, "-o", tmp_path / "raw.parquet")
    r = run("integrate", imu, *args, "--bias-window", "0:60", "-o", tmp_path / "fixed.parquet")
    assert r.exit_code == 0, r.output
    assert "gyro bias removed" in r.stderr
    raw, fixed = read_table(tmp_path / "raw.parquet"), read_table(tmp_path / "fixed.parquet")
    b = np.asarray(fixed.meta["gyro_bias"]["bias_rad_s"])
    # the second pass leaves Ω (Ω b t) t ≈ 1e-11 rad/s
    assert b == pytest.approx(np.radians([0.5, -0.5, 0.3]) / 3600, abs=3e-11)
    assert raw.data["err_angle"].iloc[-1] > 1e-4
    assert fixed.data["err_angle"].max() < 5e-9               # that residue over 120 s
    # a window that moves is refused (the alignment detector's figures and thresholds)
    r = run("integrate", stand / "turns.parquet", "--bias-window", "4:7", "-o",
            tmp_path / "moving.parquet")
    assert r.exit_code == 1 and "--bias-window 4:7 s: the window is not static: gyro rate" in r.output
    assert not (tmp_path / "moving.parquet").exists()


def test_section_and_window_integrate_part_of_the_record(run, stand, tmp_path):
    imu = stand / "turns.parquet"
    r = run("integrate", imu, "--initial", "truth", "--window", "5:8", "--earth-rate",
            "--latitude-deg", "50.45", "-o", tmp_path / "w.parquet")
    assert r.exit_code == 0, r.output
    w = read_table(tmp_path / "w.parquet")
    # increments stamped 5.0 … 8.0 cover their intervals: the start is one interval earlier
    assert w.data["t"].iloc[0] == pytest.approx(5.0 - 0.005) and w.data["t"].iloc[-1] <= 8.0 + 1e-9
    assert w.data["err_angle"].iloc[0] < 1e-12             # truth taken at the window's start
    assert np.abs(w.data["err_angle"]).max() < 1e-5
    r = run("integrate", imu, "--section", "x_rot", "-o", tmp_path / "s.parquet")
    assert r.exit_code == 1 and "--section x_rot" in r.output and "no 'section' column" in r.output
    r = run("integrate", imu, "--window", "50:60", "-o", tmp_path / "s.parquet")
    assert r.exit_code == 1 and "--window 50:60 s: lies outside the record" in r.output


def test_millisecond_stamps_of_a_102_4_hz_recording_are_integrated(run, tmp_path):
    """The import path: a CSV whose stamps are the true instants k/102.4 s rounded to 1 ms
    (steps of 9 and 10 ms). `sinscli import` fits 102.4 Hz and accepts the jitter; integrate
    accepts the record within that tolerance and integrates over the stamped intervals: the
    angle about z then errs by at most |w| times the rounding (0.5 ms) at the two ends,
    since the stamped intervals telescope."""
    fs, n = 102.4, 2048
    t_true = np.arange(n) / fs
    w = 0.8 + 0.4 * np.sin(1.5 * t_true)
    stamps_ms = np.round(t_true * 1000.0).astype(int)
    csv = pd.DataFrame({"t_ms": stamps_ms, "gx": 0.0, "gy": 0.0, "gz": w})
    csv.to_csv(tmp_path / "rec.csv", index=False, float_format="%.17g")
    (tmp_path / "map.yaml").write_text(yaml.safe_dump({
        "columns": {"gyro": ["gx", "gy", "gz"], "time": "t_ms"}, "time_unit": "ms",
        "gyro_unit": "rad/s", "source": "rec.csv"}))
    r = run("import", tmp_path / "rec.csv", "--map", tmp_path / "map.yaml", "-o",
            tmp_path / "rec.parquet")
    assert r.exit_code == 0, r.output
    meta = read_table(tmp_path / "rec.parquet").meta
    assert 1.0 / meta["sample_interval_s"] == pytest.approx(fs, rel=1e-5)
    r = run("integrate", tmp_path / "rec.parquet", "-m", "SAKS3h4", "--rate-to-increment",
            "cubic", "-o", tmp_path / "a.parquet")
    assert r.exit_code == 0, r.output
    out = read_table(tmp_path / "a.parquet")
    assert 0.0 < out.meta["time_base"]["max_offset_s"] <= out.meta["time_base"]["tolerance_s"]
    t = out.data["t"].to_numpy()
    k = np.searchsorted(stamps_ms / 1000.0, t - 1e-9)
    exact = 0.8 * t_true[k] + 0.4 / 1.5 * (1 - np.cos(1.5 * t_true[k]))
    yaw = np.unwrap(out.data["yaw"].to_numpy())
    assert np.abs(yaw - exact).max() < 1.2 * 1e-3 + 1e-6


def test_a_method_holding_its_last_sample_ends_one_step_past_the_record(run, tmp_path):
    """poisson-rk4-hold on N rate samples makes N updates, the last ending one interval
    after the last stamp: it has no truth row (dropped when the record has truth) and,
    without truth, is stamped nominally."""
    imu = tmp_path / "imu.parquet"
    r = run("simulate", "motion", "-c", "configs/thesis/fig4_hold.yaml", "--set", "duration=5",
            "-o", imu, "-q")
    assert r.exit_code == 0, r.output
    n = len(read_table(imu).data)
    h = read_table(imu).meta["sample_interval_s"]
    r = run("integrate", imu, "-m", "poisson-rk4-hold", "--initial", "truth", "-o",
            tmp_path / "a.parquet")
    assert r.exit_code == 0, r.output
    assert len(read_table(tmp_path / "a.parquet").data) == n
    t = read_table(imu)
    bare = t.data.drop(columns=[c for c in t.data.columns if c.startswith("truth_")])
    meta = {k: v for k, v in t.meta.items() if k not in ("schema", "schema_version", "units",
                                                         "package_version", "truth_initial_q")}
    write_table(tmp_path / "bare.parquet", bare, "imu", {c: t.units[c] for c in bare.columns}, meta)
    r = run("integrate", tmp_path / "bare.parquet", "-m", "poisson-rk4-hold", "-o",
            tmp_path / "b.parquet")
    assert r.exit_code == 0, r.output
    b = read_table(tmp_path / "b.parquet").data["t"].to_numpy()
    assert len(b) == n + 1 and b[-1] == pytest.approx(t.data["t"].iloc[-1] + h)

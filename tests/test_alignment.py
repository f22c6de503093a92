"""Leveling and gyrocompassing against independent truths: the closed-form leveling angles,
exact (noiseless) inputs at random attitudes in both conventions, the first-order error
laws derived here for a level body, and simulated stand sessions' exact truth with their
errors inside the predicted limits."""

import math

import numpy as np
import pytest

from sinscli.alignment import (AlignmentConfig, AlignmentError, DetectorConfig, align,
                               align_table)
from sinscli.alignment.leveling import gyrocompass, heading_from_yaw, level, yaw_from_heading
from sinscli.attitude import dcm_from_euler, dcm_from_quat, euler_from_dcm
from sinscli.config import build
from sinscli.earth import (EARTH_RATE_RAD_S, earth_rate_reference, normal_gravity,
                           specific_force_at_rest_reference)
from sinscli.io.schemas import ACCEL, GYRO, TRUTH_Q
from sinscli.motion.stand import StandSessionConfig, simulate_stand

LAT = math.radians(50.45)
RL28 = {"bias_instability_deg_h": 0.005, "scale_factor_instability_ppm": 3,
        "noise_density_deg_rth": 0.003, "quantization_increment_arcsec": 2}
AKS05 = {"bias_instability_ug": 50, "scale_factor_instability_ppm": 146,
         "noise_density_ug_rthz": 1.37, "quantization_increment": 1e-4}


def wrap(x):
    return np.angle(np.exp(1j * np.asarray(x)))


def exact_inputs(c, lat, convention="enu-rfu"):
    f = c.T @ specific_force_at_rest_reference(lat, 0.0, convention)
    w = c.T @ earth_rate_reference(lat, convention)
    return f, w


def constant_record(f, w, seconds=10.0, fs=100.0):
    n = int(seconds * fs)
    t = np.arange(n) / fs
    return np.tile(w, (n, 1)), np.tile(f, (n, 1)), t, 1 / fs


def test_leveling_matches_the_closed_form():
    """θ = atan2(f_y, hypot(f_x, f_z)), γ = atan2(−f_x, f_z) for enu-rfu."""
    rng = np.random.default_rng(0)
    for _ in range(50):
        f = rng.standard_normal(3) * [3, 3, 1] + [0, 0, 9.8]
        c = level(f, "enu-rfu", yaw=0.7)
        yaw, pitch, roll = euler_from_dcm(c)
        assert pitch == pytest.approx(math.atan2(f[1], math.hypot(f[0], f[2])), abs=1e-13)
        assert roll == pytest.approx(math.atan2(-f[0], f[2]), abs=1e-13)
        assert yaw == pytest.approx(0.7, abs=1e-13)


@pytest.mark.parametrize("convention", ["enu-rfu", "ned-frd"])
def test_exact_inputs_give_the_exact_attitude(convention):
    rng = np.random.default_rng(1)
    for _ in range(30):
        e = [rng.uniform(-math.pi, math.pi), rng.uniform(-1.2, 1.2), rng.uniform(-3, 3)]
        c = dcm_from_euler(e, convention)
        lat = rng.uniform(-1.3, 1.3)
        f, w = exact_inputs(c, lat, convention)
        assert np.abs(gyrocompass(f, w, lat, convention) - c).max() < 1e-12
        lev = level(f, convention, yaw=e[0])
        assert np.abs(lev - c).max() < 1e-12


def test_heading_and_yaw_conventions():
    """Compass heading clockwise from north: enu-rfu ψ = −H, ned-frd ψ = H; at ψ = 0 the
    forward axis points north."""
    h = math.radians(30)
    assert yaw_from_heading(h, "enu-rfu") == pytest.approx(-h)
    assert yaw_from_heading(h, "ned-frd") == pytest.approx(h)
    c = dcm_from_euler([yaw_from_heading(h, "enu-rfu"), 0, 0], "enu-rfu")
    fwd = c @ [0, 1, 0]                                  # RFU forward in ENU
    assert math.atan2(fwd[0], fwd[1]) == pytest.approx(h)  # clockwise from north
    assert heading_from_yaw(-h, "enu-rfu") == pytest.approx(h)


@pytest.mark.parametrize("yaw_deg", [0.0, 35.0, -120.0])
def test_errors_follow_the_first_order_laws(yaw_deg):
    """Level body, yaw ψ, body-axis biases b_f (accel) and b_w (gyro). Leveling: f_y = g sin θ,
    f_x = −g sin γ cos θ, so δθ = b_f,y / g and δγ = −b_f,x / g. Gyrocompassing: the
    estimated north follows the horizontal rate (Ω cos L north + b_w,E east), so the
    body's heading drops and ψ grows by b_w,E / (Ω cos L); a tilt error about north φ_N =
    b_f,E / g brings the vertical rate Ω sin L into the east channel: δψ −= tan L φ_N."""
    psi = math.radians(yaw_deg)
    c = dcm_from_euler([psi, 0, 0])
    f, w = exact_inputs(c, LAT)
    g = float(normal_gravity(LAT))
    bf = np.array([3e-4, -5e-4, 2e-4])                 # m/s^2 (~30-50 ug)
    bw = np.array([2e-8, -1e-8, 3e-8])                 # rad/s (~0.004 deg/h)
    gyro, accel, t, dt = constant_record(f + bf, w + bw)
    a = align(gyro, accel, t, dt, LAT, window=(0, 10))
    err = wrap(a.euler - [psi, 0, 0])
    bf_e, bw_e = (c @ bf)[0], (c @ bw)[0]
    expect_psi = bw_e / (EARTH_RATE_RAD_S * math.cos(LAT)) - math.tan(LAT) * bf_e / g
    assert err[1] == pytest.approx(bf[1] / g, rel=1e-4)
    assert err[2] == pytest.approx(-bf[0] / g, rel=1e-4)
    assert err[0] == pytest.approx(expect_psi, rel=2e-3)
    # the bias seen (ENU): b_w minus what the misalignment phi does to the Earth rate,
    # C_hat w_b - W = b_w - phi x W; east zero by construction
    phi = np.array([-(c @ bf)[1] / g, bf_e / g, -err[0]])
    seen = a.dcm @ a.gyro_bias
    assert seen[0] == pytest.approx(0.0, abs=1e-15)
    expect = c @ bw - np.cross(phi, earth_rate_reference(LAT))
    assert seen[1:] == pytest.approx(expect[1:], abs=2e-11)


def stand_record(seed=1, seconds=60.0, fs=200.0, gyro=RL28, accel=AKS05, euler=(30, 0.5, -0.3),
                 segments=None, lat_deg=50.45, **kw):
    cfg = build(StandSessionConfig, {
        "site": {"latitude_deg": lat_deg}, "sample_rate_hz": fs, "initial_euler_deg": list(euler),
        "segments": segments or [{"kind": "static", "duration_s": seconds}],
        "gyro": gyro, "accel": accel, **kw})
    df, units, meta = simulate_stand(cfg, np.random.default_rng(seed))

    class Tab:
        pass

    tab = Tab()
    tab.data, tab.meta = df, dict(meta, units=units)
    return tab, cfg


def test_ideal_stand_session_aligns_exactly():
    tab, _ = stand_record(gyro={}, accel={}, euler=(-140, 3, -7))
    a = align_table(tab, AlignmentConfig(window=(0, 60)), "ideal")
    truth = dcm_from_quat(tab.data[list(TRUTH_Q)].to_numpy()[0])
    assert np.abs(a.dcm - truth).max() < 1e-12
    assert a.heading == "gyrocompass" and a.sensor_errors == "record"
    assert np.abs(a.gyro_bias).max() < 1e-17


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_rl28_aks05_errors_within_predicted_limits(seed):
    """RL-28/AKS-05 residual errors: each angle within 4σ of its predicted error."""
    tab, cfg = stand_record(seed=seed, euler=(seed * 70.0, 1.0, -2.0))
    a = align_table(tab, AlignmentConfig(window=(0, 60)), "rl28")
    truth = euler_from_dcm(dcm_from_quat(tab.data[list(TRUTH_Q)].to_numpy()[0]))
    err = np.abs(wrap(a.euler - truth))
    acc = a.expected_accuracy
    assert err[0] < 4 * acc["heading"] and err[1] < 4 * acc["pitch"] and err[2] < 4 * acc["roll"]
    # the limits are the derived ones: tilt ~ bias instability / g, heading ~ noise and
    # quantization of the east rate over 60 s over Ω cos L (RSS with the bias term)
    g = 9.81
    assert acc["roll"] == pytest.approx(50e-6 * 9.80665 / g, rel=0.05)
    n = math.radians(0.003) / 60 / math.sqrt(60)
    q = math.radians(2 / 3600) / (60 * math.sqrt(6))
    b = math.radians(0.005) / 3600
    expect = math.hypot(math.hypot(n, q), b) / (EARTH_RATE_RAD_S * math.cos(LAT))
    assert acc["heading"] == pytest.approx(expect, rel=0.02)


def test_gyro_bias_against_the_drawn_truth():
    """A large turn-on bias (0.5 deg/h) with little noise: the north and up components of
    the estimated bias are the drawn bias's; the east one is in the heading error."""
    tab, _ = stand_record(seed=4, gyro={"bias_instability_deg_h": 0.5,
                                        "noise_density_deg_rth": 0.0005},
                          accel={"noise_density_ug_rthz": 1.0}, euler=(75, 0, 0))
    a = align_table(tab, AlignmentConfig(window=(0, 60)), "bias")
    truth_b = np.asarray(tab.meta["stand_session"]["truth"]["gyro"]["bias"])
    c = dcm_from_quat(tab.data[list(TRUTH_Q)].to_numpy()[0])
    b_enu = c @ truth_b
    seen = a.dcm @ a.gyro_bias
    noise = math.radians(0.0005) / 60 / math.sqrt(60)
    assert seen[1:] == pytest.approx(b_enu[1:], abs=5 * noise)
    err_psi = wrap(a.euler[0] - math.radians(75))
    assert err_psi == pytest.approx(b_enu[0] / (EARTH_RATE_RAD_S * math.cos(LAT)), rel=0.05)


def test_given_heading_and_leveling_only():
    tab, _ = stand_record(euler=(-60, 0.5, 0.2))
    a = align_table(tab, AlignmentConfig(window=(0, 60), given_heading=math.radians(60)), "x")
    assert a.heading == "given" and a.euler[0] == pytest.approx(math.radians(-60))
    assert a.expected_accuracy["heading"] is None
    assert a.heading_angle == pytest.approx(math.radians(60))
    u = align_table(tab, AlignmentConfig(window=(0, 60), heading="unknown"), "x")
    assert u.heading == "unknown" and u.euler[0] == pytest.approx(0.0, abs=1e-15)
    assert u.euler[1:] == pytest.approx(a.euler[1:], abs=1e-15)


def test_pole_gives_unknown_heading_or_refuses():
    tab, _ = stand_record(lat_deg=88.0)
    a = align_table(tab, AlignmentConfig(window=(0, 60)), "pole")
    assert a.heading == "unknown" and "pole" in a.heading_reason
    assert not a.gyrocompass["checks"]["latitude"]["ok"]
    with pytest.raises(AlignmentError, match=r"pole: .*88.*within 5° of a pole"):
        align_table(tab, AlignmentConfig(window=(0, 60), heading="gyrocompass"), "pole")


def test_noisy_mems_gyro_gives_unknown_heading():
    mems_g = {"noise_density_deg_s_rthz": 0.007, "bias_instability_deg_h": 360}
    mems_a = {"noise_density_ug_rthz": 180, "bias_instability_mg": 2}
    tab, _ = stand_record(fs=100.0, seconds=20.0, gyro=mems_g, accel=mems_a,
                          gyro_kind="rate", accel_kind="specific_force")
    a = align_table(tab, AlignmentConfig(window=(0, 20)), "mems")
    assert a.heading == "unknown" and "min_snr" in a.heading_reason
    assert a.gyrocompass["checks"]["snr"]["value"] < 2     # Ω cos L vs 0.007 °/s/√Hz over 20 s
    truth = euler_from_dcm(dcm_from_quat(tab.data[list(TRUTH_Q)].to_numpy()[0]))
    err = np.abs(wrap(a.euler - truth))[1:]
    assert (err < 4 * np.array([a.expected_accuracy["pitch"], a.expected_accuracy["roll"]])).all()
    # measured-noise mode (no sensor levels anywhere): the same verdict
    tab.meta.pop("stand_session")
    m = align_table(tab, AlignmentConfig(window=(0, 20)), "mems")
    assert m.heading == "unknown" and m.sensor_errors == "measured"


SEGS = [{"kind": "static", "duration_s": 10.0},
        {"kind": "rotation", "duration_s": 2.0, "rate_deg_s": [0, 0, 45.0]},
        {"kind": "static", "duration_s": 15.0},
        {"kind": "coning", "duration_s": 5.0, "theta_m_deg": 1.0, "phi_m_deg": 1.0,
         "omega_hz": 2.0},
        {"kind": "static", "duration_s": 3.0}]


def test_detector_finds_the_rest_and_skips_motion():
    tab, _ = stand_record(segments=SEGS)
    a = align_table(tab, AlignmentConfig(), "moving")
    assert a.window.found == "detected"
    # the truth: rests 0–10, 12–27 and 32–35 s; the detector's windows (0.5 s) centred on
    # the samples of a rest keep clear of the motion, so each end lies within half a
    # window (plus a sample) inside the rest
    half = DetectorConfig().window_s / 2 + 0.005
    assert a.window.t_start_s == pytest.approx(0.005) and 10 - half <= a.window.t_end_s < 10
    cands = a.detector["found"]["candidates"]
    assert len(cands) == 3
    for (t0, t1), (r0, r1) in zip(cands, [(0.005, 10.0), (12.0, 27.0), (32.0, 35.0)]):
        assert r0 <= t0 <= r0 + half and r1 - half <= t1 <= r1
    longest = align_table(tab, AlignmentConfig(detector=DetectorConfig(choose="longest")), "m")
    assert longest.window.t_start_s == pytest.approx(cands[1][0])
    figs, thr = a.detector["figures"], a.detector["thresholds"]
    assert all(figs[k] <= thr[k] for k in thr)


@pytest.mark.parametrize("window,figure", [((9.0, 13.0), "gyro rate"),
                                           ((26.0, 31.0), "gyro rate")])
def test_a_moving_window_is_refused(window, figure):
    tab, _ = stand_record(segments=SEGS)
    with pytest.raises(AlignmentError, match=f"not static: {figure} .* above the threshold"):
        align_table(tab, AlignmentConfig(window=window), "moving.parquet")


def test_a_slow_tilt_is_refused():
    segs = [{"kind": "rotation", "duration_s": 20.0, "rate_deg_s": [0.1, 0, 0]}]
    tab, _ = stand_record(segments=segs)
    with pytest.raises(AlignmentError, match="tilt .* above the threshold"):
        align_table(tab, AlignmentConfig(window=(0, 20)), "tilting")


def test_no_static_window_and_bad_inputs_are_refused():
    tab, _ = stand_record(segments=[{"kind": "coning", "duration_s": 10.0, "theta_m_deg": 1,
                                     "phi_m_deg": 1, "omega_hz": 2}])
    # moving throughout: its quietest tenth is coning, far noisier than a sensor at rest
    with pytest.raises(AlignmentError, match="no rest found: even the quietest tenth of the "
                                             "record has a gyro scatter of"):
        align_table(tab, AlignmentConfig(), "coning")
    tab, _ = stand_record(seconds=5.0)
    with pytest.raises(AlignmentError, match="window 100:200 s lies outside the record"):
        align_table(tab, AlignmentConfig(window=(100, 200)), "x")
    del tab.meta["latitude_rad"]
    with pytest.raises(AlignmentError, match="no latitude given") as err:
        align_table(tab, AlignmentConfig(), "x")
    assert (err.value.option, err.value.file) == ("latitude_deg", "x")
    assert err.value.render(lambda o: "--" + o.replace("_", "-")).startswith(
        "x: --latitude-deg: no latitude given")
    tab.meta["latitude_rad"] = LAT
    tab.data = tab.data.drop(columns=list(ACCEL))
    with pytest.raises(AlignmentError, match="no column 'accel_x'"):
        align_table(tab, AlignmentConfig(), "x")


def test_wrong_units_are_refused_by_the_gravity_figure():
    tab, _ = stand_record(seconds=5.0, accel_kind="specific_force")
    for c in ACCEL:
        tab.data[c] = tab.data[c] / 9.80665             # in g, declared m/s^2
    with pytest.raises(AlignmentError, match="differs from normal gravity .* m/s²"):
        align_table(tab, AlignmentConfig(), "g.parquet")


def test_increment_and_rate_records_agree():
    inc, _ = stand_record(seed=7, gyro={}, accel={}, euler=(10, 1, 1))
    rate, _ = stand_record(seed=7, gyro={}, accel={}, euler=(10, 1, 1), gyro_kind="rate",
                           accel_kind="specific_force")
    a = align_table(inc, AlignmentConfig(), "inc")
    b = align_table(rate, AlignmentConfig(), "rate")
    assert np.abs(a.dcm - b.dcm).max() < 1e-12
    assert GYRO[0] in inc.data


def test_gaps_in_the_stamps_split_the_detector_and_refuse_a_window():
    tab, _ = stand_record(seconds=20.0)
    tab.data = tab.data[(tab.data["t"] <= 8.0) | (tab.data["t"] > 12.0)].reset_index(drop=True)
    a = align_table(tab, AlignmentConfig(), "gappy")
    assert a.window.t_end_s == pytest.approx(8.0)
    assert [c[0] for c in a.detector["found"]["candidates"]] == [pytest.approx(0.005),
                                                                  pytest.approx(12.005)]
    with pytest.raises(AlignmentError, match="spans a gap in the time stamps: none from 8 to "
                                             "12.005 s"):
        align_table(tab, AlignmentConfig(window=(5, 15)), "gappy")


def test_latitude_from_a_calibration_session_and_the_shipped_configs():
    from pathlib import Path

    from sinscli.config import load_config

    tab, _ = stand_record(seconds=5.0)
    del tab.meta["latitude_rad"], tab.meta["height_m"]
    tab.meta["calibration_session"] = {"schedule": {"site": {"latitude": 0.7, "height_m": 10.0}}}
    a = align_table(tab, AlignmentConfig(), "session")
    assert a.latitude == 0.7 and a.height_m == 10.0
    root = Path(__file__).resolve().parents[1] / "configs" / "alignment"
    nav = load_config(root / "navigation.yaml", AlignmentConfig)
    tab, _ = stand_record(seconds=60.0)
    n = align_table(tab, nav, "nav")
    assert n.heading == "gyrocompass" and n.sensor_errors == "config"
    mems = load_config(root / "mems.yaml", AlignmentConfig)
    assert mems.gyro.noise_density == pytest.approx(math.radians(0.007))


@pytest.mark.parametrize("convention", ["enu-rfu", "ned-frd"])
def test_known_biases_predict_the_error_exactly(convention):
    """With only systematic errors (spec biases, no noise), the expected accuracy is the
    magnitude of the error the algorithm makes, angle by angle (first order)."""
    from sinscli.sensors.models import AccelSpec, GyroSpec

    e = np.array([0.6, 0.02, -0.03])
    c = dcm_from_euler(e, convention)
    f, w = exact_inputs(c, 0.88, convention)
    bf, bw = np.array([3e-4, -5e-4, 2e-4]), np.array([2e-8, -1e-8, 3e-8])
    gyro, accel, t, dt = constant_record(f + bf, w + bw)
    a = align(gyro, accel, t, dt, 0.88, frame=convention, window=(0, 10),
              gyro_errors=GyroSpec(bias=tuple(bw)), accel_errors=AccelSpec(bias=tuple(bf)))
    err = np.abs(wrap(a.euler - e))
    acc = a.expected_accuracy
    assert [acc["heading"], acc["pitch"], acc["roll"]] == pytest.approx(err, rel=2e-3)

"""Stand sessions (`sinscli simulate stand`) against independent truths: finite differences
of the exact attitude, Simpson's rule over instantaneous rates, the turned angle of a
constant rotation, gravity and the Earth rate at rest, and the sensor model's own numbers."""

import math

import numpy as np
import pytest

from sinscli.attitude import dcm_from_quat, quat_from_dcm, rotvec_from_dcm, unskew
from sinscli.config import build
from sinscli.earth import EARTH_RATE_RAD_S, earth_rate_reference, normal_gravity
from sinscli.errors import ConfigError
from sinscli.io.schemas import ACCEL, GYRO, TRUTH_ACCEL, TRUTH_GYRO, TRUTH_Q
from sinscli.motion import ThesisConing
from sinscli.motion.stand import STAND_KEY, StandSessionConfig, simulate_stand

LAT = math.radians(50.45)
SEGMENTS = [{"kind": "static", "duration_s": 1.0},
            {"kind": "rotation", "duration_s": 1.0, "rate_deg_s": [10.0, -20.0, 89.967]},
            {"kind": "coning", "duration_s": 1.0, "theta_m_deg": 1.0, "phi_m_deg": 1.0,
             "omega_hz": 2.0, "epsilon_deg": 90.0},
            {"kind": "static", "duration_s": 0.5}]


def session(**over):
    raw = {"site": {"latitude_deg": 50.45, "height_m": 180.0}, "sample_rate_hz": 200.0,
           "initial_euler_deg": [30.0, 2.0, -3.0], "segments": SEGMENTS}
    raw.update(over)
    return build(StandSessionConfig, raw)


def run(cfg, seed=1):
    df, units, meta = simulate_stand(cfg, np.random.default_rng(seed))
    return df, units, meta


def truth_dcm(df):
    return dcm_from_quat(df[list(TRUTH_Q)].to_numpy())


def test_ideal_rate_record_is_body_rate_plus_earth_rate():
    """Rates: C^T dC/dt (central differences of the exact truth) + C^T W_ie."""
    df, _, meta = run(session(gyro_kind="rate", accel_kind="specific_force",
                              sample_rate_hz=2000.0))
    c = truth_dcm(df)
    h = meta["sample_interval_s"]
    w_ie = earth_rate_reference(LAT)
    # interior rows of each segment (the rate jumps at segment boundaries)
    rows = np.r_[100:1900, 2100:3900, 4100:5900, 6100:6900]
    dc = (c[rows + 1] - c[rows - 1]) / (2 * h)
    w_nb = unskew(np.einsum("kji,kjl->kil", c[rows], dc))
    expect = w_nb + np.einsum("kji,j->ki", c[rows], w_ie)
    gyro = df[list(GYRO)].to_numpy()[rows]
    assert np.abs(gyro - expect).max() < 2e-6 * np.abs(expect).max()
    assert np.allclose(df[list(TRUTH_GYRO)].to_numpy(), df[list(GYRO)].to_numpy(), atol=0)
    f = df[list(ACCEL)].to_numpy()
    g = float(normal_gravity(LAT, 180.0))
    assert np.allclose(f, np.einsum("kji,j->ki", c, [0.0, 0.0, g]), rtol=0, atol=1e-12)


def test_increments_are_simpson_of_instantaneous_rates():
    """The increment rows (closed form / quadrature) against Simpson's rule over the
    instantaneous rates of the same session simulated at 4x the rate."""
    inc, _, _ = run(session(sample_rate_hz=200.0, accel_kind="increment"))
    fine, _, _ = run(session(sample_rate_hz=800.0, gyro_kind="rate",
                             accel_kind="specific_force"))
    h = 1.0 / 200.0
    for cols, inc_cols in ((GYRO, GYRO), (ACCEL, ACCEL)):
        r = fine[list(cols)].to_numpy()
        n = len(inc)
        # fine rows 4k .. 4k+4 span [k h, (k+1) h]; the last row needs the next sample
        r = np.vstack([r, r[-1:]])
        simpson = np.stack([(r[4 * k:4 * k + 5] * np.array([1, 4, 2, 4, 1])[:, None]).sum(0)
                            * (h / 4) / 3 for k in range(n)])
        got = inc[list(inc_cols)].to_numpy()
        interior = np.ones(n, bool)
        interior[[199, 399, 599, 699]] = False     # rate jumps within the Simpson stencil
        assert np.abs(got[interior] - simpson[interior]).max() < 1e-9 * np.abs(got).max()


def test_rotation_segment_turns_the_commanded_angle_and_attitude_is_continuous():
    cfg = session(segments=[{"kind": "static", "duration_s": 1.0},
                            {"kind": "rotation", "duration_s": 1.0,
                             "rate_deg_s": [0.0, 0.0, 89.967]},
                            {"kind": "static", "duration_s": 1.0}])
    df, _, meta = run(cfg)
    c = truth_dcm(df)
    # increments: row k at t = (k+1) h; rows 199 (t = 1 s) and 399 (t = 2 s)
    turn = c[199].T @ c[399]
    assert np.allclose(rotvec_from_dcm(turn), [0, 0, math.radians(89.967)], atol=1e-13)
    assert np.allclose(c[399], c[-1], atol=1e-15)
    assert np.allclose(dcm_from_quat(np.array(meta["truth_initial_q"])), c[0], atol=1e-15)
    # the gyro z increments over the turn: 89.967 deg plus the Earth term
    inc = df[list(GYRO)].to_numpy()[200:400].sum(0)
    assert abs(inc[2] - math.radians(89.967)) < 2 * EARTH_RATE_RAD_S


def test_coning_segment_is_thesis_coning_about_the_rest_attitude():
    cfg = session(segments=[{"kind": "static", "duration_s": 0.5},
                            {"kind": "coning", "duration_s": 1.0, "theta_m_deg": 1.0,
                             "phi_m_deg": 1.0, "omega_hz": 2.0}])
    df, _, _ = run(cfg)
    c = truth_dcm(df)
    k = ThesisConing(math.radians(1), math.radians(1), 4 * math.pi, math.pi / 2)
    rel = np.einsum("ji,kjl->kil", c[99], c[100:])         # C(rest)^T C(t)
    tau = df["t"].to_numpy()[100:] - 0.5
    expect = k.dcm(0.0).T @ k.dcm(tau)
    assert np.abs(rel - expect).max() < 1e-14
    # increments minus the Earth term are ThesisConing's
    h = 1 / 200
    proj = np.einsum("kji,j->ki", c[99:], earth_rate_reference(LAT))
    w_earth = 0.5 * (proj[1:] + proj[:-1]) * h     # trapezoid: error h^3/12 max|d2/dt2| ~ 2e-12
    body = df[list(GYRO)].to_numpy()[100:] - w_earth
    assert np.abs(body - k.increments(tau - h, tau)).max() < 5e-12


def test_static_ideal_outputs_are_gravity_and_earth_rate():
    cfg = session(segments=[{"kind": "static", "duration_s": 2.0}], gyro_kind="rate")
    df, _, meta = run(cfg)
    w = df[list(GYRO)].to_numpy()
    f = df[list(ACCEL)].to_numpy()
    assert np.allclose(np.linalg.norm(w, axis=1), EARTH_RATE_RAD_S, rtol=1e-13)
    assert np.allclose(np.linalg.norm(f, axis=1), normal_gravity(LAT, 180.0), rtol=1e-13)
    assert meta["latitude_rad"] == pytest.approx(LAT)
    assert meta[STAND_KEY]["segments"][0] == {"kind": "static", "t_start_s": 0.0,
                                              "t_end_s": 2.0, "samples": 400}


def test_sensor_errors_follow_the_model():
    """Bias + instability drawn once per session and kept in the metadata; white noise of
    N sqrt(fs) per sample; pulse quantization: the running sum stays within a pulse."""
    q = math.radians(2 / 3600)
    cfg = session(segments=[{"kind": "static", "duration_s": 50.0}], sample_rate_hz=400.0,
                  gyro={"bias_deg_h": [0.05, -0.03, 0.02], "bias_instability_deg_h": 0.5,
                        "noise_density_deg_rth": 0.003},
                  accel={"bias_ug": [100, 0, -50], "noise_density_ug_rthz": 20.0})
    df, _, meta = run(cfg, seed=3)
    truth = meta[STAND_KEY]["truth"]
    h = 1 / 400
    err_g = df[list(GYRO)].to_numpy() / h - df[list(TRUTH_GYRO)].to_numpy()
    err_a = df[list(ACCEL)].to_numpy() - df[list(TRUTH_ACCEL)].to_numpy()
    bias_g = np.asarray(truth["gyro"]["bias"])
    assert not np.allclose(bias_g, np.radians([0.05, -0.03, 0.02]) / 3600, atol=1e-9)
    n_g = math.radians(0.003) / 60 * math.sqrt(400)
    assert np.allclose(err_g.mean(0), bias_g, atol=5 * n_g / math.sqrt(len(df)))
    assert np.allclose(err_g.std(0), n_g, rtol=0.03)
    n_a = 20e-6 * 9.80665 * math.sqrt(400)
    assert np.allclose(err_a.mean(0), truth["accel"]["bias"], atol=5 * n_a / math.sqrt(len(df)))
    assert np.allclose(err_a.std(0), n_a, rtol=0.03)
    # pulses
    cfg = session(segments=[{"kind": "static", "duration_s": 5.0}],
                  gyro={"quantization_increment_arcsec": 2.0})
    df, _, _ = run(cfg)
    counts = df[list(GYRO)].to_numpy() / q
    assert np.allclose(counts, np.round(counts), atol=1e-6)
    drift = np.cumsum(df[list(GYRO)].to_numpy() - df[list(TRUTH_GYRO)].to_numpy() / 200, axis=0)
    assert np.abs(drift).max() <= q * (1 + 1e-9)


def test_seed_repeats_and_differs():
    cfg = session(gyro={"noise_density_deg_rth": 0.003})
    a, _, _ = run(cfg, 5)
    b, _, _ = run(cfg, 5)
    c, _, _ = run(cfg, 6)
    assert a.equals(b)
    assert not np.allclose(a["gyro_x"], c["gyro_x"])


@pytest.mark.parametrize("over,match", [
    ({"segments": [{"kind": "static", "duration_s": 1.0025}]}, "whole number of samples"),
    ({"segments": [{"kind": "rotation", "duration_s": 1.0, "rate_deg_s": [0, 0, 20000]}]},
     "rad per sample"),
    ({"segments": []}, "at least one segment"),
    ({"segments": [{"kind": "spin", "duration_s": 1.0}]}, "choose one of"),
    ({"gyro_kind": "rate", "accel_kind": "increment"}, "one time base"),
])
def test_bad_configs_are_refused(over, match):
    with pytest.raises(ConfigError, match=match):
        session(**over)


def test_cli_writes_a_readable_imu_record(run_cli, tmp_path):
    from sinscli.io import read_table

    out = tmp_path / "s.parquet"
    r = run_cli("simulate", "stand", "-c", "configs/thesis/ch5_rotation_z.yaml", "--seed", "2",
                "--set", "segments=[{kind: static, duration_s: 2}, {kind: rotation, "
                "duration_s: 1, rate_deg_s: [0, 0, 89.967]}]", "-o", out, "-q")
    assert r.exit_code == 0, r.output
    tab = read_table(out, "imu")
    assert len(tab.data) == 3000 and tab.meta["seed"] == 2
    assert tab.meta["latitude_rad"] == pytest.approx(LAT)
    q = quat_from_dcm(truth_dcm(tab.data)[-1])
    assert abs(abs(q[0]) - 1) > 0.01
    r = run_cli("simulate", "stand", "-o", tmp_path / "x.parquet")
    assert r.exit_code == 2 and "--config" in r.output


@pytest.fixture
def run_cli(run, monkeypatch):
    from pathlib import Path

    monkeypatch.chdir(Path(__file__).resolve().parents[1])
    return run

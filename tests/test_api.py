"""The Python API (sinscli.api, re-exported by sinscli) against truths it does not compute
itself: exact simulated attitudes, the coefficients a noiseless session was simulated
with, the true inputs of a calibration session, the true attitude of a fixed base, the
noise density a static record was simulated with; and its errors' fields."""

import importlib
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

import sinscli
from sinscli.errors import SinsError

REPO = Path(__file__).resolve().parents[1]
CONFIGS = REPO / "configs"


def test_import_sinscli_loads_no_numerical_library():
    code = ("import sys, sinscli; heavy = [m for m in ('numpy', 'pandas', 'pyarrow', 'numba', "
            "'scipy', 'click') if m in sys.modules]; print(heavy); "
            "assert callable(sinscli.integrate)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"
    assert set(sinscli.API_NAMES) <= set(dir(sinscli))
    with pytest.raises(AttributeError):
        sinscli.no_such_name


def test_coning_integrated_from_the_truth_stays_on_it():
    rec = sinscli.simulate_motion(CONFIGS / "thesis" / "fig4.yaml",
                                  overrides={"gyro_kind": "increment"})
    att = sinscli.integrate(rec, "SAKS3h4", initial="truth")
    # exact increments of a coning motion: SAKS3h4's error is its algorithmic drift only,
    # far below a microradian over the record
    assert np.abs(att.errors[:, 3]).max() < 1e-6
    truth_end = rec.data[["truth_q0", "truth_q1", "truth_q2", "truth_q3"]].to_numpy()[-1]
    assert abs(abs(float(att.quaternion[-1] @ truth_end)) - 1.0) < 1e-12


def test_constant_rate_from_arrays_integrates_to_rate_times_time():
    n, h, w = 500, 0.01, np.radians([3.0, 0.0, 0.0])
    t = np.arange(1, n + 1) * h
    rec = sinscli.Record.from_arrays(t, np.tile(w * h, (n, 1)), gyro_kind="increment")
    assert rec.gyro.shape == (n, 3) and rec.accel is None
    assert rec.sample_interval_s == pytest.approx(h)
    att = sinscli.integrate(rec, "SAKS3h4", initial="level", columns=["time", "euler"])
    assert list(att.data.columns) == ["t", "yaw", "pitch", "roll"]
    # a turn about body x (right) is pitch: 3 °/s from t = 0 (the instant before the first
    # increment) to the last update (SAKS3h4 takes 3 increments per update)
    assert att.t[0] == pytest.approx(0.0, abs=1e-12) and att.t[-1] == pytest.approx(4.98)
    assert att.euler_deg[-1, 1] == pytest.approx(3.0 * att.t[-1], abs=1e-9)


def _noiseless_spatial():
    doc = yaml.safe_load((CONFIGS / "calibration" / "spatial.yaml").read_text())
    keep = ("bias_mg", "bias_deg_h", "scale_factor_ppm", "cross_coupling_ppm")
    for triad in ("accel", "gyro"):
        doc[triad] = {k: v for k, v in doc[triad].items() if k in keep}
    doc.pop("stand", None)
    return doc


def test_calibrate_a_noiseless_session_recovers_the_coefficients():
    sim = sinscli.simulate_calibration(_noiseless_spatial(), seed=0)
    cal = sinscli.calibrate(sim.record)
    truth = sim.record.meta["calibration_session"]["truth"]
    for triad in ("accel", "gyro"):
        got = getattr(cal, triad)
        scale = np.abs(truth[triad]["bias"]).max()
        assert np.abs(got.bias - truth[triad]["bias"]).max() < 1e-9 * max(scale, 1.0)
        assert np.abs(got.matrix - truth[triad]["matrix_platform"]).max() < 1e-9


def test_calibration_apply_gives_the_true_inputs(tmp_path):
    sim = sinscli.simulate_calibration(CONFIGS / "calibration" / "spatial.yaml", seed=3,
                                       overrides={"sample_rate_hz": 20})
    session = sim.record
    cal = sinscli.calibrate(session)
    path = cal.save(tmp_path / "cal.yaml")
    again = sinscli.Calibration.load(path)
    assert np.array_equal(again.gyro.matrix, cal.gyro.matrix) and again.accel is not None
    fixed = again.apply(session)
    assert fixed.meta["calibrated"] is True and fixed.gyro_kind == "rate"
    true_f = session.data[[f"truth_accel_{a}" for a in "xyz"]].to_numpy()
    raw_err = np.abs(session.specific_force - true_f).mean()
    cal_err = np.abs(fixed.specific_force - true_f).mean()
    # raw outputs are off by the bias (~1 mg); calibrated, only the noise is left
    assert raw_err > 5e-3 and cal_err < raw_err / 5


def test_align_on_a_fixed_base_finds_the_true_attitude():
    rec = sinscli.simulate_stand(CONFIGS / "thesis" / "ch5_fixed_base.yaml", seed=1)
    al = sinscli.align(rec, window=(0.0, 60.0))
    truth = rec.data[[f"truth_q{i}" for i in range(4)]].to_numpy()[0]
    from sinscli.attitude import dcm_from_quat

    err = np.degrees(np.arccos((np.trace(al.dcm.T @ dcm_from_quat(truth)) - 1) / 2))
    acc = al.expected_accuracy
    bound = np.degrees(5 * max(v for v in acc.values() if v is not None))
    assert err < max(bound, 0.05)
    assert al.window.t_end_s <= 60.0 + 1e-9


def test_alignment_round_trip_and_integrate_from_it(tmp_path):
    rec = sinscli.simulate_stand(CONFIGS / "thesis" / "ch5_fixed_base.yaml", seed=1)
    al = sinscli.align(rec, window=(0.0, 60.0))
    saved = al.save(tmp_path / "al.yaml")
    back = sinscli.Alignment.load(saved)
    assert np.array_equal(back.dcm, al.dcm) and back.path == saved
    fresh = sinscli.Alignment.load(saved)
    object.__setattr__(fresh, "path", None)       # an alignment that has no file
    a = sinscli.integrate(rec, alignment=back, earth_rate=True, window=(0.0, 120.0))
    b = sinscli.integrate(rec, alignment=fresh, earth_rate=True, window=(0.0, 120.0))
    assert np.array_equal(a.quaternion, b.quaternion)
    a.save(tmp_path / "att.parquet")
    assert np.array_equal(sinscli.Attitude.load(tmp_path / "att.parquet").euler, a.euler)


def test_record_round_trip(tmp_path):
    rec = sinscli.simulate_motion(CONFIGS / "thesis" / "fig4.yaml")
    path = rec.save(tmp_path / "r.parquet")
    back = sinscli.Record.load(path)
    assert np.array_equal(back.gyro, rec.gyro) and back.gyro_kind == rec.gyro_kind
    assert back.meta["sample_interval_s"] == rec.sample_interval_s
    with pytest.raises(SinsError):
        rec.save(path)                             # exists, no force
    rec.save(path, force=True)


def test_noise_finds_the_simulated_noise_density():
    sim = sinscli.simulate_calibration(CONFIGS / "noise" / "static_mems.yaml", seed=1,
                                       overrides={"positions": [{"name": "hold", "up": "+z",
                                                                 "north": "+y",
                                                                 "duration_s": 300}]})
    importlib.import_module("sinscli.noise.allan")     # binds sinscli.noise, the package

    res = sinscli.noise_terms(sim.record)
    assert sinscli.api.noise is sinscli.noise_terms
    arw = res.body["gyro"]["x"]["angle_random_walk"]
    assert arw["resolved"] and arw["unit"] == "deg/sqrt(h)"
    # white noise 0.007 °/s/√Hz plus the sample quantization's, q / √(12 fs) with
    # q = 0.061 °/s at 100 Hz: 0.00722 °/s/√Hz = 0.433 °/√h
    density = np.hypot(0.007, 0.061 / np.sqrt(12 * 100.0))
    assert arw["value"] == pytest.approx(density * 60, rel=0.1), arw


def test_sweep_coning_follows_the_closed_form_law():
    df, fits = sinscli.sweep_coning(CONFIGS / "thesis" / "fig5.yaml", methods=["SAKS3h4"],
                                    overrides={"mu": {"points": 5}})
    assert len(df) == 5 and fits
    # the measured drift against the method's closed-form law (derived from its
    # second-order form, not from the simulation): within 2 % from μ = 0.005 up (at
    # μ = 0.001 the drift is at the rounding floor)
    big = df["mu"] > 0.005
    assert np.allclose(df["delta"][big], df["delta_law"][big], rtol=0.02)


def test_errors_carry_what_is_at_fault(tmp_path):
    with pytest.raises(SinsError) as err:
        sinscli.Record.load(tmp_path / "missing.parquet")
    assert err.value.file == str(tmp_path / "missing.parquet")
    rec = sinscli.simulate_motion(CONFIGS / "thesis" / "fig4.yaml")
    with pytest.raises(SinsError) as err:
        sinscli.integrate(rec, method="no-such")
    assert (err.value.option, err.value.value) == ("method", "no-such")
    with pytest.raises(SinsError) as err:
        sinscli.integrate(rec, alignment_bias=True)
    assert err.value.option == "alignment_bias"
    with pytest.raises(SinsError) as err:
        sinscli.integrate(rec, initial="truth", initial_euler_deg=[0, 0, 0])
    assert err.value.option == "initial_euler_deg"
    with pytest.raises(SinsError) as err:
        sinscli.integrate(rec, columns=["nonsense"])
    assert err.value.option == "columns"
    with pytest.raises(SinsError) as err:
        sinscli.Record.from_arrays([0.0, 1.0], np.zeros((2, 3)), gyro_kind="degrees")
    assert err.value.option == "gyro_kind"


def test_integrate_with_a_calibration_in_memory_is_applying_it_first(tmp_path):
    real = CONFIGS / "real"
    session = sinscli.import_recording(real / "example_ferraris_session.csv",
                                       real / "ferraris_mapping.yaml")
    cal = sinscli.calibrate(session)
    assert cal.path is None and cal.layout is not None
    a = sinscli.integrate(session, "poisson-rk4", calibration=cal)
    b = sinscli.integrate(cal.apply(session), "poisson-rk4")
    assert np.array_equal(a.quaternion, b.quaternion)
    assert a.meta["calibration"]["layout_checked"] is True
    # from a file, the session it names is found and the layout checked the same way
    session.save(tmp_path / "session.parquet")
    cal2 = sinscli.calibrate(tmp_path / "session.parquet")
    c = sinscli.integrate(session, "poisson-rk4", calibration=cal2.save(tmp_path / "cal.yaml"))
    assert np.array_equal(a.quaternion, c.quaternion)

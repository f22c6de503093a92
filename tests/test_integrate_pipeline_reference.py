"""`sinscli integrate` with a reference attitude from another system (ref_q columns) and with
a calibration: a known 3° mounting recovered by least squares (from the reference's initial
attitude and from the truth), the error against the reference over time, the CSV import path
of such a recording; a calibration applied against the simulation's exact truth, and
refused for other units or another sensor layout."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import yaml
from click.testing import CliRunner

from sinscli.attitude import dcm_from_rotvec, quat_from_dcm, quat_multiply
from sinscli.cli.main import cli
from sinscli.io import read_table, write_table
from sinscli.io.schemas import REF_Q, TRUTH_Q
from sinscli.pipeline.mounting import angle_between

#: the known mounting: 3° about a skew axis (reference body -> IMU)
MOUNT = dcm_from_rotvec(np.radians(3.0) * np.array([0.6, -0.48, 0.64]))
SEGMENTS = [{"kind": "static", "duration_s": 10.0},
            {"kind": "rotation", "duration_s": 1.0, "rate_deg_s": [90, 0, 0]},
            {"kind": "static", "duration_s": 1.0},
            {"kind": "rotation", "duration_s": 1.0, "rate_deg_s": [0, -90, 0]},
            {"kind": "static", "duration_s": 1.0},
            {"kind": "rotation", "duration_s": 1.0, "rate_deg_s": [0, 0, 90]},
            {"kind": "coning", "duration_s": 5.0, "theta_m_deg": 5.0, "phi_m_deg": 5.0,
             "omega_hz": 1.0, "epsilon_deg": 90.0},
            {"kind": "static", "duration_s": 5.0}]


#: a smooth motion for rate samples (they cannot say when a rate jumps)
SMOOTH = [{"kind": "static", "duration_s": 2.0},
          {"kind": "coning", "duration_s": 10.0, "theta_m_deg": 30.0, "phi_m_deg": 30.0,
           "omega_hz": 0.5, "epsilon_deg": 90.0}]


def _simulate(d, name, extra=None, seed=1, kind="increment", segments=SEGMENTS):
    cfg = {"name": name, "site": {"latitude_deg": 50.45}, "sample_rate_hz": 200.0,
           "gyro_kind": kind, "accel_kind": "specific_force",
           "initial_euler_deg": [40.0, 2.0, -1.0], "segments": segments, **(extra or {})}
    (d / f"{name}.yaml").write_text(yaml.safe_dump(cfg))
    res = CliRunner().invoke(cli, ["simulate", "stand", "-c", str(d / f"{name}.yaml"), "--seed",
                                   str(seed), "-o", str(d / f"{name}.parquet"), "-q"])
    assert res.exit_code == 0, res.output
    return read_table(d / f"{name}.parquet")


def _with_reference(table, d, name):
    """``table`` with a reference attitude R = T M of 0.01° noise, 10 % of fixes missing and
    a 1 s outage, written to ``d/name``."""
    rng = np.random.default_rng(7)
    tq = table.data[list(TRUTH_Q)].to_numpy()
    noise = quat_from_dcm(dcm_from_rotvec(rng.normal(0.0, np.radians(0.01), (len(tq), 3))))
    rq = quat_multiply(quat_multiply(tq, quat_from_dcm(MOUNT)), noise)
    rq[rng.random(len(rq)) < 0.1] = np.nan
    t = table.data["t"].to_numpy()
    rq[(t > 17.0) & (t < 18.0)] = np.nan
    df = table.data.assign(**{c: rq[:, i] for i, c in enumerate(REF_Q)})
    units = {**table.units, **{c: "-" for c in REF_Q}}
    meta = {k: v for k, v in table.meta.items() if k not in ("schema", "schema_version", "units",
                                                             "package_version")}
    write_table(d / name, df, "imu", units, meta)
    return d / name


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    """Navigation-grade stand sessions (the chapter-5 residual errors; increments, and rates)
    with a reference attitude from "another system" mounted 3° off the IMU."""
    d = tmp_path_factory.mktemp("ref")
    errors = yaml.safe_load(open("configs/thesis/ch5_fixed_base.yaml"))
    sensors = {"gyro": errors["gyro"], "accel": errors["accel"]}
    _with_reference(_simulate(d, "turns", sensors), d, "ref.parquet")
    _with_reference(_simulate(d, "smooth_rate", sensors, kind="rate", segments=SMOOTH), d,
                    "ref_rate.parquet")
    return d


def _mounting(path) -> np.ndarray:
    return np.asarray(read_table(path).meta["mounting"]["dcm"])


@pytest.mark.parametrize("initial", ["reference", "truth"])
def test_a_known_3_degree_mounting_is_recovered_within_0_05_degrees(run, recording, tmp_path,
                                                                     initial):
    out = tmp_path / "a.parquet"
    r = run("integrate", recording / "ref.parquet", "--initial", initial, "--estimate-mounting",
            "10:20", "--earth-rate", "--latitude-deg", "50.45", "-o", out)
    assert r.exit_code == 0, r.output
    m = _mounting(out)
    assert np.degrees(angle_between(m, MOUNT)) < 0.05
    assert np.degrees(angle_between(np.eye(3), m)) == pytest.approx(3.0, abs=0.05)
    assert "mounting estimated over 10–20 s" in r.stderr
    meta = read_table(out).meta
    assert meta["mounting"]["method"].startswith("relative" if initial == "reference" else "absolute")
    # the angle error against the reference over time: the reference's noise and the
    # gyros' drift only (NaN where the reference had no fix)
    d = read_table(out).data
    fix = np.isfinite(d["ref_err_angle"])
    assert 0.8 < fix.mean() < 0.95
    # the reference's own noise is 0.01° per axis (0.017° of angle RMS, about 0.05° at the
    # largest of 5000 fixes); the start from one noisy fix adds a constant of that size
    assert np.degrees(np.sqrt(np.nanmean(d["ref_err_angle"] ** 2))) < 0.04
    assert np.degrees(np.nanmax(d["ref_err_angle"])) < 0.1
    assert meta["reference"]["fixes"] == int(fix.sum())
    assert "error against the reference" in r.stderr


def test_without_the_mounting_the_reference_error_is_the_mounting(run, recording, tmp_path):
    out = tmp_path / "a.parquet"
    r = run("integrate", recording / "ref.parquet", "--initial", "reference", "--earth-rate",
            "--latitude-deg", "50.45", "-o", out)
    assert r.exit_code == 0, r.output
    d = read_table(out).data
    # started at the reference's first fix, the body is the IMU: the error grows to the
    # mounting's size once the body turns (conjugation by a 3° rotation)
    assert np.degrees(np.nanmax(d["ref_err_angle"])) > 1.0


def test_a_single_axis_window_or_one_outside_the_record_is_refused(run, recording, tmp_path):
    out = tmp_path / "a.parquet"
    r = run("integrate", recording / "ref.parquet", "--initial", "reference",
            "--estimate-mounting", "10:11.2", "-o", out)
    assert r.exit_code == 1 and "turns about one axis only there" in r.output
    r = run("integrate", recording / "ref.parquet", "--initial", "reference",
            "--estimate-mounting", "20:40", "-o", out)
    assert r.exit_code == 1 and "--estimate-mounting 20:40 s: lies outside the record" in r.output
    assert not out.exists()


def test_a_reference_imported_from_csv_gives_the_mounting(run, recording, tmp_path):
    """The path a user takes: a CSV with the other system's quaternion (scalar last), its
    mapping, `sinscli import`, then integrate from the reference."""
    d = read_table(recording / "ref_rate.parquet").data
    csv = pd.DataFrame({"time_s": d["t"], "wx": d["gyro_x"], "wy": d["gyro_y"],
                        "wz": d["gyro_z"], "qx": d["ref_q1"], "qy": d["ref_q2"],
                        "qz": d["ref_q3"], "qw": d["ref_q0"]})
    csv.to_csv(tmp_path / "rec.csv", index=False, float_format="%.17g", na_rep="")
    mapping = {"columns": {"gyro": ["wx", "wy", "wz"], "time": "time_s"}, "gyro_unit": "rad/s",
               "reference": {"kind": "quaternion", "columns": ["qx", "qy", "qz", "qw"],
                             "order": "scalar_last"}, "source": "rec.csv"}
    (tmp_path / "map.yaml").write_text(yaml.safe_dump(mapping))
    r = run("import", tmp_path / "rec.csv", "--map", tmp_path / "map.yaml", "-o",
            tmp_path / "rec.parquet")
    assert r.exit_code == 0, r.output
    # rate samples at the stamps: the cubic rule turns them into increments for SAKS3h4
    # (the window starts after the rate's jump where the coning begins, at 2 s)
    r = run("integrate", tmp_path / "rec.parquet", "--initial", "reference",
            "--estimate-mounting", "2.5:11.9", "--rate-to-increment", "cubic", "-o",
            tmp_path / "a.parquet")
    assert r.exit_code == 0, r.output
    assert np.degrees(angle_between(_mounting(tmp_path / "a.parquet"), MOUNT)) < 0.05


# ------------------------------------------------------------------ calibration
GYRO_ERR = {"bias_deg_h": [10.0, -5.0, 3.0], "scale_factor_ppm": [300, -200, 150],
            "cross_coupling": [[0, 2e-4, -1e-4], [1e-4, 0, 3e-4], [-2e-4, 1e-4, 0]]}
ACCEL_ERR = {"bias_mg": [1.0, -2.0, 0.5], "scale_factor_ppm": [500, 300, -400]}


@pytest.fixture(scope="module")
def miscalibrated(tmp_path_factory):
    """A noiseless session whose sensors have biases, scale factors and cross-couplings,
    and a calibration YAML holding exactly those coefficients (its session: the record)."""
    d = tmp_path_factory.mktemp("cal")
    table = _simulate(d, "mis", {"gyro": GYRO_ERR, "accel": ACCEL_ERR})
    truth = table.meta["stand_session"]["truth"]
    body = {"kind": "calibration", "version": 1, "session": str(d / "mis.parquet"),
            "method": "truth", "schedule": "none", "model": "U = bias + matrix @ x",
            "units": {"gyro": "rad/s", "accel": "m/s^2"}, "positions_used": [], "positions": {},
            "gyro": {"bias": list(truth["gyro"]["bias"]), "matrix": truth["gyro"]["matrix"]},
            "accel": {"bias": list(truth["accel"]["bias"]), "matrix": truth["accel"]["matrix"]},
            "end": True}
    (d / "cal.yaml").write_text(yaml.safe_dump(body, sort_keys=False))
    return d


def test_a_calibration_is_applied_against_the_exact_truth(run, miscalibrated, tmp_path):
    imu = miscalibrated / "mis.parquet"
    args = ("--initial", "truth", "--earth-rate", "--latitude-deg", "50.45")
    r = run("integrate", imu, *args, "-o", tmp_path / "raw.parquet")
    assert r.exit_code == 0, r.output
    r = run("integrate", imu, *args, "--calibration", miscalibrated / "cal.yaml", "-o",
            tmp_path / "cal.parquet")
    assert r.exit_code == 0, r.output
    raw, cal = read_table(tmp_path / "raw.parquet"), read_table(tmp_path / "cal.parquet")
    # uncorrected, 300 ppm on 90° turns and 10 °/h of bias leave about 0.03°
    assert np.degrees(raw.data["err_angle"].max()) > 0.01
    # corrected, the method's own error on these turns only (the noiseless run's)
    assert np.degrees(cal.data["err_angle"].max()) < 1e-3
    assert cal.meta["calibration"]["layout_checked"] is True
    assert "calibration" in r.stderr and "layout checked" in r.stderr
    # the calibrated rates are the simulation's exact inputs (noiseless session)
    from sinscli.pipeline.calibration import apply_calibration

    data = read_table(imu).data
    h = 0.005
    truth = read_table(imu).meta["stand_session"]["truth"]["gyro"]
    w = apply_calibration(data[["gyro_x", "gyro_y", "gyro_z"]].to_numpy(), np.full(len(data), h),
                          truth["bias"], truth["matrix"]) / h
    assert np.abs(w - data[["truth_gyro_x", "truth_gyro_y", "truth_gyro_z"]].to_numpy()).max() < 1e-12


def test_a_calibration_for_other_units_or_another_layout_is_refused(run, miscalibrated, tmp_path):
    imu = miscalibrated / "mis.parquet"
    doc = yaml.safe_load((miscalibrated / "cal.yaml").read_text())
    doc["units"]["gyro"] = "raw"
    (tmp_path / "raw_cal.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
    r = run("integrate", imu, "--calibration", tmp_path / "raw_cal.yaml", "-o", tmp_path / "a.parquet")
    assert r.exit_code == 1
    assert "the calibration was made for gyro outputs in 'raw'" in r.output
    assert "has gyro outputs in 'rad'" in r.output
    # another layout: the calibration's session was imported with its gyro columns swapped
    sess = read_table(imu)
    meta = {k: v for k, v in sess.meta.items() if k not in ("schema", "schema_version", "units",
                                                            "package_version")}
    meta["mapping_config"] = {"columns": {"gyro": ["gy", "gx", "gz"], "accel": ["ax", "ay", "az"]}}
    write_table(tmp_path / "other.parquet", sess.data, "imu", sess.units, meta)
    doc = yaml.safe_load((miscalibrated / "cal.yaml").read_text())
    doc["session"] = str(tmp_path / "other.parquet")
    (tmp_path / "other_cal.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
    r = run("integrate", imu, "--calibration", tmp_path / "other_cal.yaml", "-o", tmp_path / "a.parquet")
    assert r.exit_code == 1
    assert "the calibration was made for another sensor layout: gyro_columns ['gy', 'gx', 'gz']" \
        in r.output and "but native in" in r.output
    assert not (tmp_path / "a.parquet").exists()


def test_a_given_mounting_with_the_reference_start_and_no_dcm(run, recording, tmp_path):
    """The mounting known beforehand (--mounting-euler-deg) instead of estimated: from the
    reference's first fix the error stays at the reference's noise; the DCM columns
    are left out by default and written on request (--columns)."""
    from sinscli.attitude import euler_from_dcm

    angles = np.degrees(euler_from_dcm(MOUNT))
    out = tmp_path / "a.parquet"
    r = run("integrate", recording / "ref.parquet", "--initial", "reference",
            "--mounting-euler-deg", *map(str, angles), "--earth-rate", "--latitude-deg", "50.45",
            "-o", out)
    assert r.exit_code == 0, r.output
    t = read_table(out)
    assert "c00" not in t.data.columns and "q0" in t.data.columns
    assert t.meta["mounting"]["given"] is True
    assert t.meta["initial_attitude"]["source"].startswith("reference (ref_q at its first fix")
    # one noisy fix fixes the start (≤ 0.05°), the rest is the reference's own noise
    assert np.degrees(np.nanmax(t.data["ref_err_angle"])) < 0.12
    assert np.degrees(t.data["err_angle"].max()) < 0.06
    out2 = tmp_path / "b.parquet"
    r = run("integrate", recording / "ref.parquet", "--initial", "reference",
            "--mounting-euler-deg", *map(str, angles), "--earth-rate", "--latitude-deg", "50.45",
            "--columns", "time,dcm,ref_errors", "--every", "5", "-o", out2)
    assert r.exit_code == 0, r.output
    t2 = read_table(out2)
    assert list(t2.data.columns) == ["t", *(f"c{i}{j}" for i in range(3) for j in range(3)),
                                     "ref_err_yaw", "ref_err_pitch", "ref_err_roll",
                                     "ref_err_angle"]
    np.testing.assert_array_equal(t2.data["t"], t.data["t"][::5])


@pytest.mark.parametrize("args", [
    ("--initial", "reference", "--estimate-mounting", "10:20", "--earth-rate",
     "--latitude-deg", "50.45"),
    ("--initial-euler-deg", "0", "0", "0", "--estimate-mounting", "10:20"),
    ("--initial", "reference", "--earth-rate", "--latitude-deg", "50.45", "--every", "3"),
], ids=["reference-and-mounting", "mounting", "reference"])
def test_the_whole_history_passes_stream(run, recording, tmp_path, args):
    """The mounting fit and the reference start are passes of their own over the record in
    batches: batches of 1031 rows (cutting through updates and the kernels' blocks) give
    the table and the metadata of one batch, bit for bit."""
    one = tmp_path / "one.parquet"
    r = run("integrate", recording / "ref.parquet", *args, "--batch-rows", "1000000", "-o", one)
    assert r.exit_code == 0, r.output
    small = tmp_path / "small.parquet"
    r = run("integrate", recording / "ref.parquet", *args, "--batch-rows", "1031", "-o", small)
    assert r.exit_code == 0, r.output
    a, b = read_table(one), read_table(small)
    assert list(a.data.columns) == list(b.data.columns)
    for c in a.data.columns:
        assert np.array_equal(a.data[c].to_numpy(), b.data[c].to_numpy(), equal_nan=True), c
    for key in ("mounting", "initial_attitude", "reference"):
        assert a.meta.get(key) == b.meta.get(key), key

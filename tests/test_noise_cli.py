"""`sinscli noise` end to end: a simulated static session identified and fed back to the
simulation (the loop closes within the stated uncertainty), the artefacts, the window
options, the refusals."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from sinscli.earth import STANDARD_GRAVITY_M_S2
from sinscli.io import read_table, read_yaml_artefact, write_table
from sinscli.noise.synth import NoiseModel, record

REPO = Path(__file__).resolve().parents[1]
STATIC = REPO / "configs" / "noise" / "static_mems.yaml"


@pytest.fixture(scope="module")
def session(tmp_path_factory):
    from click.testing import CliRunner

    from sinscli.cli.main import cli

    folder = tmp_path_factory.mktemp("noise")
    path = folder / "static.parquet"
    res = CliRunner().invoke(cli, ["simulate", "calibration", "-c", str(STATIC), "--seed", "3",
                                   "-o", str(path), "-q"])
    assert res.exit_code == 0, res.output
    return path


def _white_truth(cfg: dict, sensor: str) -> float:
    """The white density a sampled output shows: N and the LSB's q²h/12 (engineers' units)."""
    h = 1.0 / cfg["sample_rate_hz"]
    spec = cfg[sensor]
    if sensor == "gyro":
        n = spec["noise_density_deg_s_rthz"]
        q = spec["quantization_sample_deg_s"]
        return math.sqrt(n ** 2 + q ** 2 * h / 12) * 60          # deg/sqrt(h)
    n = spec["noise_density_ug_rthz"] * 1e-6 * STANDARD_GRAVITY_M_S2
    q = spec["quantization_sample_mg"] * 1e-3 * STANDARD_GRAVITY_M_S2
    return math.sqrt(n ** 2 + q ** 2 * h / 12) * 60              # m/s/sqrt(h)


def test_simulated_session_round_trip(run, session, tmp_path):
    out = tmp_path / "noise.yaml"
    res = run("noise", session, "-o", out)
    assert res.exit_code == 0, res.output
    doc = read_yaml_artefact(out, "noise_terms")
    cfg = yaml.safe_load(STATIC.read_text())
    assert doc["window"]["how"] == "whole" and doc["window"]["samples"] == 120_000
    for sensor, label in (("gyro", "angle_random_walk"), ("accel", "velocity_random_walk")):
        truth = _white_truth(cfg, sensor)
        for axis in "xyz":
            term = doc[sensor][axis][label]
            assert term["resolved"] and term["slope"] == -0.5
            # 4 standard uncertainties: 6 axes, no false alarm
            assert abs(term["value"] - truth) < 4 * term["std"], (sensor, axis, term, truth)
            for slow in ("bias_instability", "rate_random_walk"):
                assert not doc[sensor][axis][slow]["resolved"]
    # the identified sensor, fed back: the simulation takes the keys as they are written
    sets = doc["sensor_config"]["set"]
    assert any(s.startswith("gyro.noise_density_deg_rth=") for s in sets)
    again = tmp_path / "again.parquet"
    args = ["simulate", "calibration", "-c", STATIC, "--seed", 4, "-o", again, "-q"]
    for s in sets:
        args += ["--set", s]
    assert run(*args).exit_code == 0
    out2 = tmp_path / "again.yaml"
    assert run("noise", again, "-o", out2, "-q").exit_code == 0
    doc2 = read_yaml_artefact(out2, "noise_terms")
    for axis in "xyz":
        a, b = doc["gyro"][axis]["angle_random_walk"], doc2["gyro"][axis]["angle_random_walk"]
        # the fed-back density already holds the LSB's share: it is not counted twice
        # except through the config's own LSB, whose share is known
        lsb = _white_truth(cfg, "gyro") ** 2 - (cfg["gyro"]["noise_density_deg_s_rthz"] * 60) ** 2
        expected = math.sqrt(doc["sensor_config"]["gyro"]["noise_density_deg_rth"] ** 2 + lsb)
        assert abs(b["value"] - expected) < 4 * b["std"], (axis, a, b, expected)


def test_artefacts_and_their_names(run, session, tmp_path):
    out = tmp_path / "n.yaml"
    assert run("noise", session, "-o", out, "-q", "--set", "per_octave=2",
               "--set", "sensors=[gyro]").exit_code == 0
    curve = tmp_path / "n.curve.parquet"
    doc = read_yaml_artefact(out, "noise_terms")
    assert doc["curve_file"] == str(curve) and "accel" not in doc
    # a fresh process finds the curve's schema lazily (sinscli.io.schemas.SCHEMA_MODULES)
    info = subprocess.run([sys.executable, "-m", "sinscli", "info", str(curve)],
                          capture_output=True, text=True, cwd=REPO)
    assert info.returncode == 0, info.stderr
    assert "schema allan_curve v1" in info.stdout
    tab = read_table(curve)
    assert tab.units["adev_gyro_x"] == "rad/s" and tab.units["tau"] == "s"
    assert "adev_accel_x" not in tab.data.columns
    m = tab.data["m"].to_numpy()
    ratio = m[1:] / m[:-1]
    assert ratio.max() <= 2.0 and ratio[m[:-1] >= 4].max() <= 1.5    # two per octave
    d = tab.data
    assert np.all(d["adev_lo_gyro_x"] <= d["adev_gyro_x"]) and np.all(d["adev_gyro_x"]
                                                                      <= d["adev_hi_gyro_x"])
    assert tab.meta["terms_file"] == str(out) and tab.meta["confidence"] == 0.683
    # existing outputs need --force; the record is never an output
    res = run("noise", session, "-o", out)
    assert res.exit_code == 1 and "output exists" in res.output
    res = run("noise", session, "-o", tmp_path / "m.yaml", "--curve", session, "--force")
    assert res.exit_code == 1 and "the same file as the input" in res.output
    other = tmp_path / "elsewhere.parquet"
    assert run("noise", session, "-o", tmp_path / "m.yaml", "--curve", other,
               "-q").exit_code == 0 and other.exists()


def test_window_section_and_detection_choose_the_rows(run, session, tmp_path):
    a, b, c = (tmp_path / f"{k}.yaml" for k in "abc")
    assert run("noise", session, "--window", "100:400", "-o", a, "-q").exit_code == 0
    win = read_yaml_artefact(a, "noise_terms")["window"]
    assert win["how"] == "window" and win["stretches_s"] == [[100.0, 400.0]]
    assert win["samples"] == 30_001
    assert run("noise", session, "--section", "hold", "-o", b, "-q").exit_code == 0
    assert read_yaml_artefact(b, "noise_terms")["window"]["samples"] == 120_000
    assert run("noise", session, "--detect", "-o", c, "-q").exit_code == 0
    det = read_yaml_artefact(c, "noise_terms")["window"]
    assert det["how"] == "detected" and det["samples"] > 110_000


@pytest.mark.parametrize("args,message", [
    (("--window", "5:1"), "T1 must be after T0"),
    (("--window", "0:10", "--detect"), "give --window or --detect, not both"),
    (("--section", "nope"), "no section named 'nope'"),
    (("--set", "per_octave=0"), "--set per_octave=0"),
])
def test_bad_options_are_refused_in_one_line(run, session, tmp_path, args, message):
    res = run("noise", session, *args, "-o", tmp_path / "x.yaml")
    assert res.exit_code in (1, 2)
    assert message in res.output and "Traceback" not in res.output
    assert not (tmp_path / "x.yaml").exists()


def _imu(path, gyro, h, kind="rate", t=None, accel=None, akind="specific_force"):
    n = len(gyro)
    df = pd.DataFrame({"t": h * np.arange(n) if t is None else t})
    gunit = {"rate": "rad/s", "increment": "rad", "raw": "raw"}[kind]
    units = {"t": "s"}
    for i, ax in enumerate("xyz"):
        df[f"gyro_{ax}"] = gyro[:, i]
        units[f"gyro_{ax}"] = gunit
    if accel is not None:
        for i, ax in enumerate("xyz"):
            df[f"accel_{ax}"] = accel[:, i]
            units[f"accel_{ax}"] = {"specific_force": "m/s^2", "increment": "m/s"}[akind]
    write_table(path, df, "imu", units, {"gyro_kind": kind, "accel_kind": akind,
                                          "sample_interval_s": h, "frame": "enu-rfu"})
    return path


def test_increments_and_rates_give_one_curve(run, tmp_path):
    h = 0.005
    rng = np.random.default_rng(1)
    inc = np.stack([record(NoiseModel(white=1e-4, rrw=1e-6, bias=1e-3), h, 40_000, rng)
                    for _ in range(3)], axis=1)
    acc = 9.81 * h + 1e-3 * np.sqrt(h) * rng.standard_normal((40_000, 3))
    p1 = _imu(tmp_path / "inc.parquet", inc, h, "increment", accel=acc, akind="increment")
    p2 = _imu(tmp_path / "rate.parquet", inc / h, h, "rate", accel=acc / h)
    assert run("noise", p1, "-o", tmp_path / "i.yaml", "-q").exit_code == 0
    assert run("noise", p2, "-o", tmp_path / "r.yaml", "-q").exit_code == 0
    ci = read_table(tmp_path / "i.curve.parquet").data
    cr = read_table(tmp_path / "r.curve.parquet").data
    for col in ("adev_gyro_y", "adev_accel_z"):
        assert np.allclose(ci[col], cr[col], rtol=1e-9)


def test_refusals_name_the_fault(run, tmp_path):
    h = 0.01
    g = 1e-3 * np.random.default_rng(0).standard_normal((2000, 3))
    raw = _imu(tmp_path / "raw.parquet", g, h, "raw")
    res = run("noise", raw, "-o", tmp_path / "a.yaml")
    assert res.exit_code == 1 and "raw outputs" in res.output
    t = h * np.arange(2000)
    t[1200:] += 0.5                                            # a dropout of 50 samples
    gap = _imu(tmp_path / "gap.parquet", g, h, t=t)
    res = run("noise", gap, "-o", tmp_path / "b.yaml")
    assert res.exit_code == 1 and "row 1200" in res.output and "uniform sampling" in res.output
    tiny = _imu(tmp_path / "tiny.parquet", g[:4], h)
    res = run("noise", tiny, "-o", tmp_path / "c.yaml")
    assert res.exit_code == 1 and "at least 5" in res.output
    res = run("noise", tmp_path / "absent.parquet", "-o", tmp_path / "d.yaml")
    assert res.exit_code == 1 and "absent.parquet" in res.output

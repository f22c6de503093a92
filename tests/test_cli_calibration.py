"""CLI: `simulate calibration`, `import`, `calibrate` (and `--study`) as a user runs them;
exact error text, exit codes, no partial files."""

from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner

from sinscli.cli.main import cli

REPO = Path(__file__).resolve().parents[1]
CAL = REPO / "configs" / "calibration"
REAL = REPO / "configs" / "real"


def run(*args):
    return CliRunner().invoke(cli, [str(a) for a in args], catch_exceptions=False)


@pytest.mark.parametrize("args", [["simulate", "calibration"], ["import"], ["calibrate"]])
def test_help_has_example(args):
    res = run(*args, "--help")
    assert res.exit_code == 0 and "Example" in res.output


def test_simulate_then_calibrate(tmp_path):
    out = tmp_path / "s.parquet"
    res = run("simulate", "calibration", "--config", CAL / "spatial.yaml", "--seed", 3,
              "--set", "sample_rate_hz=10", "-o", out)
    assert res.exit_code == 0, res.output
    assert out.exists() and (tmp_path / "s.stand.parquet").exists()
    cal = tmp_path / "cal.yaml"
    res = run("calibrate", out, "-o", cal)
    assert res.exit_code == 0, res.output
    assert "method spatial on 8 positions" in res.output
    doc = yaml.safe_load(cal.read_text())
    assert doc["kind"] == "calibration" and doc["version"] == 1
    assert set(doc) >= {"accel", "gyro", "positions", "truth_comparison", "model"}
    assert len(doc["gyro"]["matrix"]) == 3 and doc["gyro"]["se_source"] == "residuals"
    assert doc["gyro"]["coverage_factor_95"] == pytest.approx(2.776, abs=1e-3)   # dof 4
    # same output again: refused without --force, accepted with it
    res = run("calibrate", out, "-o", cal)
    assert res.exit_code == 1 and "output exists (use --force to overwrite)" in res.output
    assert run("calibrate", out, "-o", cal, "--force", "-q").exit_code == 0
    # another method on the same session
    res = run("calibrate", out, "-o", tmp_path / "c2.yaml", "--method", "six_position")
    assert res.exit_code == 1
    assert "s.parquet: 0 static position(s), the six_position method needs at least 6 (each " \
           "IMU axis up and down); none with +x, -x, +y, -y, +z, -z up" in res.output


def test_bad_session_exit_1_no_partial_file(tmp_path):
    from sinscli.io import read_table, write_table

    out = tmp_path / "s.parquet"
    assert run("simulate", "calibration", "--config", CAL / "six_position.yaml", "--seed", 1,
               "--set", "sample_rate_hz=5", "-o", out, "-q").exit_code == 0
    t = read_table(out)
    # the session holds every position of the schedule for its whole dwell at 5 Hz
    schedule = yaml.safe_load((CAL / "six_position.yaml").read_text())
    assert t.data["section"].value_counts().to_dict() == {
        p["name"]: round(5 * p["duration_s"]) for p in schedule["positions"]}
    data = t.data.copy()
    data.loc[data["section"] == "z_a", "section"] = ""
    bad = tmp_path / "bad.parquet"
    units = t.meta["units"]
    write_table(bad, data, "imu", units, {k: v for k, v in t.meta.items() if k != "units"})
    cal = tmp_path / "cal.yaml"
    res = run("calibrate", bad, "-o", cal)
    assert res.exit_code == 1
    assert res.output.strip() == (f"Error: {bad}: section 'z_a' missing (schedule six_position "
                                  "needs x_p, x_a, y_p, y_a, z_p, z_a)")
    assert not cal.exists() and list(tmp_path.glob(".cal.yaml*")) == []


def test_usage_errors_exit_2(tmp_path):
    res = run("calibrate", "-o", tmp_path / "c.yaml")
    assert res.exit_code == 2 and "Missing argument 'SESSION'" in res.output
    res = run("calibrate", "--study", "-o", tmp_path / "r.parquet")
    assert res.exit_code == 2 and "--study needs --config" in res.output
    res = run("simulate", "calibration", "-o", tmp_path / "s.parquet")
    assert res.exit_code == 2 and "Missing option '--config'" in res.output
    res = run("calibrate", tmp_path / "x.parquet", "-o", tmp_path / "c.yaml", "--method", "magic")
    assert res.exit_code == 2


def test_missing_files_exit_1(tmp_path):
    res = run("calibrate", tmp_path / "none.parquet", "-o", tmp_path / "c.yaml")
    assert res.exit_code == 1 and f"{tmp_path / 'none.parquet'}: no such file" in res.output
    res = run("simulate", "calibration", "--config", tmp_path / "no.yaml", "-o",
              tmp_path / "s.parquet")
    assert res.exit_code == 1 and "no.yaml: no such file" in res.output
    assert not (tmp_path / "s.parquet").exists()


def test_study_cli(tmp_path):
    out = tmp_path / "accel_runs.parquet"
    res = run("calibrate", "--study", "--config", REPO / "configs" / "thesis" /
              "calibration_accel_aks05.yaml", "--seed", 1, "--set", "runs=10", "-o", out)
    assert res.exit_code == 0, res.output
    assert "RMS method error [m/s^2]" in res.output and "RMS check error" in res.output
    summary = tmp_path / "accel_runs.summary.yaml"
    doc = yaml.safe_load(summary.read_text())
    assert doc["kind"] == "calibration_study" and doc["runs"] == 10 and doc["seed"] == 1
    from sinscli.io import read_table

    runs = read_table(out)
    assert runs.meta["schema"] == "calibration_study_runs" and runs.units["err_rms"] == "m/s^2"
    res = run("calibrate", "--study", "--config", REPO / "configs" / "thesis" /
              "calibration_accel_aks05.yaml", "--set", "runs=1", "-o", tmp_path / "x.parquet")
    assert res.exit_code == 1 and "key 'runs' must be >= 2 (got 1)" in res.output


def test_import_and_calibrate_real(tmp_path):
    out = tmp_path / "f.parquet"
    res = run("import", REAL / "example_ferraris_session.csv", "--map",
              REPO / "configs" / "real" / "ferraris_mapping.yaml", "-o", out)
    assert res.exit_code == 0, res.output
    assert "10376 samples at 102.4 Hz, 9 section(s)" in res.output
    res = run("calibrate", out, "-o", tmp_path / "f.yaml")
    assert res.exit_code == 0 and "method ferraris on 9 positions" in res.output
    res = run("import", REAL / "example_ferraris_session.csv", "--map", tmp_path / "m.yaml",
              "-o", tmp_path / "g.parquet")
    assert res.exit_code == 1 and "m.yaml: no such file" in res.output

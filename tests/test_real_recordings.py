"""The real recordings through the whole pipeline, as mk/ch5.mk runs them:

- the Ferraris session imported, calibrated with its own calibration and each of its three
  hand turns integrated: one full turn each, the attitudes at the ends of a turn within 2°
  (about 12° on the x turn without the calibration);
- the hand-held VQF record imported, leveled on its static start (heading unknown), its
  gyro bias taken there and integrated: on the final rest (from 42 s) the vertical it
  predicts is within 2° of the accelerometers' (about 9° without the bias removed).

The rate gyros feed SAKS3h4 through the cubic rate-to-increment rule. The numbers measured
here are the ones configs/thesis/README.md reports."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from click.testing import CliRunner

from sinscli.cli.main import cli
from sinscli.io import read_table

REAL = Path(__file__).resolve().parents[1] / "configs" / "real"
SECTIONS = ("x_rot", "y_rot", "z_rot")


def _ok(*args):
    res = CliRunner().invoke(cli, [str(a) for a in args], catch_exceptions=False)
    assert res.exit_code == 0, res.output
    return res


def write_real_artefacts(run: Path) -> None:
    """The real-recording artefacts of mk/ch5.mk (and the Ferraris session and calibration
    of mk/calibration.mk) under ``run`` (also used by tests/test_report.py's whole report)."""
    cal_dir, real = run / "calibration", run / "ch5" / "real"
    cal_dir.mkdir(parents=True, exist_ok=True)
    real.mkdir(parents=True, exist_ok=True)
    session, cal = cal_dir / "ferraris_session.parquet", cal_dir / "ferraris_calibration.yaml"
    if not session.exists():
        _ok("import", REAL / "example_ferraris_session.csv", "--map", REAL / "ferraris_mapping.yaml",
            "-o", session, "-q")
    if not cal.exists():
        _ok("calibrate", session, "-o", cal, "-q")
    for s in SECTIONS:
        common = ("integrate", session, "-m", "SAKS3h4", "--section", s, "--rate-to-increment", "cubic")
        _ok(*common, "--calibration", cal, "-o", real / f"ferraris_{s}.calibrated.parquet", "-q")
        _ok(*common, "-o", real / f"ferraris_{s}.uncalibrated.parquet", "-q")
    vqf, al = real / "vqf.parquet", real / "vqf.alignment.yaml"
    _ok("import", REAL / "vqf_imu_data.npz", "--map", REAL / "vqf_mapping.yaml", "-o", vqf, "-q")
    _ok("align", vqf, "--latitude-deg", 49, "--heading", "unknown", "-o", al, "-q")
    common = ("integrate", vqf, "-m", "SAKS3h4", "--alignment", al, "--rate-to-increment", "cubic")
    _ok(*common, "--alignment-bias", "-o", real / "vqf.attitude.parquet", "-q")
    _ok(*common, "-o", real / "vqf.attitude_no_bias.parquet", "-q")


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    d = tmp_path_factory.mktemp("real")
    write_real_artefacts(d)
    return d


@pytest.mark.parametrize("section", SECTIONS)
def test_each_ferraris_turn_is_one_full_turn_with_its_calibration(run, section):
    from sinscli.report.chapter5 import section_turn

    cal = section_turn(read_table(run / "ch5" / "real" / f"ferraris_{section}.calibrated.parquet"))
    raw = section_turn(read_table(run / "ch5" / "real" / f"ferraris_{section}.uncalibrated.parquet"))
    assert math.degrees(cal["turn"]) == pytest.approx(360.0, abs=0.5)       # measured ≤ 0.03°
    assert math.degrees(cal["ends"]) < 2.0                                  # measured ≤ 0.07°
    # about the k axis, clockwise seen from above: −k
    k = "xyz".index(section[0])
    assert cal["axis"][k] == pytest.approx(-1.0, abs=0.01)
    assert math.degrees(raw["ends"]) > math.degrees(cal["ends"])
    if section == "x_rot":
        assert math.degrees(raw["ends"]) == pytest.approx(12.0, abs=1.0)     # the "about 12°"


def test_the_calibration_was_checked_against_the_session_layout(run):
    meta = read_table(run / "ch5" / "real" / "ferraris_x_rot.calibrated.parquet").meta
    c = meta["calibration"]
    assert c["layout_checked"] and c["record_layout"]["gyro_columns"] == ["gyr_x", "gyr_y", "gyr_z"]
    assert c["gyro"] == {"calibration_unit": "rad/s", "record_unit": "rad/s"}
    assert meta["span"]["section"] == "x_rot"
    assert meta["rate_to_increment"]["rule"] == "cubic"


def test_vqf_vertical_on_the_final_rest_agrees_with_leveling(run):
    from sinscli.report.chapter5 import rest_vertical_error

    real = run / "ch5" / "real"
    imu = read_table(real / "vqf.parquet")
    with_bias = math.degrees(rest_vertical_error(read_table(real / "vqf.attitude.parquet"), imu, 42.0))
    no_bias = math.degrees(rest_vertical_error(read_table(real / "vqf.attitude_no_bias.parquet"),
                                               imu, 42.0))
    assert with_bias < 2.0                    # measured 1.26°
    assert 6.0 < no_bias < 11.0               # measured 8.17° (the claim: about 9°)
    meta = read_table(real / "vqf.attitude.parquet").meta
    assert meta["gyro_bias"]["source"].startswith("alignment")
    assert meta["initial_attitude"]["source"].startswith("alignment")
    assert meta["time_base"]["criterion"].startswith("stamps within")


def test_vqf_with_the_earth_rate_and_an_unknown_heading_is_refused(run, tmp_path):
    real = run / "ch5" / "real"
    res = CliRunner().invoke(cli, ["integrate", str(real / "vqf.parquet"), "--alignment",
                                   str(real / "vqf.alignment.yaml"), "--earth-rate",
                                   "--rate-to-increment", "cubic", "-o", str(tmp_path / "a.parquet")])
    assert res.exit_code == 1 and "heading is unknown" in res.output
    assert not (tmp_path / "a.parquet").exists()


def test_trapezoid_and_cubic_agree_on_the_real_turns(run, tmp_path):
    """The conversion's own error on real hand turns (up to 900 °/s at 102.4 Hz): the two
    rules differ by far less than the 2° target."""
    from sinscli.report.chapter5 import section_turn

    session = run / "calibration" / "ferraris_session.parquet"
    cal = run / "calibration" / "ferraris_calibration.yaml"
    out = tmp_path / "t.parquet"
    _ok("integrate", session, "--section", "x_rot", "--rate-to-increment", "trapezoid",
        "--calibration", cal, "-o", out, "-q")
    trap = section_turn(read_table(out))
    cubic = section_turn(read_table(run / "ch5" / "real" / "ferraris_x_rot.calibrated.parquet"))
    assert abs(math.degrees(trap["turn"] - cubic["turn"])) < 0.5
    assert abs(math.degrees(trap["ends"] - cubic["ends"])) < 0.5


def test_the_real_report_items_say_the_targets_are_met(run, tmp_path):
    from sinscli.report.build import build_report

    names = ["real_ferraris_turns", "real_vqf_attitude"]
    summary = build_report(run, tmp_path / "report", items=names)
    for r in summary.results:
        assert r.status == "built", r.reason
        text = " ".join(r.output.measured)
        assert "MISSED" not in text and ": met" in text, text
        assert (tmp_path / "report" / f"{r.item.name}.png").stat().st_size > 1000

"""An alignment belongs to the outputs it was made on.

`align --calibration` corrects the outputs before leveling, and the alignment records which
calibration (by its coefficients' digest); `integrate` refuses an alignment made on outputs
corrected otherwise than its own — raw alignment with a calibrated integration (the tilt
would carry the accelerometer bias and the gyro bias be removed twice), calibrated
alignment with a raw integration, or two different calibrations. The truth here is the
simulated session's true specific force: leveling on calibrated outputs must point the
attitude's vertical along it; leveling on raw ones is off by about bias/g.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

import sinscli
from sinscli.alignment import read_alignment
from sinscli.artefacts import Attitude
from sinscli.cli.main import cli
from sinscli.io.schemas import T

REPO = Path(__file__).resolve().parents[1]


def _run(*args, code=0):
    res = CliRunner().invoke(cli, [str(a) for a in args])
    assert res.exit_code == code, res.output
    return res.output


@pytest.fixture(scope="module")
def session(tmp_path_factory):
    d = tmp_path_factory.mktemp("alcal")
    _run("simulate", "calibration", "-c", REPO / "configs/calibration/six_position.yaml",
         "--seed", 3, "--set", "stand.positioning_error_deg=0", "-o", d / "six.parquet")
    _run("calibrate", d / "six.parquet", "-o", d / "cal.yaml")
    _run("align", d / "six.parquet", "--calibration", d / "cal.yaml", "--latitude-deg", 50,
         "-o", d / "al.yaml")
    _run("align", d / "six.parquet", "--latitude-deg", 50, "-o", d / "al_raw.yaml")
    return d


def _vertical_error_deg(record, alignment) -> float:
    """Angle between the alignment's vertical in body axes and the true specific force
    averaged over its window."""
    rec = sinscli.Record.load(record)
    w = alignment.window
    inside = (rec.data[T] >= w.t_start_s) & (rec.data[T] <= w.t_end_s)
    f = rec.data.loc[inside, ["truth_accel_x", "truth_accel_y", "truth_accel_z"]].mean()
    f = f.to_numpy() / np.linalg.norm(f.to_numpy())
    up = alignment.dcm.T @ [0.0, 0.0, 1.0]
    return float(np.degrees(np.arccos(min(f @ up, 1.0))))


def test_leveling_on_calibrated_outputs_points_along_true_gravity(session):
    al = read_alignment(session / "al.yaml")
    raw = read_alignment(session / "al_raw.yaml")
    assert al.calibration["file"] == str(session / "cal.yaml") and raw.calibration is None
    # the six-position config's accelerometer bias is 0.3/-0.2/0.45 m/s², scales 1 %, and
    # the stand is exact here: raw leveling errs by about |b_horizontal|/g (2.5°),
    # calibrated by the calibration's residuals (0.001° measured)
    assert _vertical_error_deg(session / "six.parquet", al) < 0.01
    assert _vertical_error_deg(session / "six.parquet", raw) > 1.0


@pytest.mark.parametrize("alignment, calibration, message", [
    ("al_raw.yaml", "cal.yaml", "align with --calibration"),
    ("al.yaml", None, "give --calibration"),
    ("al.yaml", "other.yaml", "align and integrate with the same calibration"),
])
def test_integrate_refuses_an_alignment_of_other_outputs(session, tmp_path, alignment,
                                                         calibration, message):
    doc = yaml.safe_load((session / "cal.yaml").read_text())
    doc["accel"]["bias"][0] += 0.01
    (session / "other.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
    args = ["integrate", session / "six.parquet", "-m", "poisson-rk4", "--alignment",
            session / alignment, "--section", "x_p", "-o", tmp_path / "att.parquet"]
    args += ["--calibration", session / calibration] if calibration else []
    out = _run(*args, code=1)
    assert message in out and str(session / alignment) in out
    assert not (tmp_path / "att.parquet").exists()


def test_matching_alignment_and_calibration_integrate(session, tmp_path):
    _run("integrate", session / "six.parquet", "-m", "poisson-rk4", "--calibration",
         session / "cal.yaml", "--alignment", session / "al.yaml", "--alignment-bias",
         "--section", "x_p", "-o", tmp_path / "att.parquet")
    assert Attitude.load(tmp_path / "att.parquet").meta["calibration"]["digest"] == \
        read_alignment(session / "al.yaml").calibration["digest"]


def test_integration_starts_on_the_alignment_window_and_open_windows_run_to_the_end(tmp_path):
    """The real Ferraris session: its calibrated alignment's window is not at 0 s."""
    real = REPO / "configs/real"
    _run("import", real / "example_ferraris_session.csv", "--map", real / "ferraris_mapping.yaml",
         "-o", tmp_path / "rec.parquet")
    _run("calibrate", tmp_path / "rec.parquet", "-o", tmp_path / "cal.yaml")
    _run("align", tmp_path / "rec.parquet", "--calibration", tmp_path / "cal.yaml", "-o",
         tmp_path / "al.yaml")
    al = read_alignment(tmp_path / "al.yaml")
    assert al.window.t_start_s > 1.0
    common = ["integrate", tmp_path / "rec.parquet", "-m", "poisson-rk4", "--calibration",
              tmp_path / "cal.yaml", "--alignment", tmp_path / "al.yaml"]
    out = _run(*common, "-o", tmp_path / "att.parquet")
    att = Attitude.load(tmp_path / "att.parquet")
    rec = sinscli.Record.load(tmp_path / "rec.parquet")
    assert "on the alignment's static window" in out
    assert att.meta["span"]["from_alignment_s"] == pytest.approx(al.window.t_start_s)
    assert att.t[0] == pytest.approx(al.window.t_start_s, abs=rec.sample_interval_s)
    # poisson-rk4 steps over two samples: the last may be left
    assert att.t[-1] == pytest.approx(rec.t[-1], abs=2 * rec.sample_interval_s)
    later = al.window.t_start_s + 1.0
    _run(*common, "--window", f"{later}:", "-o", tmp_path / "open.parquet")
    t = Attitude.load(tmp_path / "open.parquet").t
    assert t[0] == pytest.approx(later, abs=rec.sample_interval_s)
    assert t[-1] == pytest.approx(rec.t[-1], abs=2 * rec.sample_interval_s)


def test_a_calibrated_record_carries_its_calibration_into_the_alignment(session, tmp_path):
    _run("calibrate", "apply", session / "cal.yaml", session / "six.parquet", "-o",
         tmp_path / "calibrated.parquet")
    _run("align", tmp_path / "calibrated.parquet", "--latitude-deg", 50, "-o", tmp_path / "a.yaml")
    assert read_alignment(tmp_path / "a.yaml").calibration["digest"] == \
        read_alignment(session / "al.yaml").calibration["digest"]
    _run("integrate", tmp_path / "calibrated.parquet", "-m", "poisson-rk4", "--alignment",
         tmp_path / "a.yaml", "--window", "0:60", "-o", tmp_path / "att.parquet")
    doc = yaml.safe_load((session / "cal.yaml").read_text())
    doc["gyro"]["bias"][2] += 1e-4
    (tmp_path / "other.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
    out = _run("align", tmp_path / "calibrated.parquet", "--calibration", tmp_path / "other.yaml",
               "-o", tmp_path / "b.yaml", "--latitude-deg", 50, code=1)
    assert "whose coefficients differ" in out and not (tmp_path / "b.yaml").exists()


def test_an_alignment_whose_window_is_not_in_the_record_is_named(session, tmp_path):
    _run("simulate", "motion", "--set", "duration=2", "-o", tmp_path / "m.parquet")
    out = _run("integrate", tmp_path / "m.parquet", "-m", "poisson-rk4", "--alignment",
               session / "al_raw.yaml", "-o", tmp_path / "a.parquet", code=1)
    assert "is not in this record" in out or "another record" in out, out

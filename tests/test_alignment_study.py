"""The many-seed alignment study: observed RMS errors (against the simulation's exact truth)
within a factor 1.5 of the RMS of the predicted limits, with the expected trends — heading
error falling with the window for gyrocompassing classes, tilt set by the accelerometer
bias, a MEMS gyro never gyrocompassing."""

import numpy as np
import pytest

from sinscli.alignment.study import AlignmentStudyConfig, run_study
from sinscli.config import load_config
from sinscli.errors import ConfigError

CONFIG = "configs/alignment/study.yaml"


@pytest.fixture(scope="module")
def study():
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / CONFIG
    cfg = load_config(path, AlignmentStudyConfig, {"runs": 40, "windows_s": [30.0, 150.0]})
    return run_study(cfg, np.random.default_rng(11))


def rows(study, cls):
    return sorted((r for r in study["rows"] if r["class"] == cls), key=lambda r: r["window_s"])


def test_observed_within_a_factor_1_5_of_predicted(study):
    checked = 0
    for r in study["rows"]:
        for angle, ratio in r["observed_over_predicted"].items():
            if ratio is None:
                continue
            assert 1 / 1.5 < ratio < 1.5, (r["class"], r["window_s"], angle, ratio)
            checked += 1
    assert checked == 2 * 3 + 2 * 3 + 2 * 2       # navigation, tactical: 3 angles; mems: 2


def test_trends(study):
    nav, tac, mems = rows(study, "navigation"), rows(study, "tactical"), rows(study, "mems")
    for cls in (nav, tac):
        assert all(r["gyrocompassed"] == r["runs"] for r in cls)
        assert cls[1]["predicted_rms_deg"]["heading"] < 0.7 * cls[0]["predicted_rms_deg"]["heading"]
        assert cls[1]["observed_rms_deg"]["heading"] < cls[0]["observed_rms_deg"]["heading"]
        # the tilt is set by the accelerometer bias: the same for both windows
        assert cls[1]["predicted_rms_deg"]["roll"] == pytest.approx(
            cls[0]["predicted_rms_deg"]["roll"], rel=0.02)
    assert nav[0]["observed_rms_deg"]["heading"] < 0.5            # degrees, 30 s, RL-28
    assert tac[0]["observed_rms_deg"]["heading"] > 5 * nav[0]["observed_rms_deg"]["heading"]
    # tilt ≈ accelerometer bias instability / g: 50 ug, 200 ug, 2 mg
    for cls, ug in ((nav, 50), (tac, 200), (mems, 2000)):
        assert cls[0]["predicted_rms_deg"]["pitch"] == pytest.approx(
            np.degrees(ug * 1e-6 * 9.80665 / 9.81), rel=0.05)
    for r in mems:
        assert r["gyrocompassed"] == 0 and r["observed_rms_deg"]["heading"] is None
        assert r["predicted_rms_deg"]["heading"] > 180.0          # what gyrocompassing would give


def test_per_run_entries(study):
    runs = study["runs"]
    assert len(runs) == 40 * 3 * 2
    assert {r["heading"] for r in runs if r["class"] == "mems"} == {"unknown"}


def test_bad_study_configs():
    with pytest.raises(ConfigError, match="not a whole number of samples"):
        load_config(None, AlignmentStudyConfig, {"windows_s": [30.005]})
    with pytest.raises(ConfigError, match="names repeat"):
        load_config(None, AlignmentStudyConfig, {"classes": [{"name": "a"}, {"name": "a"}]})


def test_report_table_from_the_study_artefact(study, tmp_path):
    """The report item reads the study artefact `sinscli align --study` writes."""
    from sinscli.io import write_yaml_artefact
    from sinscli.report.build import BUILT, run_item
    from sinscli.report.registry import discover_items

    run = tmp_path / "run"
    (run / "ch5").mkdir(parents=True)
    write_yaml_artefact(run / "ch5" / "alignment_study.yaml", "alignment_study", study)
    item = discover_items()["ch5_alignment_accuracy"]
    (tmp_path / "out").mkdir()
    res = run_item(item, run, tmp_path / "out")
    assert res.status == BUILT, res.reason
    md = (tmp_path / "out" / "ch5_alignment_accuracy.md").read_text()
    assert "| mems | 30 | 40 | 0 |" in md and "unknown" in md and "> 180" in md
    assert "within a factor 1.5 of the theoretical limits" in md
    assert "far below the alignment errors\": reproduced" in md


def write_study_artefact(run_dir):
    """A small alignment-study artefact where the report expects it (for tests of the whole
    report, tests/test_report.py): two classes, two windows, numbers of the right size."""
    from sinscli.io import write_yaml_artefact

    rows = []
    for cls, tilt, heading, n in (("navigation", 0.0029, (0.26, 0.12), 10),
                                  ("mems", 0.115, (2150.0, 2150.0), 0)):
        for w, h in zip((30.0, 100.0), heading):
            rows.append({"class": cls, "window_s": w, "runs": 10, "gyrocompassed": n,
                         "predicted_rms_deg": {"roll": tilt, "pitch": tilt, "heading": h},
                         "observed_rms_deg": {"roll": 1.05 * tilt, "pitch": 0.95 * tilt,
                                              "heading": 1.1 * h if n else None},
                         "observed_over_predicted": {"roll": 1.05, "pitch": 0.95,
                                                     "heading": 1.1 if n else None}})
    (run_dir / "ch5").mkdir(parents=True, exist_ok=True)
    write_yaml_artefact(run_dir / "ch5" / "alignment_study.yaml", "alignment_study", {
        "study": {"name": "test", "runs": 10, "windows_s": [30.0, 100.0], "latitude_deg": 50.45,
                  "tilt_sigma_deg": 2.0}, "units": {"angles": "deg"}, "rows": rows})

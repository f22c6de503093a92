"""`sinscli align` and the alignment artefact: round trip through read_alignment, damaged or
inconsistent files refused by name, the command's refusals in one line, and --study."""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from sinscli.alignment import read_alignment
from sinscli.errors import ArtefactError

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def cli(run, monkeypatch):
    monkeypatch.chdir(ROOT)
    return run


@pytest.fixture
def record(cli, tmp_path):
    out = tmp_path / "rot.parquet"
    r = cli("simulate", "stand", "-c", "configs/thesis/ch5_rotation_z.yaml", "--seed", "1",
            "--set", "sample_rate_hz=200", "--set", "segments=[{kind: static, duration_s: 30},"
            " {kind: rotation, duration_s: 1, rate_deg_s: [0, 0, 89.967]}, {kind: static, "
            "duration_s: 5}]", "-o", out, "-q")
    assert r.exit_code == 0, r.output
    return out


def test_align_writes_an_artefact_read_alignment_reads(cli, record, tmp_path):
    out = tmp_path / "a.yaml"
    r = cli("align", record, "--window", "0:30", "-o", out)
    assert r.exit_code == 0, r.output
    assert "heading gyrocompass" in r.output and "expected 1σ" in r.output
    a = read_alignment(out)
    assert a.heading == "gyrocompass" and a.frame == "enu-rfu"
    assert a.window.samples == 6000 and a.window.found == "given"
    assert a.latitude == pytest.approx(math.radians(50.45))
    doc = yaml.safe_load(out.read_text())
    assert doc["kind"] == "alignment" and doc["version"] == 1
    for key in ("dcm", "quaternion", "euler_deg", "frame", "latitude_deg", "window",
                "gyro_bias_rad_s", "accel_mean_m_s2", "heading", "expected_accuracy_deg",
                "detector", "source"):
        assert key in doc
    assert doc["source"] == str(record)
    assert np.degrees(a.euler[0]) == pytest.approx(30.0, abs=0.5)
    assert a.expected_accuracy["heading"] > a.expected_accuracy["roll"] > 0
    # `sinscli info` knows the kind
    r = cli("info", out)
    assert r.exit_code == 0 and "kind 'alignment', version 1" in r.output


def test_detected_given_heading_and_unknown(cli, record, tmp_path):
    r = cli("align", record, "-o", tmp_path / "d.yaml", "-q")
    assert r.exit_code == 0 and r.output == ""
    d = read_alignment(tmp_path / "d.yaml")
    # at rest until 30 s: the detector's 0.5 s windows end within half a window of it
    assert d.window.found == "detected" and 29.75 - 0.01 <= d.window.t_end_s < 30
    r = cli("align", record, "--heading-deg", "330", "-o", tmp_path / "g.yaml", "-q")
    g = read_alignment(tmp_path / "g.yaml")
    assert g.heading == "given" and np.degrees(g.euler[0]) == pytest.approx(30.0)
    r = cli("align", record, "--heading", "unknown", "-o", tmp_path / "u.yaml", "-q")
    u = read_alignment(tmp_path / "u.yaml")
    assert u.heading == "unknown" and u.to_dict()["heading_deg"] is None


@pytest.mark.parametrize("args,message", [
    (["--window", "29:32"], "is not static: gyro rate"),
    (["--window", "0:30", "--latitude-deg", "89", "--heading", "gyrocompass"], "pole"),
    (["--set", "detector.min_duration_s=40"], "no static window of at least 40 s"),
])
def test_refusals_are_one_line(cli, record, tmp_path, args, message):
    out = tmp_path / "x.yaml"
    if message == "pole":       # a record made at 89° (another latitude than the record's
        record = tmp_path / "pole.parquet"           # metadata is refused as such)
        assert cli("simulate", "stand", "-c", "configs/thesis/ch5_rotation_z.yaml", "--seed",
                   "1", "--set", "sample_rate_hz=200", "--set", "site.latitude_deg=89",
                   "--set", "segments=[{kind: static, duration_s: 30}]", "-o", record,
                   "-q").exit_code == 0
    r = cli("align", record, *args, "-o", out)
    assert r.exit_code == 1, r.output
    assert message in r.output and len(r.output.strip().splitlines()) == 1
    assert not out.exists()


@pytest.mark.parametrize("args,message", [
    (["--window", "5"], "is not T0:T1"),
    (["--window", "5:1"], "T1 must be after T0"),
    (["--seed", "1"], "--seed applies to --study only"),
])
def test_usage_errors(cli, record, tmp_path, args, message):
    r = cli("align", record, *args, "-o", tmp_path / "x.yaml")
    assert r.exit_code == 2 and message in r.output


def test_study_command(cli, tmp_path):
    out = tmp_path / "s.yaml"
    r = cli("align", "--study", "-c", "configs/alignment/study.yaml", "--seed", "3", "--set",
            "runs=3", "--set", "windows_s=[10]", "-o", out, "-q")
    assert r.exit_code == 0, r.output
    from sinscli.io import read_yaml_artefact

    doc = read_yaml_artefact(out, "alignment_study")
    assert doc["seed"] == 3 and len(doc["rows"]) == 3
    r = cli("align", "--study", "-o", out, "--force")
    assert r.exit_code == 2 and "--study needs --config" in r.output
    r = cli("align", "-o", out)
    assert r.exit_code == 2 and "Missing argument 'RECORD'" in r.output


def _edit(src, dst, fn):
    doc = yaml.safe_load(src.read_text())
    fn(doc)
    dst.write_text(yaml.safe_dump(doc, sort_keys=False))
    return dst


def test_damaged_artefacts_are_refused(cli, record, tmp_path):
    good = tmp_path / "a.yaml"
    assert cli("align", record, "--window", "0:30", "-o", good, "-q").exit_code == 0

    def skew(d):
        d["dcm"][0][0] += 1e-3

    def flip(d):
        d["quaternion"] = [-d["quaternion"][0], *d["quaternion"][1:]]

    def yaw(d):
        d["euler_deg"]["yaw"] += 1.0

    def heading(d):
        d["heading"] = "compass"

    def cut(d):
        del d["gyro_bias_rad_s"]

    for fn, message in ((skew, "not orthonormal"), (flip, "disagree"), (yaw, "disagree"),
                        (heading, "key 'heading' is 'compass'"), (cut, "gyro_bias_rad_s")):
        bad = _edit(good, tmp_path / f"{fn.__name__}.yaml", fn)
        with pytest.raises(ArtefactError, match=message):
            read_alignment(bad)
    with pytest.raises(ArtefactError, match="this is a calibration file \\(kind: calibration"):
        read_alignment(_edit(good, tmp_path / "k.yaml", lambda d: d.update(kind="calibration")))
    text = good.read_text()
    (tmp_path / "short.yaml").write_text(text[: text.index("heading_reason")])
    with pytest.raises(ArtefactError, match="damaged alignment artefact"):
        read_alignment(tmp_path / "short.yaml")

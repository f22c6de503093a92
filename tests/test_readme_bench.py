"""The README's "Calibrate on the bench you have" commands run as written, in a new user's
empty folder (the repository's configs beside it), and end with what the text says: a
raw-count session calibrated without overrides, applied, aligned and integrated; a
stand-free session simulated and calibrated."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import yaml
from click.testing import CliRunner

from sinscli.cli.main import cli

REPO = Path(__file__).resolve().parents[1]


def _commands() -> list[list[str]]:
    text = (REPO / "README.md").read_text(encoding="utf-8")
    section = text.split("### Calibrate on the bench you have", 1)[1].split("\n### ", 1)[0]
    lines = [ln[4:] for ln in section.splitlines() if ln.startswith("    ")]
    joined = re.sub(r"\\\n\s*", " ", "\n".join(lines))
    out = []
    for line in joined.splitlines():
        line = line.split("#", 1)[0].strip()
        if line.startswith("sinscli "):
            out.append(shlex.split(line)[1:])
    return out


def test_the_bench_tour_runs_as_written(tmp_path, monkeypatch):
    (tmp_path / "configs").symlink_to(REPO / "configs")
    monkeypatch.chdir(tmp_path)
    commands = _commands()
    assert [c[0] for c in commands] == ["import", "calibrate", "calibrate", "align", "integrate",
                                       "simulate", "calibrate"]
    for args in commands:
        res = CliRunner().invoke(cli, args, catch_exceptions=False)
        assert res.exit_code == 0, (args, res.output)
        assert "--no-check" not in args
    cal = yaml.safe_load((tmp_path / "counts_cal.yaml").read_text())
    assert cal["accel"]["hold_norm_error"]["rms_m_s2"] <= 1e-3
    assert all(v["status"] != "overridden" for v in cal["plausibility"].values())
    hand = yaml.safe_load((tmp_path / "hand_cal.yaml").read_text())
    assert hand["multipose"]["poses_found"] == 30 and "g_sensitivity" in hand["gyro"]
    assert (tmp_path / "att.parquet").is_file()

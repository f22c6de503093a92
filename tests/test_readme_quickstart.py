"""The README's MEMS quick-start runs as written in a new user's empty folder (the
repository's configs beside it) and ends with a PNG of the attitude and its CSV — and the
attitude is right where an independent sensor can tell: on every pose the hand held still,
the gravity direction the integrated attitude predicts in body axes, ``Cᵀ e_up``, lies
within 3° of the direction the calibrated accelerometers measure there (they enter the
integration only through the alignment, at the first pose)."""

from __future__ import annotations

import csv
import re
import shlex
from pathlib import Path

import numpy as np
from click.testing import CliRunner

import sinscli
from sinscli.artefacts import Attitude
from sinscli.cli.main import cli

REPO = Path(__file__).resolve().parents[1]
#: the poses the hand held still in the imucal session (its sections JSON); the x/y/z_rot
#: sections are turns and are not judged
POSES = ("x_p", "x_a", "y_p", "y_a", "z_p", "z_a")


def _commands() -> list[list[str]]:
    text = (REPO / "README.md").read_text(encoding="utf-8")
    section = text.split("### MEMS quick-start", 1)[1].split("\n### ", 1)[0]
    lines = [ln[4:] for ln in section.splitlines() if ln.startswith("    ")]
    joined = re.sub(r"\\\n\s*", " ", "\n".join(lines))
    return [shlex.split(ln)[1:] for ln in joined.splitlines() if ln.startswith("sinscli ")]


def test_mems_quick_start_runs_as_written_and_levels_every_pose(tmp_path, monkeypatch):
    (tmp_path / "configs").symlink_to(REPO / "configs")
    monkeypatch.chdir(tmp_path)
    commands = _commands()
    assert [c[0] for c in commands] == ["import", "calibrate", "align", "integrate", "plot",
                                       "export"]
    for args in commands:
        res = CliRunner().invoke(cli, args, catch_exceptions=False)
        assert res.exit_code == 0, (args, res.output)
        assert "--no-check" not in args and "--earth-rate" not in args
    assert (tmp_path / "mems_attitude.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with open(tmp_path / "mems_attitude.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["t_s", "yaw_deg", "pitch_deg", "roll_deg"] and len(rows) > 1000

    rec = sinscli.Calibration.load("mems_cal.yaml").apply(sinscli.Record.load("mems.parquet"))
    att = Attitude.load("mems_att.parquet")
    f, t = rec.specific_force, rec.t
    angles = {}
    for name in POSES:
        a, b = rec.sections[name]
        lo, hi = a + (b - a) // 4, b - (b - a) // 4        # the middle half of the hold
        inside = (att.t >= t[lo]) & (att.t <= t[hi - 1])
        assert inside.sum() > 50, name
        measured = f[lo:hi].mean(axis=0)
        predicted = np.einsum("nji,j->ni", att.dcm[inside], [0.0, 0.0, 1.0]).mean(axis=0)
        cos = measured @ predicted / np.linalg.norm(measured) / np.linalg.norm(predicted)
        angles[name] = float(np.degrees(np.arccos(min(cos, 1.0))))
    # measured on the development VM: 0.003° on the aligned pose, 1.4–2.4° after one to
    # five hand turns (the calibrated gyros' residual scale and misalignment errors)
    assert angles["x_p"] < 0.05, angles
    assert max(angles.values()) < 3.0, angles

"""docs/api.md: every ```python block runs as written (in a fresh folder where
``configs/`` is the repository's), and the numbers it prints agree with what is known
independently of sinscli: the Ferraris IMU's gyro bias within its data sheet's zero-rate
offset, gravity vertical through the integrated attitude at the end of the hand motion,
a calibrated static hold reading ±g, a constant rate integrated to rate × time."""

import contextlib
import io
import os
import re
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]
DOC = REPO / "docs" / "api.md"
BLOCKS = re.findall(r"```python\n(.*?)```", DOC.read_text(encoding="utf-8"), flags=re.S)


def _run(code: str, folder: Path) -> tuple[dict, str]:
    (folder / "configs").symlink_to(REPO / "configs")
    out = io.StringIO()
    namespace: dict = {"__name__": "__doc_example__"}
    old = os.getcwd()
    os.chdir(folder)
    try:
        with contextlib.redirect_stdout(out):
            exec(compile(code, str(DOC), "exec"), namespace)
    finally:
        os.chdir(old)
    return namespace, out.getvalue()


def test_the_page_has_its_examples():
    assert len(BLOCKS) >= 5
    first = BLOCKS[0].strip().splitlines()
    assert len(first) <= 10, "the notebook example must stay ten lines of Python"


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_block_runs(index, tmp_path):
    ns, printed = _run(BLOCKS[index], tmp_path)
    assert printed.strip(), "every example prints what a user would check"
    check = CHECKS.get(index)
    if check is not None:
        check(ns, printed)


def _ferraris(ns, printed):
    # BMI160 data sheet: zero-rate offset within ±3 °/s; a hand-held MEMS reads well under 1
    bias_deg_s = np.degrees(ns["cal"].gyro.bias)
    assert np.all(np.abs(bias_deg_s) < 3.0) and np.abs(bias_deg_s).max() > 0.05
    # gravity through the attitude integrated over 100 s of hand motion (three full turns
    # at up to 900 °/s): vertical within a few degrees, and of the magnitude g = 9.81
    # the upstream conversion used
    assert ns["tilt_deg"] < 3.0
    assert abs(np.linalg.norm(ns["up"]) - 9.81) < 0.05
    # each calibrated static hold reads ±g along its axis (k_p: +k up, k_a: -k up)
    rec = ns["rec"]
    f = rec.specific_force
    for name, (a, b) in rec.sections.items():
        if name.endswith("_rot"):
            continue
        axis = "xyz".index(name[0])
        mean = f[a:b].mean(axis=0)
        assert abs(mean[axis] - (9.81 if name.endswith("_p") else -9.81)) < 0.1, name
    # the alignment saw a MEMS gyro that cannot sense the Earth's rate
    assert ns["al"].heading == "unknown"
    assert "tilt at the end" in printed


def _constant_rate(ns, printed):
    att = ns["att"]
    yaw = att.euler_deg[:, 0]
    # right-handed about z (Up) at 10 °/s from t = 0.01 s
    assert np.allclose(yaw, 10.0 * (att.t - att.t[0]), atol=1e-9)


def _coning(ns, printed):
    assert np.abs(ns["att"].errors[:, 3]).max() < 1e-6


def _session(ns, printed):
    # the estimates against the truth the simulation drew, within 5 standard errors
    cal = ns["cal"]
    for triad in ("accel", "gyro"):
        err = getattr(cal, triad).bias - np.asarray(ns["truth"][triad]["bias"])
        assert np.all(np.abs(err) <= 5 * getattr(cal, triad).bias_se), triad
    reread = printed.strip().splitlines()[-1]
    assert np.allclose(np.array(reread.strip("[]").split(), float), cal.accel.bias, rtol=1e-7)


def _errors(ns, printed):
    assert "file: configs/real/no_such_record.parquet" in printed
    assert "option: method value: no-such-method" in printed


CHECKS = {0: _ferraris, 1: _constant_rate, 2: _coning, 3: _session, 4: _errors}

"""`integrate --continue-from`: the attitude carried across the gap of a split import.

The truth is closed form: the body turns at a constant rate about z for 1 s, rests (the
logger drops 40 samples while it rests), then turns at a constant rate about x. Segment
2 integrated from segment 1's last attitude must end at ``Rz(ω_z · 1 s) Rx(ω_x · T)``;
the rest makes carrying the attitude unchanged across the gap exact.
"""

from __future__ import annotations

import numpy as np
import pytest
from click.testing import CliRunner

from sinscli.artefacts import Attitude
from sinscli.cli.main import cli

H = 0.005
WZ, WX = 0.2, 0.3                      # rad/s


def _rates(t):
    w = np.zeros((len(t), 3))
    w[t < 1.0, 2] = WZ
    w[t >= 1.5, 0] = WX
    return w


def _write(folder, name="rec", n=600, bias=None):
    t = np.arange(n) * H
    keep = (t < 1.1) | (t >= 1.3)                 # the gap lies inside the rest
    w = _rates(t) if bias is None else np.zeros((n, 3)) + bias
    lines = ["t_s,gx,gy,gz,ax,ay,az"]
    lines += [",".join(repr(float(v)) for v in (t[i], *w[i])) + ",0,0,9.81"
              for i in np.flatnonzero(keep)]
    (folder / f"{name}.csv").write_text("\n".join(lines) + "\n")
    (folder / "map.yaml").write_text(
        "columns: {time: t_s, gyro: [gx, gy, gz], accel: [ax, ay, az]}\n"
        "gyro_unit: rad/s\naccel_unit: m/s^2\ntime_unit: s\n")
    res = CliRunner().invoke(cli, ["import", str(folder / f"{name}.csv"), "--map",
                                   str(folder / "map.yaml"), "--split-gaps", "-o",
                                   str(folder / f"{name}.parquet")])
    assert res.exit_code == 0, res.output
    return t


def _integrate(folder, record, out, *extra, code=0, method="poisson-rk4-hold"):
    res = CliRunner().invoke(cli, ["integrate", str(folder / record), "-m", method,
                                   "-o", str(folder / out), *map(str, extra)])
    assert res.exit_code == code, res.output
    return res.output


def _rot(axis, angle):
    c, s = np.cos(angle), np.sin(angle)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    r = np.eye(3)
    r[i, i] = r[j, j] = c
    r[i, j], r[j, i] = -s, s
    return r


def test_segment_two_continues_segment_one_to_the_closed_form(tmp_path):
    t = _write(tmp_path)
    _integrate(tmp_path, "rec.seg1.parquet", "a1.parquet")
    out = _integrate(tmp_path, "rec.seg2.parquet", "a2.parquet", "--continue-from",
                     tmp_path / "a1.parquet")
    assert "carried from" in out and "gap unchanged" in out
    att = Attitude.load(tmp_path / "a2.parquet")
    t_end = att.t[-1]
    # body -> reference: the z turn first (1 s at WZ), then the x turn since t = 1.5 s
    truth = _rot(2, WZ * 1.0) @ _rot(0, WX * (t_end - 1.5))
    assert np.abs(att.dcm[-1] - truth).max() < 1e-9
    assert att.meta["record"]["segment"]["index"] == 2
    assert t_end == pytest.approx(t[-1], abs=H)


def test_refused_out_of_order_from_another_recording_or_cut_short(tmp_path):
    _write(tmp_path)
    _integrate(tmp_path, "rec.seg1.parquet", "a1.parquet")
    _integrate(tmp_path, "rec.seg2.parquet", "a2.parquet", "--continue-from",
               tmp_path / "a1.parquet")
    out = _integrate(tmp_path, "rec.seg2.parquet", "x.parquet", "--continue-from",
                     tmp_path / "a2.parquet", code=1)
    assert "ends segment 2, but this record is segment 2" in out
    other = tmp_path / "other"
    other.mkdir()
    _write(other, name="rec2")
    out = _integrate(other, "rec2.seg2.parquet", "x.parquet", "--continue-from",
                     tmp_path / "a1.parquet", code=1)
    assert "another recording" in out
    _integrate(tmp_path, "rec.seg1.parquet", "short.parquet", "--window", "0:0.5")
    out = _integrate(tmp_path, "rec.seg2.parquet", "x.parquet", "--continue-from",
                     tmp_path / "short.parquet", code=1)
    assert "before its segment does" in out
    assert not (tmp_path / "x.parquet").exists() and not (other / "x.parquet").exists()


def test_a_later_start_and_segment_one_are_refused_long_updates_are_not(tmp_path):
    _write(tmp_path)
    _integrate(tmp_path, "rec.seg1.parquet", "a1.parquet")
    out = _integrate(tmp_path, "rec.seg2.parquet", "x.parquet", "--continue-from",
                     tmp_path / "a1.parquet", "--window", "2.0:", code=1)
    assert "the measured rotation in between would be lost" in out
    out = _integrate(tmp_path, "rec.seg1.parquet", "x.parquet", "--continue-from",
                     tmp_path / "a1.parquet", code=1)
    assert "segment 1, the first" in out
    # SAKS4h4 updates every 4 samples: its last update may leave 3 unused, not refused
    cubic = ("--rate-to-increment", "cubic")
    _integrate(tmp_path, "rec.seg1.parquet", "b1.parquet", *cubic, method="SAKS4h4")
    _integrate(tmp_path, "rec.seg2.parquet", "b2.parquet", *cubic, "--continue-from",
               tmp_path / "b1.parquet", method="SAKS4h4")


def test_not_with_another_initial_attitude(tmp_path):
    _write(tmp_path)
    _integrate(tmp_path, "rec.seg1.parquet", "a1.parquet")
    out = _integrate(tmp_path, "rec.seg2.parquet", "x.parquet", "--continue-from",
                     tmp_path / "a1.parquet", "--initial", "level", code=2)
    assert "not both" in out


def test_the_bias_segment_one_removed_is_removed_from_segment_two(tmp_path):
    """A body at rest whose gyro reads a bias: segment 1 removes it (--bias-window), and
    segment 2, continued, stays level too (it would turn 0.02 rad/s x 1.7 s otherwise)."""
    _write(tmp_path, bias=[0.0, 0.0, 0.02])
    _integrate(tmp_path, "rec.seg1.parquet", "a1.parquet", "--bias-window", "0:1")
    _integrate(tmp_path, "rec.seg2.parquet", "a2.parquet", "--continue-from",
               tmp_path / "a1.parquet")
    att = Attitude.load(tmp_path / "a2.parquet")
    assert np.abs(att.dcm - np.eye(3)).max() < 1e-12
    assert att.meta["gyro_bias"]["source"].startswith("carried from")

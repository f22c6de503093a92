"""`import --fill-gaps K`: gaps of at most K missing samples filled by linear
interpolation, flagged and counted; longer gaps, and steps that are not a whole number of
intervals, left to the usual refusal or split.

The truth is the signal the CSV was sampled from: a filled rate lies within the linear
interpolation error bound of it, ``(m + 1)² h² max|x''| / 8`` over a gap of ``m`` missing
samples (the error of the chord of a function with bounded second derivative), and every
measured row is read back exactly.
"""

from __future__ import annotations

import numpy as np
import pytest
from click.testing import CliRunner

import sinscli
from sinscli.cli.main import cli

H = 0.005                               # 200 Hz
F1, F2 = 1.0, 2.0                       # Hz, of the gyro x and y sinusoids
A1, A2 = 0.1, 0.05                      # rad/s


def _truth(t):
    return np.stack([A1 * np.sin(2 * np.pi * F1 * t), A2 * np.cos(2 * np.pi * F2 * t),
                     0.02 + 0.0 * t], axis=1)


def _write(tmp_path, drop, n=2000, extra_pause=None, sections=False):
    t = np.arange(n) * H
    if extra_pause is not None:          # a clock pause of a fractional number of steps
        t[extra_pause:] += 1.5 * H
    w = _truth(t)
    keep = np.ones(n, dtype=bool)
    keep[list(drop)] = False
    lines = ["t_ms,gx,gy,gz,ax,ay,az" + (",sec" if sections else "")]
    for i in np.flatnonzero(keep):
        label = f",{'a' if i < n // 2 else 'b'}" if sections else ""
        lines.append(f"{t[i] * 1e3:.3f},{float(w[i, 0])!r},{float(w[i, 1])!r},"
                     f"{float(w[i, 2])!r},0.0,0.0,9.81{label}")
    (tmp_path / "rec.csv").write_text("\n".join(lines) + "\n")
    (tmp_path / "map.yaml").write_text(
        "columns: {time: t_ms, gyro: [gx, gy, gz], accel: [ax, ay, az]"
        + (", section: sec" if sections else "") + "}\n"
        "gyro_unit: rad/s\naccel_unit: m/s^2\ntime_unit: ms\n")
    return t, keep


def _import(tmp_path, *extra, code=0):
    res = CliRunner().invoke(cli, ["import", str(tmp_path / "rec.csv"), "--map",
                                   str(tmp_path / "map.yaml"), "-o",
                                   str(tmp_path / "rec.parquet"), "--force", *extra])
    assert res.exit_code == code, res.output
    return res.output


def test_short_gaps_are_filled_within_the_interpolation_bound(tmp_path):
    drop = [100, 500, 501, 900, 901, 902]
    t, keep = _write(tmp_path, drop)
    out = _import(tmp_path, "--fill-gaps", "3")
    assert "filled 3 gap(s)" in out and "6 row(s)" in out
    rec = sinscli.Record.load(tmp_path / "rec.parquet")
    flags = rec.data["filled"].to_numpy()
    assert len(rec) == len(t) and flags.sum() == len(drop)
    assert np.array_equal(np.flatnonzero(flags), drop)
    # measured rows: exactly as written; stamps on the grid (ms text, so to 1 us)
    measured = flags == 0
    np.testing.assert_array_equal(rec.gyro[measured], _truth(t)[keep])
    np.testing.assert_allclose(rec.t, t, atol=1e-6, rtol=0)
    # filled rows: the chord's error, (m+1)² h² max|x''| / 8 with max|x''| = A (2π f)²
    curv = np.array([A1 * (2 * np.pi * F1) ** 2, A2 * (2 * np.pi * F2) ** 2, 0.0])
    for rows, m in (([100], 1), ([500, 501], 2), ([900, 901, 902], 3)):
        bound = (m + 1) ** 2 * H ** 2 * curv / 8 + 1e-12
        err = np.abs(rec.gyro[rows] - _truth(t[rows]))
        assert np.all(err <= bound), (rows, err, bound)
    filled = rec.meta["time_base"]["filled"]
    assert filled["rows"] == 6 and filled["max_samples"] == 3
    assert [g["samples"] for g in filled["gaps"]] == [1, 2, 3]
    assert rec.meta["time_base"]["gaps"] == []


def test_a_longer_gap_is_still_refused_and_named(tmp_path):
    _write(tmp_path, [100, 900, 901, 902, 903])
    out = _import(tmp_path, "--fill-gaps", "2", code=1)
    assert "4 missing" in out and "gaps of up to 2 whole samples were filled" in out
    assert not (tmp_path / "rec.parquet").exists()
    # without the option the message offers it
    assert "--fill-gaps K" in _import(tmp_path, code=1)


def test_fill_then_split_the_gaps_left(tmp_path):
    _write(tmp_path, [100, 900, 901, 902, 903])
    _import(tmp_path, "--fill-gaps", "2", "--split-gaps")
    seg1 = sinscli.Record.load(tmp_path / "rec.seg1.parquet")
    seg2 = sinscli.Record.load(tmp_path / "rec.seg2.parquet")
    assert seg1.data["filled"].sum() == 1 and seg2.data["filled"].sum() == 0
    assert seg1.meta["time_base"]["filled"]["rows"] == 1
    assert seg2.meta["time_base"]["filled"] == {"max_samples": 2, "gaps": [], "rows": 0}
    assert len(seg1) == 900 and len(seg2) == 2000 - 904


def test_a_pause_of_a_fractional_number_of_intervals_is_not_filled(tmp_path):
    _write(tmp_path, [], extra_pause=700)          # a step of 2.5 intervals
    out = _import(tmp_path, "--fill-gaps", "5", code=1)
    assert "not a whole number of intervals" in out


def test_labels_survive_inside_a_section_and_not_across_one(tmp_path):
    _write(tmp_path, [300, 1000], sections=True)   # 1000 is the first row of section b
    _import(tmp_path, "--fill-gaps", "1")
    rec = sinscli.Record.load(tmp_path / "rec.parquet")
    sec = rec.data["section"].to_numpy()
    assert sec[300] == "a" and sec[1000] == ""


@pytest.mark.parametrize("bad", ["-1", "x", "1001"])
def test_bad_counts_are_refused_by_the_option(tmp_path, bad):
    _write(tmp_path, [100])
    out = _import(tmp_path, "--fill-gaps", bad, code=2)
    assert "--fill-gaps" in out


def test_align_warns_when_its_window_holds_filled_rows(tmp_path):
    rng = np.random.default_rng(3)
    n = 4000
    t = np.arange(n) * H
    keep = np.ones(n, dtype=bool)
    keep[[1000, 2000, 2001]] = False
    w = rng.normal(0, 0.002, (n, 3))
    f = np.array([0.0, 0.0, 9.81]) + rng.normal(0, 0.01, (n, 3))
    lines = ["t_ms,gx,gy,gz,ax,ay,az"] + [
        f"{t[i] * 1e3:.3f}," + ",".join(repr(float(v)) for v in (*w[i], *f[i]))
        for i in np.flatnonzero(keep)]
    (tmp_path / "rec.csv").write_text("\n".join(lines) + "\n")
    (tmp_path / "map.yaml").write_text(
        "columns: {time: t_ms, gyro: [gx, gy, gz], accel: [ax, ay, az]}\n"
        "gyro_unit: rad/s\naccel_unit: m/s^2\ntime_unit: ms\n")
    _import(tmp_path, "--fill-gaps", "2")
    res = CliRunner().invoke(cli, ["align", str(tmp_path / "rec.parquet"), "--latitude-deg",
                                   "50", "--window", "0:19", "-o", str(tmp_path / "a.yaml")])
    assert res.exit_code == 0, res.output
    assert "warning: 3 of the window's" in res.stderr and "--fill-gaps" in res.stderr

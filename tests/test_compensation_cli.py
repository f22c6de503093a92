"""`integrate --coning-compensation` and `sweep-coning --coning-compensation` end to end."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from sinscli.cli.main import cli
from sinscli.drift.measure import drift_slope
from sinscli.io import read_table

REPO = Path(__file__).resolve().parents[1]


def _ok(*args):
    res = CliRunner().invoke(cli, [str(a) for a in args], catch_exceptions=False)
    assert res.exit_code == 0, res.output
    return res


@pytest.fixture(scope="module")
def fig9(tmp_path_factory):
    d = tmp_path_factory.mktemp("fig9")
    _ok("simulate", "motion", "-c", REPO / "configs/thesis/fig9.yaml", "--set", "duration=6",
        "-o", d / "imu.parquet", "-q")
    _ok("integrate", d / "imu.parquet", "--initial", "truth", "-o", d / "a.parquet", "-q")
    return d


def _slope(path):
    df = read_table(path, "attitude").data
    return drift_slope(df["t"].to_numpy(), df["err_yaw"].to_numpy(), 0.05)[0]


def test_integrate_compensation_law(fig9):
    res = _ok("integrate", fig9 / "imu.parquet", "--initial", "truth", "--coning-compensation",
              "-o", fig9 / "c.parquet")
    assert "coning compensation (closed-form law" in res.output
    before, after = _slope(fig9 / "a.parquet"), _slope(fig9 / "c.parquet")
    assert abs(before / after) > 10
    meta = read_table(fig9 / "c.parquet", "attitude").meta["coning_compensation"]
    assert meta["windows_compensated"] == meta["windows"] > 0
    e = meta["estimates"][0]
    assert e["omega"] / (2 * np.pi) == pytest.approx(20.0, rel=1e-6)
    assert np.degrees(e["epsilon"]) == pytest.approx(90.0, abs=1e-3)
    assert meta["drift_rad_s"]["mean"] == pytest.approx(before, rel=1e-2)


def test_sweep_and_integrate_with_model13(fig9, tmp_path):
    """A sweep with --coning-compensation writes compensated beside uncompensated drift, and
    its fits file drives `integrate --coning-compensation FITS`."""
    out = tmp_path / "s.parquet"
    _ok("sweep-coning", "-c", REPO / "configs/thesis/fig7.yaml", "--set", "frequency.points=40",
        "--set", "periods=20", "--coning-compensation", "-o", out, "-q")
    df = read_table(out).data
    assert {"drift_compensated", "delta_compensated"} <= set(df.columns)
    hi = df[df["frequency_hz"] > 5]
    assert np.all(np.abs(hi["drift_compensated"]) < 0.1 * np.abs(hi["drift"]))
    fits = out.with_name("s.fits.yaml")
    _ok("integrate", fig9 / "imu.parquet", "--initial", "truth", "--coning-compensation",
        fits, "-o", tmp_path / "m.parquet", "-q")
    meta = read_table(tmp_path / "m.parquet", "attitude").meta["coning_compensation"]
    assert meta["model13"]["N"] == 4
    assert abs(_slope(fig9 / "a.parquet") / _slope(tmp_path / "m.parquet")) > 10

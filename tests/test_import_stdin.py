"""`sinscli import - --map M -o OUT`: a recording piped in equals the same file imported
by name (CSV, gzip, .npz); messages say "standard input"; nothing is left behind."""

from __future__ import annotations

import gzip
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from sinscli.cli.main import cli
from sinscli.io import read_table

REAL = Path(__file__).resolve().parents[1] / "configs" / "real"


def _import(args, data=None):
    return CliRunner().invoke(cli, ["import", *map(str, args)], input=data)


@pytest.mark.parametrize("name, mapping, pack", [
    ("example_ferraris_session.csv", "ferraris_mapping.yaml", lambda b: b),
    ("example_ferraris_session.csv", "ferraris_mapping.yaml", gzip.compress),
    ("vqf_imu_data.npz", "vqf_mapping.yaml", lambda b: b),
])
def test_piped_in_equals_the_file(tmp_path, name, mapping, pack):
    res = _import([REAL / name, "--map", REAL / mapping, "-o", tmp_path / "file.parquet"])
    assert res.exit_code == 0, res.output
    out = tmp_path / "out"
    out.mkdir()
    res = _import(["-", "--map", REAL / mapping, "-o", out / "piped.parquet"],
                  pack((REAL / name).read_bytes()))
    assert res.exit_code == 0, res.output
    a, b = read_table(tmp_path / "file.parquet"), read_table(out / "piped.parquet")
    assert list(a.data.columns) == list(b.data.columns)
    for c in a.data.columns:
        assert np.array_equal(a.data[c].to_numpy(), b.data[c].to_numpy()), c
    assert b.meta["source"] == "standard input"
    assert sorted(p.name for p in out.iterdir()) == ["piped.parquet"]


def test_messages_say_standard_input_and_nothing_is_left(tmp_path):
    text = (REAL / "example_ferraris_session.csv").read_text().replace("gyr_x", "gyro_x")
    res = _import(["-", "--map", REAL / "ferraris_mapping.yaml", "-o", tmp_path / "o.parquet"],
                  text)
    assert res.exit_code == 1
    assert "standard input" in res.output and "sinscli-tmp" not in res.output, res.output
    assert list(tmp_path.iterdir()) == []
    res = _import(["-", "--map", REAL / "ferraris_mapping.yaml", "-o", tmp_path / "o.parquet"],
                  b"")
    assert res.exit_code == 1 and "no data came" in res.output
    assert list(tmp_path.iterdir()) == []


def test_guess_from_standard_input(tmp_path):
    res = _import(["-", "--guess"], (REAL / "example_ferraris_session.csv").read_bytes())
    assert res.exit_code == 0, res.output
    assert "gyro: [gyr_x, gyr_y, gyr_z]" in res.output and "sinscli-tmp" not in res.output

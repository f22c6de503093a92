"""`sinscli export`: a Parquet artefact as CSV / JSON lines, read back equal to the
Parquet's values (the shortest repr of each double round-trips exactly)."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

from sinscli.cli.main import cli
from sinscli.io import read_table


def _read(path) -> pd.DataFrame:
    """The CSV parsed by Python's float (correctly rounded, whatever pandas's parser)."""
    return pd.read_csv(path, dtype=str).map(float)


@pytest.fixture(scope="module")
def att(tmp_path_factory):
    d = tmp_path_factory.mktemp("export")
    for argv in (["simulate", "motion", "--set", "duration=2", "-o", d / "m.parquet"],
                 ["integrate", d / "m.parquet", "-o", d / "att.parquet"]):
        r = CliRunner().invoke(cli, [str(a) for a in argv] + ["-q"])
        assert r.exit_code == 0, r.output
    return d / "att.parquet"


def test_csv_reads_back_equal_to_the_parquet(att, tmp_path):
    out = tmp_path / "att.csv"
    r = CliRunner().invoke(cli, ["export", str(att), "-o", str(out)])
    assert r.exit_code == 0, r.output
    table = read_table(att)
    back = _read(out)
    units = table.units
    for c in table.data.columns:
        name = c if units[c] == "-" else f"{c}_{units[c].replace('/', '_')}"
        assert np.array_equal(back[name].to_numpy(), table.data[c].to_numpy()), c


def test_degrees_and_chosen_columns(att, tmp_path):
    out = tmp_path / "a.csv"
    r = CliRunner().invoke(cli, ["export", str(att), "-o", str(out), "--angles", "deg",
                                 "--columns", "t,yaw,q0,err_angle"])
    assert r.exit_code == 0, r.output
    back = _read(out)
    assert list(back.columns) == ["t_s", "yaw_deg", "q0", "err_angle_deg"]
    d = read_table(att).data
    assert np.array_equal(back["yaw_deg"], np.degrees(d["yaw"]))
    assert np.array_equal(back["t_s"], d["t"]) and np.array_equal(back["q0"], d["q0"])


def test_json_lines_to_stdout(att):
    r = CliRunner().invoke(cli, ["export", str(att), "-o", "-", "--format", "jsonl",
                                 "--columns", "t,roll"])
    assert r.exit_code == 0, r.output
    rows = [json.loads(line) for line in r.stdout.splitlines()]
    d = read_table(att).data
    assert len(rows) == len(d) and rows[5] == {"t_s": d["t"][5], "roll_rad": d["roll"][5]}


@pytest.mark.parametrize("args,words", [
    (["--columns", "t,yawn"], "no column 'yawn' (did you mean 'yaw'"),
    (["-o", "{tmp}/x.txt"], "the extension says the format"),
])
def test_bad_requests_are_named_and_write_nothing(att, tmp_path, args, words):
    args = [a.format(tmp=tmp_path) for a in args]
    base = ["export", str(att)] + ([] if "-o" in args else ["-o", str(tmp_path / "x.csv")])
    r = CliRunner().invoke(cli, base + args)
    assert r.exit_code == 2 and words in r.output, r.output
    assert not any(tmp_path.iterdir())


def test_an_existing_output_is_kept_without_force(att, tmp_path):
    out = tmp_path / "a.csv"
    out.write_text("mine\n")
    r = CliRunner().invoke(cli, ["export", str(att), "-o", str(out)])
    assert r.exit_code != 0 and out.read_text() == "mine\n"

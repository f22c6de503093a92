"""What loggers hand over: compressed CSV (gzip, bzip2, xz, told by the first bytes, not
the name) imports as the plain file does; a Latin-1 file imports with csv.encoding and is
refused without it, naming the line, the byte and the key to give; a binary file is said
to be one."""

from __future__ import annotations

import bz2
import gzip
import lzma
import shutil
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from sinscli.cli.main import cli
from sinscli.io import read_table

REAL = Path(__file__).resolve().parents[1] / "configs" / "real"
CSV = REAL / "example_ferraris_session.csv"


def _mapping(tmp_path, source, extra=""):
    text = (REAL / "ferraris_mapping.yaml").read_text(encoding="utf-8")
    text = text.replace("source: example_ferraris_session.csv", f"source: {source}")
    text = text.replace("sections_json: example_ferraris_session_list.json",
                        f"sections_json: {REAL / 'example_ferraris_session_list.json'}")
    text = text.replace("schedule: ../calibration/ferraris.yaml",
                        f"schedule: {REAL.parent / 'calibration' / 'ferraris.yaml'}")
    p = tmp_path / "map.yaml"
    p.write_text(text + extra, encoding="utf-8")
    return p


def _import(tmp_path, source, mapping, out="o.parquet"):
    return CliRunner().invoke(cli, ["import", str(source), "--map", str(mapping), "-o",
                                    str(tmp_path / out), "-q"])


@pytest.fixture(scope="module")
def plain(tmp_path_factory):
    d = tmp_path_factory.mktemp("plain")
    r = _import(d, CSV, _mapping(d, CSV.name))
    assert r.exit_code == 0, r.output
    return read_table(d / "o.parquet").data


@pytest.mark.parametrize("name,opener", [("s.csv.gz", gzip.open), ("s.csv.bz2", bz2.open),
                                         ("s.dat", lzma.open)])
def test_compressed_csv_imports_as_the_plain_one(tmp_path, plain, name, opener):
    with opener(tmp_path / name, "wb") as f:
        f.write(CSV.read_bytes())
    r = _import(tmp_path, tmp_path / name, _mapping(tmp_path, name))
    assert r.exit_code == 0, r.output
    got = read_table(tmp_path / "o.parquet").data
    for c in plain.columns:
        assert np.array_equal(got[c].to_numpy(), plain[c].to_numpy()), c


def test_zstd_csv_imports_as_the_plain_one_and_without_the_module_is_named(
        tmp_path, plain, monkeypatch):
    import builtins

    import zstandard

    (tmp_path / "s.csv.zst").write_bytes(zstandard.ZstdCompressor().compress(CSV.read_bytes()))
    r = _import(tmp_path, tmp_path / "s.csv.zst", _mapping(tmp_path, "s.csv.zst"))
    assert r.exit_code == 0, r.output
    got = read_table(tmp_path / "o.parquet").data
    for c in plain.columns:
        assert np.array_equal(got[c].to_numpy(), plain[c].to_numpy()), c
    real = builtins.__import__

    def no_zstd(name, *args, **kwargs):
        if name == "zstandard":
            raise ImportError(name)
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_zstd)
    (tmp_path / "o.parquet").unlink()
    r = _import(tmp_path, tmp_path / "s.csv.zst", _mapping(tmp_path, "s.csv.zst"))
    assert r.exit_code == 1 and "pip install 'sinscli[zstd]'" in r.output, r.output
    assert not (tmp_path / "o.parquet").exists()


def test_latin1_with_its_encoding_and_refused_without(tmp_path, plain):
    text = "# Zeit in µs, Drehrate in °/s\n" + CSV.read_text(encoding="utf-8")
    (tmp_path / "l.csv").write_bytes(text.encode("latin-1"))
    r = _import(tmp_path, tmp_path / "l.csv", _mapping(tmp_path, "l.csv"))
    assert r.exit_code == 1 and "line 1, column 11" in r.output, r.output
    assert "csv.encoding: latin-1" in r.output and not (tmp_path / "o.parquet").exists()
    r = _import(tmp_path, tmp_path / "l.csv",
                _mapping(tmp_path, "l.csv", "csv: {encoding: latin-1}\n"))
    assert r.exit_code == 0, r.output
    got = read_table(tmp_path / "o.parquet").data
    assert np.array_equal(got["gyro_x"].to_numpy(), plain["gyro_x"].to_numpy())


def test_binary_and_unknown_encoding_are_named(tmp_path):
    shutil.copy(Path(np.__file__), tmp_path / "b.csv")
    (tmp_path / "b.csv").write_bytes(b"\x00\x01\x02" * 500)
    r = _import(tmp_path, tmp_path / "b.csv", _mapping(tmp_path, "b.csv"))
    assert r.exit_code == 1 and "a binary file, not CSV text" in r.output, r.output
    r = _import(tmp_path, CSV, _mapping(tmp_path, str(CSV), "csv: {encoding: klingon}\n"))
    assert r.exit_code == 1 and "csv.encoding 'klingon'" in r.output, r.output


HEAD = "t,gx,gy,gz\n"


def _small(tmp_path, body):
    (tmp_path / "r.csv").write_text(HEAD + body, encoding="utf-8")
    (tmp_path / "m.yaml").write_text("source: r.csv\ncolumns: {time: t, gyro: [gx, gy, gz]}\n"
                                     "gyro_unit: rad/s\ntime_unit: s\n", encoding="utf-8")
    return CliRunner().invoke(cli, ["import", str(tmp_path / "r.csv"), "--map",
                                    str(tmp_path / "m.yaml"), "-o", str(tmp_path / "o.parquet")])


def _rows(n):
    return "".join(f"{k * 0.01:.2f},0.1,0.2,0.3\n" for k in range(n))


def test_a_last_line_cut_while_written_is_dropped_with_a_note(tmp_path):
    r = _small(tmp_path, _rows(50) + "0.50,0.1")           # no newline, two fields of four
    assert r.exit_code == 0, r.output
    t = read_table(tmp_path / "o.parquet")
    assert len(t.data) == 50
    assert t.meta["csv_dialect"]["dropped_partial_last_line"] == {"fields": 2, "of": 4,
                                                                  "line": 52}
    assert "note: dropped line 52, cut short while written" in r.stderr


def test_a_whole_last_line_without_newline_is_kept_and_a_gap_is_named(tmp_path):
    r = _small(tmp_path, _rows(50) + "0.50,0.1,0.2,0.3")
    assert r.exit_code == 0, r.output
    assert len(read_table(tmp_path / "o.parquet").data) == 51
    (tmp_path / "o.parquet").unlink()
    r = _small(tmp_path, _rows(10) + "0.10,0.1,,0.3\n" + _rows(5).replace("0.0", "0.2"))
    assert r.exit_code == 1
    assert "column 'gy' has 1 missing or non-numeric value(s), first at line 12 " \
           "(empty)" in r.output and "np.float64" not in r.output

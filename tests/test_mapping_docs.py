"""docs/mapping.md cannot go stale: its key tables list exactly the keys of the mapping's
dataclasses, with their defaults, and each worked example (a ```yaml mapping and its
```csv file(s)) imports with the real `sinscli import` to the still sample they all
record: gyro (0.01, -0.02, 0.03) rad/s, specific force (0, 0, 9.80665) m/s²."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from sinscli.cli.main import cli
from sinscli.io import read_table
from sinscli.recordings.mapping import Mapping
from sinscli.recordings.multifile_mapping import MergeSpec

REPO = Path(__file__).resolve().parents[1]
DOC = REPO / "docs" / "mapping.md"
TEXT = DOC.read_text(encoding="utf-8")
#: the keys of a multi-file mapping that are not dataclass fields (multifile_mapping.py)
MULTI_KEYS = {"files.gyro.source": "required", "files.gyro.columns": "required",
              "files.accel.source": "required", "files.accel.columns": "required"}


def _nested(tp):
    """The dataclass inside ``X | None`` or ``X``, else None."""
    import typing

    for t in (tp, *typing.get_args(tp)):
        if dataclasses.is_dataclass(t):
            return t
    return None


def _shown(field: dataclasses.Field) -> str:
    """A field's default as the doc writes it."""
    if field.default_factory is not dataclasses.MISSING:
        return {dict: "`{}`"}.get(field.default_factory, "")
    d = field.default
    if d is dataclasses.MISSING:
        return "required"
    if d is None:
        return "none"
    if isinstance(d, bool):
        return f"`{str(d).lower()}`"
    if d == "":
        return '`""`'
    return f"`{d}`"


def dataclass_keys(cls=Mapping, prefix: str = "") -> dict[str, str]:
    """Every leaf key of a mapping: dotted name -> default as shown."""
    import typing

    hints = typing.get_type_hints(cls)
    out = {}
    for f in dataclasses.fields(cls):
        inner = _nested(hints[f.name])
        if inner is not None:
            out.update(dataclass_keys(inner, f"{prefix}{f.name}."))
        else:
            out[prefix + f.name] = _shown(f)
    return out


def documented() -> dict[str, str]:
    """Key -> default of every row of the key tables."""
    keys = TEXT.split("## Keys", 1)[1].split("## Worked examples", 1)[0]
    rows = re.findall(r"^\| `([^`]+)` \| ([^|]*) \|", keys, flags=re.M)
    return {k: d.strip() for k, d in rows}


def expected() -> dict[str, str]:
    return {**dataclass_keys(), **dataclass_keys(MergeSpec), **MULTI_KEYS}


def test_every_key_is_documented_and_nothing_else():
    doc, want = documented(), expected()
    assert sorted(set(want) - set(doc)) == [], "keys missing from docs/mapping.md"
    assert sorted(set(doc) - set(want)) == [], "docs/mapping.md names keys that do not exist"


def test_defaults_in_the_doc_are_the_dataclasses():
    doc, want = documented(), expected()
    wrong = {k: (doc[k], want[k]) for k in want if doc.get(k) != want[k]}
    assert wrong == {}


def examples() -> dict[str, list[tuple[str, str, str]]]:
    """Letter -> [(language, file name, text)] of the fenced blocks of each example."""
    part = TEXT.split("## Worked examples", 1)[1]
    out = {}
    for m in re.finditer(r"^### \((\w)\)(.*?)(?=^### |\Z)", part, flags=re.M | re.S):
        blocks = re.findall(r"^```(yaml|csv) (\S+)\n(.*?)^```", m.group(2), flags=re.M | re.S)
        out[m.group(1)] = blocks
    return out


#: letter -> sample rate the import must find (Hz)
RATES = {"a": 100.0, "b": 100.0, "c": 50.0, "d": 100.0, "e": 200.0}


def test_the_doc_has_the_five_examples():
    ex = examples()
    assert sorted(ex) == sorted(RATES)
    for letter, blocks in ex.items():
        langs = [b[0] for b in blocks]
        assert langs[0] == "yaml" and "csv" in langs, letter


@pytest.mark.parametrize("letter", sorted(RATES))
def test_example_imports_to_the_still_sample_in_si(tmp_path, letter):
    blocks = examples()[letter]
    for _, name, text in blocks:
        (tmp_path / name).write_text(text, encoding="utf-8")
    mapping = tmp_path / blocks[0][1]
    files = [name for lang, name, _ in blocks if lang == "csv"]
    out = tmp_path / "out.parquet"
    argv = ["import", *([str(tmp_path / files[0])] if len(files) == 1 else []),
            "--map", str(mapping), "-o", str(out)]
    res = CliRunner().invoke(cli, argv)
    assert res.exit_code == 0, res.output
    data = read_table(out).data
    np.testing.assert_allclose(data[["gyro_x", "gyro_y", "gyro_z"]].to_numpy(),
                               np.tile([0.01, -0.02, 0.03], (len(data), 1)), rtol=1e-7)
    np.testing.assert_allclose(data[["accel_x", "accel_y", "accel_z"]].to_numpy(),
                               np.tile([0.0, 0.0, 9.80665], (len(data), 1)), atol=1e-9)
    assert 1.0 / np.median(np.diff(data["t"].to_numpy())) == pytest.approx(RATES[letter])


def test_readme_links_the_mapping_reference():
    readme = (REPO / "README.md").read_text(encoding="utf-8")
    assert "docs/mapping.md" in readme


def test_the_guess_section_states_the_thresholds_the_code_uses():
    from sinscli.recordings import guess, guess_read, guess_units as gu

    part = TEXT.split("## Guessing a mapping", 1)[1]
    figures = [gu.G_BAND, gu.MS2_BAND, gu.MG_BAND, gu.COUNTS_ABOVE, gu.MAX_RAD_S,
               gu.MAX_NOISE_RAD_S, gu.MIN_NOISE_DEG_S, gu.ASSUME_RAD_S_PEAK,
               guess.GRAVITY_RATIO]
    for f in figures:
        for v in (f if isinstance(f, tuple) else (f,)):
            assert f"{v:g}" in part, v
    assert f"{guess_read.GUESS_ROWS:,}".replace(",", " ") in part
    assert "1 Hz–10 kHz" in part and gu.RATE_BAND == (1.0, 10_000.0)
    assert sorted(gu.G_COUNTS) == [2048, 4096, 8192, 16384]

"""Parquet tables carrying sinscli key–value metadata, validated on read.

The metadata lives under the Parquet key ``sinscli`` as JSON: ``schema``,
``schema_version``, ``units`` (column -> unit), ``frame`` (convention name),
``sample_interval_s`` where it applies, ``command``, ``config`` (the resolved config),
``seed``, ``package_version``, plus any schema-specific keys.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from sinscli import __version__
from sinscli.errors import ArtefactError
from sinscli.io.atomic import atomic_path, require_file
from sinscli.io.schemas import Schema, get_schema

if TYPE_CHECKING:  # pandas is imported where a table is made: a streamed run never needs it
    import pandas as pd

META_KEY = b"sinscli"
#: rows per Parquet row group (pyarrow's default, written out so that a table written in
#: parts, :mod:`sinscli.stream.parquet_parts`, has the same row groups)
ROW_GROUP_ROWS = 1024 * 1024


@dataclass
class Table:
    """A validated table and its metadata (``meta['units']`` maps column -> unit)."""

    data: pd.DataFrame
    meta: dict

    @property
    def units(self) -> dict:
        return self.meta.get("units", {})


def _jsonable(obj):
    """Config values may hold numpy scalars or tuples; JSON wants plain types."""
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, Path):
        return str(obj)
    return obj


def _pandas_kind(values) -> tuple[str, str]:
    """(kind, dtype) of a pandas column, kind "float", "int", "str" or "other" (booleans)."""
    import pandas as pd

    if pd.api.types.is_bool_dtype(values):
        return "other", str(values.dtype)
    if pd.api.types.is_integer_dtype(values):
        return "int", str(values.dtype)
    if pd.api.types.is_numeric_dtype(values):
        return "float", str(values.dtype)
    if pd.api.types.is_string_dtype(values) or pd.api.types.is_object_dtype(values):
        return "str", str(values.dtype)
    return "other", str(values.dtype)


def arrow_kind(arrow_type) -> tuple[str, str]:
    """(kind, type) of an Arrow column type, in the words of :func:`validate_columns`."""
    import pyarrow.types as pat

    text = str(arrow_type)
    if pat.is_boolean(arrow_type):
        return "other", text
    if pat.is_integer(arrow_type):
        return "int", text
    if pat.is_floating(arrow_type):
        return "float", text
    if pat.is_string(arrow_type) or pat.is_large_string(arrow_type) or pat.is_dictionary(arrow_type):
        return "str", text
    return "other", text


def validate_columns(kinds: dict, meta: dict, schema: Schema, where: str) -> None:
    """Check the schema name and version, the columns present, their units and the frame:
    everything but the values, so a streaming reader can check a file before any row.

    ``kinds`` maps each column, in file order, to (kind, dtype text), kind one of "float",
    "int", "str" or "other"."""
    if meta.get("schema") != schema.name:
        raise ArtefactError(f"{where}: schema is {meta.get('schema')!r}, expected {schema.name!r}")
    version = meta.get("schema_version")
    if not isinstance(version, int) or isinstance(version, bool) or version > schema.version:
        raise ArtefactError(f"{where}: schema version {version!r} is not readable by this "
                            f"sinscli (reads {schema.name} up to version {schema.version})")
    units = meta.get("units")
    if not isinstance(units, dict):
        raise ArtefactError(f"{where}: metadata has no 'units' table")
    for col in schema.columns:
        if col.name not in kinds:
            if col.required:
                raise ArtefactError(f"{where}: missing column {col.name!r}")
            continue
        kind, dtype = kinds[col.name]
        if col.kind == "float" and kind not in ("float", "int"):
            raise ArtefactError(f"{where}: column {col.name!r} holds {dtype} values, "
                                "expected numbers")
        if col.kind == "int" and kind != "int":
            raise ArtefactError(f"{where}: column {col.name!r} holds {dtype} values, "
                                "expected integers")
        if col.kind == "str" and kind != "str":
            raise ArtefactError(f"{where}: column {col.name!r} holds {dtype} values, "
                                "expected text")
        unit = units.get(col.name)
        if unit not in col.units:
            raise ArtefactError(f"{where}: column {col.name!r} has units {unit!r}, expected "
                                f"{' or '.join(map(repr, col.units))}")
    known = {c.name for c in schema.columns}
    for name in kinds:
        if name not in known:
            raise ArtefactError(f"{where}: unexpected column {name!r} for schema {schema.name!r}")
        if name not in units:
            raise ArtefactError(f"{where}: column {name!r} has no units in the metadata")
    frame = meta.get("frame")
    if frame is not None:
        import importlib

        from sinscli.io.schemas import FRAMES_MODULE

        conventions = importlib.import_module(FRAMES_MODULE).CONVENTIONS
        if frame not in conventions:
            raise ArtefactError(f"{where}: metadata 'frame' is {frame!r}; known: "
                                f"{', '.join(conventions)}")
    if schema.check is not None:
        schema.check(meta, where)


def check_values(name: str, arr: np.ndarray, schema: Schema, where: str, first_row: int = 0):
    """Refuse NaN or infinite values (infinite only, where NaN means "not available")."""
    bad = np.isinf(arr) if name in schema.nan_ok else ~np.isfinite(arr)
    if bad.any():
        row = first_row + int(np.argmax(bad))
        raise ArtefactError(f"{where}: column {name!r} has {int(bad.sum())} NaN or "
                            f"infinite value(s), first at row {row}")


def validate(data: pd.DataFrame, meta: dict, schema: Schema, where: str) -> None:
    """Check columns, units, finiteness and time order; raise naming file and column."""
    import pandas as pd

    validate_columns({n: _pandas_kind(data[n]) for n in data.columns}, meta, schema, where)
    for name in data.columns:
        values = data[name]
        if pd.api.types.is_numeric_dtype(values) and not pd.api.types.is_bool_dtype(values):
            check_values(name, values.to_numpy(dtype=float), schema, where)
    if schema.time_column and schema.time_column in data.columns and len(data) > 1:
        dt = np.diff(data[schema.time_column].to_numpy(dtype=float))
        if (dt <= 0).any():
            row = int(np.argmax(dt <= 0)) + 1
            raise ArtefactError(f"{where}: column {schema.time_column!r} is not strictly "
                                f"increasing (at row {row})")


def write_table(path: Path | str, data: pd.DataFrame, schema: Schema | str, units: dict,
                meta: dict | None = None, force: bool = False) -> Path:
    """Validate ``data`` against ``schema`` and write it atomically with its metadata.

    Parameters
    ----------
    path : output file; refused if it exists and not ``force``.
    data : the table.
    schema : a :class:`Schema` or its name.
    units : column -> unit string for every column of ``data``.
    meta : further metadata (frame, sample_interval_s, command, config, seed, ...).
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    schema = get_schema(schema) if isinstance(schema, str) else schema
    full = {"schema": schema.name, "schema_version": schema.version,
            "package_version": __version__, **_jsonable(meta or {}),
            "units": {c: units[c] for c in data.columns if c in units}}
    validate(data, full, schema, str(path))  # our own bug, caught before a file exists
    table = pa.Table.from_pandas(data, preserve_index=False)
    table = table.replace_schema_metadata({**(table.schema.metadata or {}),
                                           META_KEY: json.dumps(full).encode()})
    # dictionary encoding only where values repeat (text): on float series it finds no
    # repeats and costs 4-5x the writing time and slows reading (measured, bench_stream)
    text = [f.name for f in table.schema if arrow_kind(f.type)[0] == "str"]
    with atomic_path(path, force) as tmp:
        pq.write_table(table, tmp, use_dictionary=text, row_group_size=ROW_GROUP_ROWS)
    return Path(path)


def sinscli_metadata(arrow_schema, path) -> dict:
    """The sinscli metadata (a dict) of a Parquet file's Arrow schema; ArtefactError naming
    ``path`` when it is absent or not a JSON object."""
    raw = (arrow_schema.metadata or {}).get(META_KEY)
    if raw is None:
        raise ArtefactError(f"{path}: Parquet file has no sinscli metadata (not written by sinscli "
                            "— use `sinscli import` for foreign recordings)")
    try:
        meta = json.loads(raw)
    except (json.JSONDecodeError, UnicodeDecodeError):
        raise ArtefactError(f"{path}: sinscli metadata is not valid JSON") from None
    if not isinstance(meta, dict):
        raise ArtefactError(f"{path}: sinscli metadata is not a JSON object")
    return meta


def unreadable(path, exc=None, row_group: int | None = None) -> ArtefactError:
    """The error for a file pyarrow cannot read, saying what the file is (empty, cut short,
    garbled, a PNG, text, ...) rather than pyarrow's words; ``row_group`` when it failed
    while its data were read (the footer read fine)."""
    return ArtefactError(f"{path}: not a readable Parquet file ({_what_it_is(path, row_group)})")


def guarded(path, batches, row_group: int | None = None):
    """The batches (or row groups) of a Parquet file read lazily by pyarrow, a failure to
    decode one an :class:`ArtefactError` naming the file (not an OSError a writer would take
    for its own)."""
    import pyarrow as pa

    it = iter(batches)
    while True:
        try:
            item = next(it)
        except StopIteration:
            return
        except (pa.ArrowException, OSError) as exc:
            raise unreadable(path, exc, row_group) from None
        yield item


def _what_it_is(path, row_group) -> str:
    try:
        size = Path(path).stat().st_size
        with open(path, "rb") as f:
            head = f.read(512)
            f.seek(max(size - 4, 0))
            tail = f.read(4)
    except OSError as exc:
        return f"cannot read it: {exc.strerror or exc}"
    if size == 0:
        return "it is empty: 0 bytes"
    if head.startswith(b"PAR1"):
        if tail != b"PAR1":
            return (f"a Parquet file cut short: {size} bytes without the footer that ends "
                    "one; copy or write it again")
        where = f"row group {row_group} does" if row_group is not None else "its data do"
        return f"a damaged Parquet file: {where} not decode (garbled bytes); copy or " \
               "write it again"
    for magic, kind in ((b"\x89PNG", "a PNG image"), (b"%PDF", "a PDF document"),
                        (b"\x1f\x8b", "a gzip-compressed file"),
                        (b"PK\x03\x04", "a zip archive (an .npz?)"),
                        (b"<svg", "an SVG image"), (b"<?xml", "an XML file")):
        if head.startswith(magic):
            return f"it is {kind}"
    try:
        text = head.decode("utf-8")
    except UnicodeDecodeError:
        return "no Parquet signature: an unknown binary file"
    first = text.lstrip("\ufeff").splitlines()[0] if text.strip() else ""
    if first.startswith(("kind:", "#", "---")) or ": " in first:
        return "it is text, a YAML file by its look: give the Parquet artefact"
    if "," in first or ";" in first or "\t" in first:
        return ("it is text, a CSV file by its look: `sinscli import FILE --map MAPPING` "
                "makes an IMU Parquet of a recording")
    return "it is a text file, not Parquet"


def read_table(path: Path | str, schema: Schema | str | None = None) -> Table:
    """Read and validate a sinscli Parquet table (``schema`` None: take it from the file)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    path = require_file(path, "a Parquet file")
    try:
        table = pq.read_table(path)
    except (pa.ArrowInvalid, pa.ArrowException, OSError) as exc:
        raise unreadable(path, exc) from None
    meta = sinscli_metadata(table.schema, path)
    if schema is None:
        try:
            schema = get_schema(meta.get("schema", "?"))
        except ArtefactError as exc:
            raise ArtefactError(f"{path}: {exc}") from None
    elif isinstance(schema, str):
        schema = get_schema(schema)
    data = table.to_pandas()
    validate(data, meta, schema, str(path))
    return Table(data, meta)

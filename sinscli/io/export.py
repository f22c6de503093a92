"""A sinscli Parquet artefact as CSV or JSON lines, for spreadsheets, plotting tools and
scripts: chosen columns, angles in rad or degrees, units in the column names.

Values are written in the shortest form that reads back the same double (Python's
``repr``), so a CSV parsed again equals the Parquet's values exactly (or their conversion
to degrees, ``numpy.degrees``). A column's name carries its unit, ``name_unit``
(``t_s``, ``yaw_deg``, ``gyro_x_rad_s``; none for a dimensionless one); JSON lines use
the same names. The table is read in batches of :data:`BATCH_ROWS` rows, so an hour of
2 kHz data is converted in constant memory.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from sinscli.errors import UsageError

#: rows per Parquet batch read and written at once
BATCH_ROWS = 65536
FORMATS = ("csv", "jsonl")
ANGLES = ("rad", "deg")
#: unit of a column -> its unit when angles are asked for in degrees (numpy.degrees)
_DEGREES = {"rad": "deg", "rad/s": "deg/s"}


def format_of(path: str, fmt: str | None) -> str:
    """The output format: ``fmt`` if given, else from the extension (.csv, .jsonl,
    .ndjson); UsageError naming the option when neither says."""
    suffix = Path(path).suffix.lower()
    if fmt is not None:
        says = {".csv": "csv", ".jsonl": "jsonl", ".ndjson": "jsonl"}.get(suffix)
        if says is not None and says != fmt:
            raise UsageError(f"option '--format': {fmt} contradicts the output's extension "
                             f"{suffix} ({path!r} says {says}): give a name ending in "
                             f"{'.jsonl' if fmt == 'jsonl' else '.csv'}, or leave --format out")
        return fmt
    if suffix == ".csv":
        return "csv"
    if suffix in (".jsonl", ".ndjson"):
        return "jsonl"
    raise UsageError(f"option '-o': {path!r}: the extension says the format (.csv, .jsonl); "
                     "or give --format")


def unit_name(unit: str) -> str:
    """``rad/s`` -> ``rad_s``, ``m/s^2`` -> ``m_s2``, ``-`` -> ``""``."""
    if unit in ("-", ""):
        return ""
    return unit.replace("/", "_").replace("^", "").replace(" ", "")


def plan(path, columns=None, angles: str = "rad"):
    """(Parquet file, [(column, output name, in degrees)]) of ``path``; ``columns`` the names
    to keep (default all, in the file's order); unknown names refused with the nearest."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    from sinscli.io.atomic import require_file
    from sinscli.io.parquet import sinscli_metadata

    path = require_file(path, "a Parquet file")
    try:
        pf = pq.ParquetFile(path)
    except (pa.ArrowInvalid, pa.ArrowException, OSError) as exc:
        from sinscli.io.parquet import unreadable

        raise unreadable(path, exc) from None
    units = sinscli_metadata(pf.schema_arrow, path).get("units", {})
    names = list(pf.schema_arrow.names)
    chosen = names if not columns else list(columns)
    for c in chosen:
        if c not in names:
            import difflib

            near = difflib.get_close_matches(c, names, n=3, cutoff=0.5)
            hint = f" (did you mean {' or '.join(map(repr, near))}?)" if near else ""
            raise UsageError(f"option '--columns': {path} has no column {c!r}{hint}; it has "
                             f"{', '.join(names)}")
    out = []
    for c in chosen:
        unit = units.get(c, "-")
        degrees = angles == "deg" and unit in _DEGREES
        suffix = unit_name(_DEGREES[unit] if degrees else unit)
        out.append((c, f"{c}_{suffix}" if suffix else c, degrees))
    return pf, out


def _text(v) -> str:
    if isinstance(v, (float, np.floating)):
        return repr(float(v)) if math.isfinite(v) else ("nan" if v != v else
                                                        ("inf" if v > 0 else "-inf"))
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    return str(v)


def _json(v):
    if isinstance(v, (float, np.floating)):
        return float(v) if math.isfinite(v) else None       # JSON has no NaN
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, (np.bool_,)):
        return bool(v)
    return v


def write(stream, pf, cols, fmt: str, path=None) -> int:
    """Write the rows of ``pf`` (the plan's columns) to the text ``stream``; the row count.
    ``path``: the Parquet file's name, for the message when its data do not decode."""
    names = [c for c, _, _ in cols]
    rows = 0
    if fmt == "csv":
        stream.write(",".join(n for _, n, _ in cols) + "\n")
    from sinscli.io.parquet import guarded

    for batch in guarded(path or "the artefact",
                         pf.iter_batches(batch_size=BATCH_ROWS, columns=names)):
        arrays = []
        for (c, _, degrees), arr in zip(cols, batch.columns):
            a = arr.to_numpy(zero_copy_only=False)
            if degrees:
                a = np.degrees(a)
            arrays.append(a.tolist() if fmt == "jsonl" else a)
        n = batch.num_rows
        if fmt == "csv":
            stream.write("".join(",".join(_text(a[i]) for a in arrays) + "\n" for i in range(n)))
        else:
            keys = [k for _, k, _ in cols]
            stream.write("".join(json.dumps(dict(zip(keys, (_json(a[i]) for a in arrays))),
                                            allow_nan=False) + "\n" for i in range(n)))
        rows += n
    return rows

"""The columns of a recording the guess looks at: a CSV read by the import's own sniffer
(:func:`.csv_dialect.read_csv_columns`, so the dialect proposed is the one the import will
use), or a NumPy ``.npz`` archive's arrays.

Both give ``{name: (shown, values, ints)}``: the name the mapping uses, the name the
inferences read (a header written as a comment line, as EuRoC's, names ``col1`` ...),
the values as float (None for a column of date-times) and, for integer columns, int64.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sinscli.errors import ArtefactError
from sinscli.recordings.guess_names import hint, tokens
from sinscli.recordings.guess_proposal import Proposal

#: names of an archive's scalar holding the sample rate
RATE_WORDS = ("rate", "fs", "freq", "frequency", "hz", "sampling", "samplerate")
#: data rows of a CSV the guess reads at most (its inferences need a still stretch and a
#: few turns, not a whole day's log)
GUESS_ROWS = 200_000


def read_csv(path: Path, prop: Proposal):
    """The numeric (and date-time) columns of a CSV and its row count; the dialect goes
    into ``prop``."""
    import pandas as pd

    from sinscli.recordings.csv_dialect import read_csv_columns
    from sinscli.recordings.mapping import CsvDialect

    try:
        df, _, resolved = read_csv_columns(path, CsvDialect(), max_rows=GUESS_ROWS)
    except ArtefactError as exc:
        why = exc.message.removeprefix(f"{path}: ")
        raise ArtefactError(f"{path}: not a recording --guess can read ({why})") from None
    prop.head.append(f"{resolved.text()} (sniffed; written out below to confirm)")
    if len(df) == GUESS_ROWS:
        prop.head.append(f"the data inferences use the first {GUESS_ROWS} rows")
    delim = {"\t": "tab"}.get(resolved.delimiter, resolved.delimiter)
    prop.put("csv", {"delimiter": delim, "header_rows": resolved.header_rows,
                     "decimal": resolved.decimal})
    aliases = _commented_header(path, resolved, df.shape[1])
    if aliases:
        prop.notes["csv.header_rows"] = (f"the names are on a comment line ({', '.join(aliases)}): "
                                         "the columns are col1, col2 ...")
    columns = {}
    for j, name in enumerate(df.columns):
        col = df[name]
        if col.ndim != 1:
            continue
        shown = aliases[j] if aliases else str(name)
        if pd.api.types.is_numeric_dtype(col):
            ints = col.to_numpy(np.int64) if pd.api.types.is_integer_dtype(col) else None
            columns[str(name)] = (shown, col.to_numpy(float), ints)
        elif hint(shown).sensor == "time" and _is_datetime(col):
            columns[str(name)] = (shown, None, None)
    if sum(v[1] is not None for v in columns.values()) < 3:
        raise ArtefactError(f"{path}: not a recording: fewer than three numeric columns "
                            f"({resolved.text()}; columns {', '.join(map(str, df.columns))})")
    return columns, len(df)


def _is_datetime(col) -> bool:
    import pandas as pd

    head = col.dropna().astype(str).head(5)
    return bool(len(head)) and not pd.to_datetime(head, format="ISO8601", errors="coerce",
                                                  utc=True).isna().any()


def _commented_header(path: Path, resolved, width: int) -> list[str] | None:
    """The names of a header written as a comment line just before the data (EuRoC's
    ``#timestamp [ns],...``), when the sniffer found no header row; else None."""
    from sinscli.recordings.csv_dialect import _split
    import itertools

    if resolved.header_rows or not resolved.comment:
        return None
    import io

    from sinscli.recordings.csv_dialect import _opener, compression_of

    with io.TextIOWrapper(_opener(path, compression_of(path))(), encoding="utf-8",
                          errors="replace") as fh:
        lines = [s.strip() for s in itertools.islice(fh, 200)]
    before = None
    for s in lines:
        if not s:
            continue
        prefix = next((p for p in resolved.comment if s.startswith(p)), None)
        if prefix is None:
            break
        before = s[len(prefix):]
    if before is None:
        return None
    names = _split(before, resolved.delimiter)
    return names if len(names) == width and any(hint(n).sensor for n in names) else None


def read_npz(path: Path, prop: Proposal):
    """The 1-D and (N, 3) numeric arrays of an archive and the row count; a scalar named as
    a rate is noted in ``prop``."""
    try:
        with np.load(path, allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
    except Exception as exc:                 # zipfile, pickle or format errors alike
        raise ArtefactError(f"{path}: not a readable .npz archive ({type(exc).__name__})") \
            from None
    prop.head.append("an .npz archive: " + ", ".join(
        f"{k} {'x'.join(map(str, a.shape)) or 'scalar'}" for k, a in arrays.items()))
    rate = [k for k, a in arrays.items() if a.size == 1 and np.issubdtype(a.dtype, np.number)
            and any(t in RATE_WORDS or t.startswith("sampl") for t in tokens(k))]
    if rate:
        prop.notes["_rate_key"] = rate[0]
    columns, n = {}, max((len(a) for a in arrays.values() if a.ndim >= 1), default=0)
    for k, a in arrays.items():
        if a.ndim == 2 and a.shape[1] == 3 and np.issubdtype(a.dtype, np.number):
            columns[k] = (k, a.astype(float), None)          # a whole triad
        elif a.ndim == 1 and len(a) == n and np.issubdtype(a.dtype, np.number):
            ints = a.astype(np.int64) if np.issubdtype(a.dtype, np.integer) else None
            columns[k] = (k, a.astype(float), ints)
    if not columns:
        raise ArtefactError(f"{path}: not a recording: no numeric array of N rows or N x 3")
    return columns, n

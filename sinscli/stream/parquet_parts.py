"""The file :func:`sinscli.io.write_table` writes, byte for byte, from a table given in
parts: each part is validated as it comes and copied into a row group, and each full row
group is encoded and written in a background thread, so memory holds two row groups
whatever the table's length.

Bytes equal because everything that makes them is the same: the Arrow schema (with the
pandas metadata ``Table.from_pandas`` adds, and the sinscli metadata, known before the
first row), the writer's options, and row groups of
:data:`sinscli.io.parquet.ROW_GROUP_ROWS` rows (read at each call, as ``write_table``
reads it), each
handed to the writer in one piece (the column writers split pages by the rows of each
call, so a row group written in parts would split them elsewhere).
"""

from __future__ import annotations

import json
import queue
from pathlib import Path
from typing import Iterable

import numpy as np

from sinscli.errors import ArtefactError
from sinscli.io.atomic import atomic_path
from sinscli.io.flush import EarlyFlush
from sinscli.io import parquet
from sinscli.io.parquet import META_KEY, _jsonable, arrow_kind, check_values, validate_columns
from sinscli.io.schemas import Schema, get_schema


def pandas_metadata(names) -> bytes:
    """The ``pandas`` schema metadata ``pyarrow.Table.from_pandas(df, preserve_index=False)``
    gives a DataFrame of float64 columns ``names``, without importing pandas (0.6 s of a
    run's start; the versions are read from the installed packages).
    ``tests/test_simulate_stream.py`` holds it to pyarrow's own."""
    import importlib.metadata

    import pyarrow as pa

    columns = [{"name": n, "field_name": n, "pandas_type": "float64", "numpy_type": "float64",
                "metadata": None} for n in names]
    return json.dumps({"index_columns": [], "column_indexes": [], "columns": columns,
                       "attributes": {}, "creator": {"library": "pyarrow",
                                                     "version": pa.__version__},
                       "pandas_version": importlib.metadata.version("pandas")}).encode("utf8")


def arrow_schema(names, meta: dict):
    """The Arrow schema ``write_table`` gives a table of float64 columns ``names`` with
    sinscli metadata ``meta`` (the full dict, as written)."""
    import pyarrow as pa

    return pa.schema([(n, pa.float64()) for n in names],
                     metadata={b"pandas": pandas_metadata(names),
                               META_KEY: json.dumps(meta).encode()})


class _Groups:
    """Row groups of float64 columns filled part by part; a full one goes to ``emit``.

    At most ``buffers`` groups exist: one filling while the last is written, the writer
    giving each back when written (``give_back``) rather than a new one mapped and faulted
    in for every group. ``failed()`` tells a writer that will give nothing back.
    """

    def __init__(self, names, rows: int, emit, group_rows: int, failed, buffers: int = 2):
        self.names, self.left, self.emit, self.size = tuple(names), rows, emit, group_rows
        self.failed, self.most, self.made = failed, buffers, 0
        self.buf, self.fill = None, 0
        self.free: queue.Queue = queue.Queue()

    def give_back(self, buf: dict) -> None:
        self.free.put(buf)

    def _buffer(self, size: int) -> dict:
        if self.made < self.most:
            self.made += 1
            return {n: np.empty(size) for n in self.names}
        while True:
            try:
                buf = self.free.get(timeout=0.05)
                break
            except queue.Empty:
                if self.failed():
                    return {n: np.empty(size) for n in self.names}  # its error comes next
        if len(buf[self.names[0]]) != size:                     # the last, shorter group
            buf = {n: np.empty(size) for n in self.names}
        return buf

    def add(self, part: dict) -> None:
        m = len(part[self.names[0]])
        done = 0
        while done < m:
            if self.buf is None:
                self.buf, self.fill = self._buffer(min(self.size, self.left)), 0
            size = len(self.buf[self.names[0]])
            take = min(m - done, size - self.fill)
            for n in self.names:
                self.buf[n][self.fill:self.fill + take] = part[n][done:done + take]
            self.fill += take
            done += take
            if self.fill == size:
                self.emit(self.buf)
                self.left -= size
                self.buf = None


def write_table_parts(path: Path | str, parts: Iterable[dict], rows: int,
                      schema: Schema | str, units: dict, meta: dict | None = None,
                      force: bool = False) -> Path:
    """Write a table of ``rows`` rows of float64 columns, given as ``parts``, atomically:
    the file :func:`sinscli.io.write_table` writes of the whole table.

    Parameters
    ----------
    path : output file; refused if it exists and not ``force``.
    parts : dicts column name -> (m,) float64 values of the next m rows, every part the
        same columns, in the table's order; together exactly ``rows`` rows.
    rows : the table's length.
    schema : a :class:`Schema` or its name.
    units : column -> unit string for every column.
    meta : further metadata (frame, sample_interval_s, command, config, ...).

    Raises
    ------
    ArtefactError
        A part with NaN or infinite values, times not strictly increasing, or not
        ``rows`` rows in all (nothing is left at ``path``).
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    from sinscli import __version__
    from sinscli.stream.threads import Background

    schema = get_schema(schema) if isinstance(schema, str) else schema
    it = iter(parts)
    first = next(it)
    names = list(first)
    full = {"schema": schema.name, "schema_version": schema.version,
            "package_version": __version__, **_jsonable(meta or {}),
            "units": {c: units[c] for c in names if c in units}}
    validate_columns({n: ("float", "float64") for n in names}, full, schema, str(path))
    arrow = arrow_schema(names, full)
    text = [f.name for f in arrow if arrow_kind(f.type)[0] == "str"]
    time_col = schema.time_column if schema.time_column in names else None
    group_rows = parquet.ROW_GROUP_ROWS
    with atomic_path(path, force) as tmp:
        writer = pq.ParquetWriter(tmp, arrow, use_dictionary=text)
        flush = EarlyFlush(tmp)        # to disk as it goes, not all in the rename's fsync

        def write(buf):
            try:
                # from the buffers themselves: pa.array(ndarray) would import pandas
                table = pa.Table.from_arrays(
                    [pa.Array.from_buffers(pa.float64(), len(buf[n]), [None, pa.py_buffer(buf[n])])
                     for n in names], schema=arrow)
                writer.write_table(table, row_group_size=group_rows)
                flush.wrote(8 * len(names) * len(buf[names[0]]))
            finally:
                groups.give_back(buf)

        stage = Background(write, depth=1)
        groups = _Groups(names, rows, stage.submit, group_rows, lambda: stage.failed)
        done, last = 0, -np.inf
        try:
            part = first
            while part is not None:
                for n in names:
                    check_values(n, np.asarray(part[n]), schema, str(path), done)
                if time_col is not None and len(part[time_col]):
                    last = _check_order(part[time_col], last, done, time_col, path)
                if done + len(part[names[0]]) > rows:
                    raise ArtefactError(f"{path}: more than the {rows} rows announced")
                groups.add(part)
                done += len(part[names[0]])
                part = next(it, None)
            if done != rows:
                raise ArtefactError(f"{path}: {done} rows written of the {rows} announced")
            stage.close()
        except BaseException:
            stage.abandon()
            writer.close()
            flush.close()
            raise
        writer.close()
        flush.close()
    return Path(path)


def _check_order(t: np.ndarray, last: float, first_row: int, name: str, path) -> float:
    """Refuse times not strictly increasing, also across the edge with the last part."""
    t = np.asarray(t, dtype=float)
    bad = np.diff(t, prepend=last) <= 0
    if bad.any():
        row = first_row + int(np.argmax(bad))
        raise ArtefactError(f"{path}: column {name!r} is not strictly increasing "
                            f"(at row {row})")
    return float(t[-1])

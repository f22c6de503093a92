"""A sinscli Parquet table read in batches: checked before the first row, its values
checked batch by batch, memory bounded by the batch (and the file's row groups), never by
the record.
"""

from __future__ import annotations

from pathlib import Path
from typing import Iterator

import numpy as np

from sinscli.errors import ArtefactError

#: rows per batch read (a row group of the file is decoded at most once per batch). 2¹⁷:
#: on the 1-hour 2 kHz record, `integrate` takes 1.37 s at 252 MB against 1.54 s at 192 MB
#: with 2¹⁶ (fewer Python steps beside the compiled ones, each taking the GIL) and 1.31 s at
#: 355 MB with 2¹⁸ (measured, two cores)
BATCH_ROWS = 1 << 17


class TableStream:
    """A Parquet table of a sinscli schema, opened for reading in batches.

    Attributes
    ----------
    path : Path. meta : dict, the sinscli metadata. schema : the table's Schema.
    columns : tuple of str, the columns in the file; numeric : those holding numbers.
    rows : int, number of rows.
    """

    def __init__(self, path: Path | str, schema: str | None):
        import pyarrow as pa
        import pyarrow.parquet as pq

        from sinscli.io.atomic import require_file
        from sinscli.io.parquet import arrow_kind, sinscli_metadata, validate_columns
        from sinscli.io.schemas import get_schema

        self.path = require_file(path, "a Parquet file")
        try:
            # read through a 1 MiB buffered stream, not a row group's column chunks whole:
            # the memory stays a batch's (a memory map would count the whole file in RSS),
            # and decoding is faster (0.55 s instead of 0.8 s of CPU on the 1-hour record)
            self._file = pq.ParquetFile(self.path, buffer_size=1 << 20, pre_buffer=False)
        except (pa.ArrowInvalid, pa.ArrowException, OSError) as exc:
            from sinscli.io.parquet import unreadable

            raise unreadable(self.path, exc) from None
        arrow = self._file.schema_arrow
        self.meta = sinscli_metadata(arrow, self.path)
        try:
            self.schema = get_schema(self.meta.get("schema", "?") if schema is None else schema)
        except ArtefactError as exc:
            raise ArtefactError(f"{self.path}: {exc}") from None
        validate_columns({f.name: arrow_kind(f.type) for f in arrow}, self.meta, self.schema,
                         str(self.path))
        self.columns = tuple(arrow.names)
        self.numeric = tuple(f.name for f in arrow if f.type.id in _NUMERIC)
        self.rows = int(self._file.metadata.num_rows)

    def has(self, *names: str) -> bool:
        return all(n in self.columns for n in names)

    def batches(self, columns, start: int = 0, stop: int | None = None,
                batch_rows: int = BATCH_ROWS, text: bool = True) -> Iterator[tuple[int, dict]]:
        """Yield (first row, {column: (n,) array}) over rows ``start`` … ``stop`` − 1.

        Numeric columns come as float64, text columns as object arrays (as Arrow arrays,
        decoded but not converted, with ``text`` False). The values of the
        columns read are checked as the whole-table reader checks them (finite, NaN only where the schema allows
        it; the time column strictly increasing, across batches too), naming the row.
        """
        from sinscli.io.parquet import guarded
        from sinscli.stream.prepare import non_finite

        stop = self.rows if stop is None else min(stop, self.rows)
        columns = list(columns)
        time_col = self.schema.time_column
        last_t = None
        md = self._file.metadata
        row0 = 0
        where = str(self.path)
        for g in range(md.num_row_groups):
            n_g = md.row_group(g).num_rows
            lo, hi = max(start, row0), min(stop, row0 + n_g)
            if lo >= hi:
                row0 += n_g
                continue
            at = row0
            for batch in guarded(self.path, self._file.iter_batches(
                    batch_size=batch_rows, row_groups=[g], columns=columns,
                    use_threads=False), g):
                n = batch.num_rows
                a, b = max(lo, at), min(hi, at + n)
                if a < b:
                    out = {}
                    for name, col in zip(batch.schema.names, batch.columns):
                        arr = col.slice(a - at, b - a)
                        if arr.type.id in _NUMERIC:
                            x = _numbers(arr)
                            bad, at0 = non_finite(x, name in self.schema.nan_ok)
                            if bad:
                                raise ArtefactError(
                                    f"{where}: column {name!r} has {bad} NaN or infinite "
                                    f"value(s), first at row {a + at0}")
                        elif text:
                            x = np.asarray(arr.to_pylist(), dtype=object)
                        else:
                            x = arr
                        out[name] = x
                    if time_col in out:
                        t = out[time_col]
                        _increasing(t, last_t, a, time_col, where)
                        last_t = t[-1]
                    yield a, out
                at += n
                if at >= hi:
                    break
            row0 += n_g


def checked_table(path: Path | str) -> TableStream:
    """A sinscli Parquet table of the schema its metadata names, every column read once
    and checked as :func:`sinscli.io.read_table` checks it (columns, units, finite values,
    time order; a damaged row group named), a batch at a time and without pandas: what
    ``sinscli info`` shows is then known to be readable. ArtefactError naming the file."""
    stream = TableStream(path, None)
    for _ in stream.batches(stream.columns, text=False):
        pass
    return stream


def _numbers(arr) -> np.ndarray:
    """A numeric Arrow array as float64 numpy: the data buffer itself when it has no nulls
    (``to_numpy`` would import pandas, 0.3 s and 150 MB a process never needs here)."""
    if arr.null_count == 0:
        buf = arr.buffers()[1]
        x = np.frombuffer(buf, dtype=_NUMERIC[arr.type.id],
                          count=len(arr) + arr.offset)[arr.offset:]
        return x.astype(np.float64, copy=False)
    return arr.to_numpy(zero_copy_only=False).astype(np.float64)


def _increasing(t: np.ndarray, last: float | None, first_row: int, name: str, where: str):
    bad = np.diff(t) <= 0
    if last is not None and t[0] <= last:
        raise ArtefactError(f"{where}: column {name!r} is not strictly increasing (at row "
                            f"{first_row})")
    if bad.any():
        raise ArtefactError(f"{where}: column {name!r} is not strictly increasing (at row "
                            f"{first_row + int(np.argmax(bad)) + 1})")


def _numeric_ids() -> dict:
    """Arrow type id -> numpy dtype of the numeric types."""
    import pyarrow as pa

    return {t.id: np.dtype(d) for t, d in (
        (pa.float64(), "f8"), (pa.float32(), "f4"), (pa.float16(), "f2"), (pa.int8(), "i1"),
        (pa.int16(), "i2"), (pa.int32(), "i4"), (pa.int64(), "i8"), (pa.uint8(), "u1"),
        (pa.uint16(), "u2"), (pa.uint32(), "u4"), (pa.uint64(), "u8"))}


_NUMERIC = _numeric_ids()


class MemorySource:
    """A table already in memory (a :class:`sinscli.io.parquet.Table`: DataFrame and
    metadata) read like a :class:`TableStream`: a whole record is a source whose batches
    are slices of its columns, checked the same way.

    ``name`` is what errors call it (the file it came from, or "record").
    """

    def __init__(self, table, schema: str = "imu", name: str = "record"):
        from sinscli.io.schemas import get_schema

        self.path = name
        self.meta = table.meta
        self.schema = get_schema(schema)
        data = table.data
        self.columns = tuple(str(c) for c in data.columns)
        self.numeric = tuple(c for c in self.columns if data[c].dtype.kind in "biuf")
        self.rows = int(len(data))
        self._cols = {c: (data[c].to_numpy(dtype=np.float64) if c in self.numeric
                          else data[c].to_numpy(dtype=object)) for c in self.columns}

    def has(self, *names: str) -> bool:
        return all(n in self.columns for n in names)

    def batches(self, columns, start: int = 0, stop: int | None = None,
                batch_rows: int = BATCH_ROWS) -> Iterator[tuple[int, dict]]:
        """As :meth:`TableStream.batches`."""
        from sinscli.stream.prepare import non_finite

        stop = self.rows if stop is None else min(stop, self.rows)
        time_col = self.schema.time_column
        last_t = None
        for a in range(start, stop, batch_rows):
            b = min(a + batch_rows, stop)
            out = {}
            for name in columns:
                x = self._cols[name][a:b]
                if name in self.numeric:
                    bad, at0 = non_finite(x, name in self.schema.nan_ok)
                    if bad:
                        raise ArtefactError(f"{self.path}: column {name!r} has {bad} NaN or "
                                            f"infinite value(s), first at row {a + at0}")
                out[name] = x
            if time_col in out:
                _increasing(out[time_col], last_t, a, time_col, str(self.path))
                last_t = out[time_col][-1]
            yield a, out

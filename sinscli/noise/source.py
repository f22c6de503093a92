"""An IMU Parquet read in chunks, so that a record of any length takes bounded memory.

:func:`sinscli.io.read_table` loads and validates a whole table at once; a 14-hour 2 kHz
record (10⁸ rows, 5.6 GB of float64) would not fit. :class:`ChunkedImu` reads the same
file a batch of rows at a time and applies the same validation
(:func:`sinscli.io.parquet.validate`, the IMU schema and its metadata checks) to every
batch, and checks across batches what a batch cannot: strictly increasing time and a
uniform sample interval (the Allan variance assumes one; a gap is refused, naming the row).
"""

from __future__ import annotations

from pathlib import Path
from typing import Iterator

import numpy as np

from sinscli.errors import ArtefactError
from sinscli.io.schemas import ACCEL, GYRO, SECTION, T

#: rows handed out per batch (about 8 MB per float64 column); memory is also bounded by the
#: file's row groups, read one at a time
CHUNK_ROWS = 1 << 20
#: a time step may differ from the sample interval by this fraction before it is a gap
STEP_TOLERANCE = 0.5


class ChunkedImu:
    """An IMU record (schema ``imu``) opened for chunked reading.

    Attributes
    ----------
    path : Path
    meta : dict
        The sinscli metadata (units, ``gyro_kind``, ``accel_kind``, ``sample_interval_s``…).
    n_rows : int
    h : float
        Sample interval, s.
    columns : tuple of str
        The columns the file holds.
    """

    def __init__(self, path: Path | str):
        import pyarrow as pa
        import pyarrow.parquet as pq

        from sinscli.io.atomic import require_file
        from sinscli.io.parquet import sinscli_metadata

        self.path = require_file(path, "a Parquet file")
        try:
            self._file = pq.ParquetFile(self.path)
        except (pa.ArrowInvalid, pa.ArrowException, OSError) as exc:
            from sinscli.io.parquet import unreadable

            raise unreadable(self.path, exc) from None
        meta = sinscli_metadata(self._file.schema_arrow, self.path)
        if meta.get("schema") != "imu":
            raise ArtefactError(f"{self.path}: schema is {meta.get('schema')!r}, expected 'imu'")
        self.meta = meta
        self.n_rows = int(self._file.metadata.num_rows)
        self.columns = tuple(self._file.schema_arrow.names)
        self.h = meta.get("sample_interval_s")
        # metadata checks (kinds, units, sample interval) on an empty frame of the file's
        # columns
        self._check(self._read_all_columns_head())
        self.h = float(self.h)

    @property
    def has_accel(self) -> bool:
        return all(c in self.columns for c in ACCEL)

    def _read_all_columns_head(self):
        import pandas as pd

        return pd.DataFrame({c: pd.Series([], dtype=object if c == SECTION else float)
                             for c in self.columns})

    def _check(self, frame) -> None:
        from sinscli.io.parquet import validate
        from sinscli.io.schemas import IMU

        validate(frame, self.meta, IMU, str(self.path))

    def chunks(self, columns, start: int = 0, stop: int | None = None,
               rows: int = CHUNK_ROWS, uniform: bool = True
               ) -> Iterator[tuple[int, dict[str, np.ndarray]]]:
        """Rows ``start:stop`` of ``columns``, a batch at a time; ``uniform``: refuse a time
        step other than the sample interval among them (False to locate a stretch in a
        record with gaps elsewhere).

        Yields
        ------
        first : int
            Row index of the batch's first row.
        data : dict
            Column -> ndarray (float64; the section column as object strings).
        """
        import pyarrow as pa

        stop = self.n_rows if stop is None else min(stop, self.n_rows)
        wanted = [T, *GYRO] + [c for c in columns if c not in (T, *GYRO)]
        missing = [c for c in wanted if c not in self.columns]
        if missing:
            raise ArtefactError(f"{self.path}: no column {missing[0]!r}")
        if start >= stop:
            return
        pos = 0
        last_t = None
        for i in range(self._file.metadata.num_row_groups):
            n_group = self._file.metadata.row_group(i).num_rows
            if pos + n_group <= start:
                pos += n_group
                continue
            if pos >= stop:
                break
            # one row group at a time: its column chunks are read whole (a batch iterator
            # over the file keeps every group it has read, ~ the file's size); sinscli's
            # writer makes groups of at most 2^20 rows
            try:
                group = self._file.read_row_group(i, columns=wanted)
            except (pa.ArrowException, OSError) as exc:
                from sinscli.io.parquet import unreadable

                raise unreadable(self.path, exc, i) from None
            for off in range(0, n_group, rows):
                lo, hi = max(start - pos - off, 0), min(stop - pos - off, rows, n_group - off)
                if hi <= lo:
                    continue
                first = pos + off + lo
                frame = group.slice(off + lo, hi - lo).to_pandas()
                frame.index = np.arange(first, first + len(frame))
                self._check(frame)
                t = frame[T].to_numpy(float)
                if uniform:
                    self._check_steps(t, last_t, first)
                last_t = t[-1]
                yield first, {c: frame[c].to_numpy(object if c == SECTION else float)
                              for c in wanted}
            del group
            pos += n_group

    def _check_steps(self, t: np.ndarray, last_t: float | None, first: int) -> None:
        steps = np.diff(t) if last_t is None else np.diff(np.concatenate([[last_t], t]))
        bad = np.abs(steps - self.h) > STEP_TOLERANCE * self.h
        if bad.any():
            k = int(np.argmax(bad))
            row = first + k + (1 if last_t is None else 0)
            raise ArtefactError(f"{self.path}: column 't' steps by {steps[k]:.6g} s at row "
                                f"{row}, not the sample interval {self.h:g} s (the Allan "
                                "variance needs uniform sampling: analyse the stretches on "
                                "either side of the gap with <<window>>)")


def increments(data: dict[str, np.ndarray], column: str, kind: str, h: float) -> np.ndarray:
    """Increments per sample (rad or m/s) of one column of a batch: rates times ``h``,
    increments as they are."""
    x = data[column]
    return x * h if kind in ("rate", "specific_force") else x

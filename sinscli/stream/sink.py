"""A sinscli Parquet table written batch by batch, encoded and written in a background
thread, with its metadata — known only at the end — in the file's footer.

The file is written to a temporary beside the output inside :func:`sinscli.io.atomic_path`
by the caller, so an interrupted run leaves no partial artefact.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from sinscli.io.flush import EarlyFlush
from sinscli.stream.threads import Background

#: Parquet options of streamed tables. Dictionary encoding of float columns costs 4–5× the
#: time of plain encoding on attitude series and gains nothing, snappy 30 % more time for
#: 4 % less size (measured on the 1-hour record); no Arrow schema is stored, so the
#: footer's key–value metadata is the schema's metadata on reading (the only way to add
#: it after the rows).
WRITE_OPTIONS = dict(compression="none", use_dictionary=False, write_statistics=False,
                     store_schema=False)


class TableSink:
    """Write float64 columns ``names`` of schema ``schema`` to ``path`` (a temporary).

    ``write(columns)`` takes a dict name -> (n,) array (copied or converted before the
    call returns, so the caller may reuse its buffers); ``close(meta)`` adds the sinscli
    metadata (schema, version, units, package version and ``meta``) and closes the file.
    """

    def __init__(self, path: Path | str, schema, names, units: dict):
        import pyarrow as pa
        import pyarrow.parquet as pq

        self.schema = schema
        self.names = tuple(names)
        self.units = {n: units[n] for n in self.names}
        self._arrow = pa.schema([(n, pa.float64()) for n in self.names])
        self._writer = pq.ParquetWriter(str(path), self._arrow, **WRITE_OPTIONS)
        self._pa = pa
        self._flush = EarlyFlush(path)
        self._stage = Background(self._write, depth=2)
        self.rows = 0

    def _write(self, arrays):
        self._writer.write_batch(self._pa.record_batch(arrays, schema=self._arrow))
        # flushed as it goes, in this thread, beside the computation (0.37 s -> 0.03 s of
        # the rename's fsync on the 1-hour record's 230 MB)
        self._flush.wrote(8 * len(arrays) * len(arrays[0]))

    def write(self, columns: dict, owned: bool = False) -> None:
        """Queue ``columns`` for writing. ``owned``: the arrays are the caller's to give
        away (never written again), so they are written from their own buffers, not copied."""
        n = len(columns[self.names[0]])
        if n == 0:
            return
        pa = self._pa
        # from the buffer itself: pa.array(ndarray) would import pandas (0.3 s, 150 MB)
        arrays = [pa.Array.from_buffers(pa.float64(), n, [None, pa.py_buffer(
                  np.ascontiguousarray(columns[k], dtype=np.float64) if owned else
                  np.array(columns[k], dtype=np.float64, copy=True))]) for k in self.names]
        self.rows += n
        self._stage.submit(arrays)

    def close(self, meta: dict) -> None:
        from sinscli import __version__
        from sinscli.io.parquet import META_KEY, _jsonable

        self._stage.close()
        full = {"schema": self.schema.name, "schema_version": self.schema.version,
                "package_version": __version__, **_jsonable(meta), "units": self.units}
        self._writer.add_key_value_metadata({META_KEY.decode(): json.dumps(full)})
        self._writer.close()
        self._flush.close()

    def abandon(self) -> None:
        self._stage.abandon()
        try:
            self._writer.close()
        except Exception:       # the temporary is removed by the caller either way
            pass
        self._flush.close()


class FrameSink:
    """The same table gathered in memory (a whole record integrated for a caller in Python):
    ``write`` as :class:`TableSink`, ``close(meta)`` keeps the metadata, :meth:`frame`
    gives the pandas DataFrame."""

    def __init__(self, schema, names, units: dict):
        self.schema = schema
        self.names = tuple(names)
        self.units = {n: units[n] for n in self.names}
        self._parts: list[dict] = []
        self.rows = 0
        self.meta = None

    def write(self, columns: dict, owned: bool = False) -> None:
        n = len(columns[self.names[0]])
        if n:
            self._parts.append({k: np.ascontiguousarray(columns[k], dtype=np.float64) if owned
                                else np.array(columns[k], dtype=np.float64, copy=True)
                                for k in self.names})
            self.rows += n

    def close(self, meta: dict) -> None:
        self.meta = meta

    def abandon(self) -> None:
        self._parts = []

    def frame(self):
        import pandas as pd

        return pd.DataFrame({k: np.concatenate([p[k] for p in self._parts]) if self._parts
                             else np.empty(0) for k in self.names})

"""A recording's file as named columns: a CSV (:mod:`.csv_dialect`) or a NumPy ``.npz``.

Both give the same interface to the importer: the number of rows, the values of a named
column or array as floats (refusing missing or non-numeric values by row and column), a
scalar (an archive's sampling rate), and the words messages use ("column" or "array", a
place in the file: a CSV's 1-based line number, as editors show it, and an archive's
0-based array index, as numpy indexes it).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sinscli.errors import ArtefactError


class Source:
    """Named columns of one recording file (see the subclasses)."""

    where: str
    noun: str = "column"
    n_rows: int

    def has(self, name: str) -> bool:
        raise NotImplementedError

    def available(self) -> str:
        raise NotImplementedError

    def row(self, i: int) -> str:
        """Data row ``i`` (0-based) as messages name it: an archive's array index."""
        return f"index {i}"

    def missing(self, name: str, key: str, mapping: str) -> ArtefactError:
        return ArtefactError(f"{self.where}: no {self.noun} {name!r} (mapping {mapping} "
                             f"{key}); {self.available()}")

    def floats(self, names: tuple[str, ...], key: str, mapping: str, width: int,
               nan_ok: bool = False) -> tuple[np.ndarray, list[str]]:
        """(N, width) float64 values of ``names`` (``width`` names, or one name of an
        (N, width) array) and a label per column for messages; NaN refused unless
        ``nan_ok`` (then only a missing value is NaN: text that is not a number is still
        refused)."""
        raise NotImplementedError

    def labels(self, name: str, key: str, mapping: str) -> np.ndarray:
        """Text labels per row (empty where missing)."""
        raise NotImplementedError

    def scalar(self, name: str, key: str, mapping: str) -> float:
        raise ArtefactError(f"{self.where}: {key} names an array of an .npz archive; a CSV "
                            f"has none (mapping {mapping})")

    def integers(self, name: str) -> np.ndarray | None:
        """The column as int64 when every value is an integer (exact time arithmetic)."""
        return None

    def shown(self, name: str) -> str:
        """A column's name as messages give it."""
        return name

    def time_source(self, name: str, unit: str) -> str:
        """What gave the stamps of ``name``, as the metadata and messages say it."""
        return f"time column {name!r} ({unit})"

    def datetimes(self, name: str, key: str, mapping: str) -> tuple[np.ndarray, list[str]]:
        """ISO 8601 date-times as int64 ns since 1970-01-01 UTC, and their text."""
        raise NotImplementedError


class CsvSource(Source):
    """A CSV read through :func:`sinscli.recordings.csv_dialect.read_csv_columns`."""

    def __init__(self, path: Path, dialect):
        from sinscli.recordings.csv_dialect import read_csv_columns

        self.where = str(path)
        self.df, self.lines, self.dialect = read_csv_columns(path, dialect)
        self.n_rows = len(self.df)

    def has(self, name):
        return name in self.df.columns

    def available(self):
        return (f"the CSV has {', '.join(map(str, self.df.columns))} "
                f"({self.dialect.text()})")

    def row(self, i):
        """Data row ``i`` (0-based) as messages name it: its 1-based line in the file (or,
        when quoted fields span lines and the lines are not known, the 1-based count of
        data rows)."""
        if self.lines is not None:
            return f"line {int(self.lines[i])}"
        return f"data row {i + 1} (counted from 1)"

    def _column(self, name, key, mapping):
        if not self.has(name):
            raise self.missing(name, key, mapping)
        col = self.df[name]
        if col.ndim != 1:
            raise ArtefactError(f"{self.where}: column {name!r} (mapping {mapping} {key}) "
                                f"appears {col.shape[1]} times in the header "
                                f"({self.dialect.text()})")
        return col

    def floats(self, names, key, mapping, width, nan_ok=False):
        import pandas as pd

        if len(names) != width:
            raise ArtefactError(f"{self.where}: mapping {mapping} {key} names "
                                f"{len(names)} column(s); a CSV needs {width}, one per "
                                "component")
        out = np.empty((self.n_rows, width))
        for j, name in enumerate(names):
            raw = self._column(name, key, mapping)
            col = pd.to_numeric(raw, errors="coerce").to_numpy(dtype=float)
            bad = ~np.isfinite(col)
            if nan_ok:
                bad &= ~(raw.isna().to_numpy() | np.isnan(col) & _is_nan_text(raw))
            if bad.any():
                r = int(np.argmax(bad))
                what = "missing or non-numeric" if not nan_ok else "non-numeric or infinite"
                raise ArtefactError(f"{self.where}: column {name!r} has {int(bad.sum())} "
                                    f"{what} value(s), first at {self.row(r)} "
                                    f"({_cell(raw.iloc[r])})")
            out[:, j] = col
        return out, list(names)


    def labels(self, name, key, mapping):
        lab = self._column(name, key, mapping)
        return np.where(lab.isna(), "", lab.astype(str)).astype(object)

    def datetimes(self, name, key, mapping):
        import pandas as pd

        raw = self._column(name, key, mapping)
        stamps = pd.to_datetime(raw.astype(str), format="ISO8601", utc=True, errors="coerce")
        bad = stamps.isna().to_numpy()
        if bad.any():
            r = int(np.argmax(bad))
            raise ArtefactError(f"{self.where}: column {name!r} has {int(bad.sum())} value(s) "
                                f"that are not ISO 8601 date-times (mapping {mapping} "
                                f"time_unit: datetime), first at {self.row(r)} "
                                f"({_cell(raw.iloc[r])})")
        ns = stamps.dt.as_unit("ns").astype("int64").to_numpy()
        return ns, [str(v) for v in raw.tolist()]

    def integers(self, name):
        import pandas as pd

        col = self.df[name]
        return col.to_numpy(dtype=np.int64) if pd.api.types.is_integer_dtype(col) else None


def _cell(value) -> str:
    """A cell as the file has it: ``empty``, or its text quoted."""
    import pandas as pd

    if value is None or (not isinstance(value, str) and pd.isna(value)):
        return "empty"
    return repr(str(value))


def _is_nan_text(raw) -> np.ndarray:
    """Cells that say NaN in words (a reference without a fix)."""
    text = raw.astype(str).str.strip().str.lower()
    return text.isin(["nan", "-nan", "+nan"]).to_numpy()


class NpzSource(Source):
    """A NumPy ``.npz`` archive: 1-D arrays are columns, (N, k) arrays k columns."""

    noun = "array"

    def __init__(self, path: Path):
        import zipfile

        self.where = str(path)
        try:
            with np.load(path, allow_pickle=False) as z:
                self.arrays = {k: z[k] for k in z.files}
        except (zipfile.BadZipFile, ValueError, OSError, EOFError) as exc:
            raise ArtefactError(f"{path}: not a readable .npz archive "
                                f"({str(exc).splitlines()[0] if str(exc) else type(exc).__name__})") from None
        lengths = {len(a) for a in self.arrays.values() if a.ndim >= 1}
        self.n_rows = max(lengths) if lengths else 0

    def has(self, name):
        return name in self.arrays

    def available(self):
        shapes = ", ".join(f"{k} {'x'.join(map(str, a.shape)) or 'scalar'}"
                           for k, a in self.arrays.items())
        return f"the archive has {shapes}"

    def _array(self, name, key, mapping):
        if not self.has(name):
            raise self.missing(name, key, mapping)
        return self.arrays[name]

    def floats(self, names, key, mapping, width, nan_ok=False):
        arrays = [self._array(n, key, mapping) for n in names]
        if len(names) == 1:
            a = arrays[0]
            if width == 1 and a.ndim == 1:
                a = a[:, None]
            if a.ndim != 2 or a.shape[1] != width:
                hint = " (transposed? store it as N x k)" if a.ndim == 2 and \
                    a.shape[0] == width else ""
                raise ArtefactError(f"{self.where}: array {names[0]!r} (mapping {mapping} "
                                    f"{key}) has shape {a.shape}, expected (N, {width}){hint}")
            labels = [f"{names[0]}[:, {j}]" for j in range(width)]
        elif len(names) == width:
            for name, a in zip(names, arrays):
                if a.ndim != 1:
                    raise ArtefactError(f"{self.where}: array {name!r} (mapping {mapping} "
                                        f"{key}) has shape {a.shape}, expected (N,)")
            a = np.stack(arrays, axis=1)
            labels = list(names)
        else:
            raise ArtefactError(f"{self.where}: mapping {mapping} {key} names {len(names)} "
                                f"arrays; give {width} 1-D arrays or one (N, {width}) array")
        if not np.issubdtype(a.dtype, np.number) or np.issubdtype(a.dtype, np.complexfloating):
            raise ArtefactError(f"{self.where}: array {names[0]!r} (mapping {mapping} {key}) "
                                f"holds {a.dtype} values, expected real numbers")
        out = a.astype(np.float64)
        bad = np.isinf(out) if nan_ok else ~np.isfinite(out)
        if bad.any():
            r, j = (int(v) for v in np.argwhere(bad)[0])
            raise ArtefactError(f"{self.where}: {self.noun} {labels[j]!r} has "
                                f"{int(bad[:, j].sum())} NaN or infinite value(s), first at "
                                f"{self.row(r)} ({float(out[r, j])!r})")
        return out, labels

    def labels(self, name, key, mapping):
        a = self._array(name, key, mapping)
        if a.ndim != 1:
            raise ArtefactError(f"{self.where}: array {name!r} (mapping {mapping} {key}) has "
                                f"shape {a.shape}, expected (N,)")
        return np.asarray([str(v) for v in a.tolist()], dtype=object)

    def scalar(self, name, key, mapping):
        a = self._array(name, key, mapping)
        if a.size != 1 or not np.issubdtype(a.dtype, np.number):
            raise ArtefactError(f"{self.where}: array {name!r} (mapping {mapping} {key}) "
                                f"holds {a.size} value(s) of {a.dtype}, expected one number")
        v = float(a.reshape(()))
        if not np.isfinite(v) or v <= 0:
            raise ArtefactError(f"{self.where}: array {name!r} (mapping {mapping} {key}) is "
                                f"{v!r}, expected a positive sample rate in Hz")
        return v

    def datetimes(self, name, key, mapping):
        a = self._array(name, key, mapping)
        if not np.issubdtype(a.dtype, np.datetime64) or a.ndim != 1:
            raise ArtefactError(f"{self.where}: array {name!r} (mapping {mapping} {key}) holds "
                                f"{a.dtype} values of shape {a.shape}; time_unit datetime "
                                "needs a 1-D datetime64 array")
        ns = a.astype("datetime64[ns]")
        bad = np.isnat(ns)
        if bad.any():
            raise ArtefactError(f"{self.where}: array {name!r} has {int(bad.sum())} NaT "
                                f"value(s), first at {self.row(int(np.argmax(bad)))}")
        return ns.astype(np.int64), [str(v) for v in ns]

    def integers(self, name):
        a = self.arrays[name]
        return a.astype(np.int64) if np.issubdtype(a.dtype, np.integer) else None


def open_source(path: Path, fmt: str, dialect) -> Source:
    """The recording at ``path`` as ``fmt`` (``csv`` or ``npz``; a ROS bag:
    :class:`.rosbag.RosbagSource`)."""
    return NpzSource(path) if fmt == "npz" else CsvSource(path, dialect)

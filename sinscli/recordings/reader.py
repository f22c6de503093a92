"""One recording file read through its (single-file) mapping: the named columns checked
and read, rows put in time order, the time base fitted (:mod:`.time_base`). The importer
(:mod:`.importer`) makes the table of one file; :mod:`.multifile` merges two."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sinscli.errors import ArtefactError, ConfigError, SinsError
from sinscli.io.atomic import require_file
from sinscli.recordings import time_base
from sinscli.recordings.mapping import DATETIME, Mapping, file_format
from sinscli.units import TIME_UNITS


def _same_rows(values: np.ndarray, n: int, source, key: str, names, mp: str,
               sensor: str = "gyro") -> np.ndarray:
    if len(values) != n:
        raise ArtefactError(f"{source.where}: {source.noun} {', '.join(names)} (mapping {mp} "
                            f"{key}) has {len(values)} rows, the {sensor} {n}")
    return values


def _time(source, mapping: Mapping, n: int, mp: str, sensor: str = "gyro", prefix: str = ""):
    """The time column: its values (float), the same as int64 when they are integers
    (date-times: ns since 1970 UTC) for exact subtraction, the factor to s, and the
    date-times' text (None for numbers)."""
    name = mapping.columns.time
    if mapping.time_unit == DATETIME:
        ns, text = source.datetimes(name, prefix + "columns.time", mp)
        _same_rows(ns, n, source, prefix + "columns.time", (name,), mp, sensor)
        return ns.astype(float), ns, 1e-9, text
    values, _ = source.floats((name,), prefix + "columns.time", mp, 1)
    values = _same_rows(values[:, 0], n, source, prefix + "columns.time", (name,), mp, sensor)
    return values, source.integers(name), TIME_UNITS[mapping.time_unit], None


@dataclass
class FileData:
    """One recording file read through its (single-file) mapping, rows in time order.

    ``gyro``/``accel`` (N, 3) as written (None where the file has none), their column
    labels, a reference and section labels; ``t`` (N,) s from the first stamp, ``t0`` s,
    ``tb`` its fitted :class:`~.time_base.TimeBase` (not yet enforced), ``rows`` the
    file's row of each row (for messages), ``epoch`` the first stamp as an integer and
    its factor to s when the stamps are integers (exact offsets between files).
    """

    path: Path
    fmt: str
    source: object
    mapping: Mapping
    gyro: np.ndarray | None
    g_labels: list | None
    accel: np.ndarray | None
    a_labels: list | None
    ref_values: np.ndarray | None
    ref_labels: list | None
    labels: np.ndarray | None
    t: np.ndarray
    t0: float
    t0_meta: dict
    order_info: dict
    rows: np.ndarray
    tb: time_base.TimeBase
    epoch: tuple | None = None
    ints: np.ndarray | None = None      # the stamps as integers, in time order
    written: object = None              # each row's stamp as written, in time order
    filled: dict | None = None          # the gaps filled (:mod:`.gap_fill`), with row flags

    def row(self, i: int) -> str:
        return self.source.row(int(self.rows[int(i)]))

    def fill_gaps(self, k_max: int) -> "FileData":
        """Gaps of at most ``k_max`` missing samples filled (:mod:`.gap_fill`)."""
        from sinscli.recordings.gap_fill import fill_gaps

        if k_max <= 0 or not self.tb.fitted:
            return self
        out, report = fill_gaps(self, k_max)
        return out if report is None else dataclasses.replace(out, filled=report)

    def enforce(self, split: bool, mp: str, fill: int = 0) -> None:
        """The single-file checks of the time base: gaps (unless ``split``; ``fill``, the
        largest gap filled, named when one is left), jitter."""
        try:
            time_base.enforce(self.tb, self.t, self.row, self.t0, split, mp, fill)
        except SinsError as exc:
            raise exc.located(self.path)

    def rows_between(self, a: int, b: int) -> "FileData":
        """Rows ``a:b`` as a file of their own: ``t`` from row ``a``, time base refitted."""
        def cut(v):
            return None if v is None else v[a:b]

        t = self.t[a:b] - self.t[a]
        tb = (time_base.fit_time_base(t, self.tb.tolerance, self.tb.source) if self.tb.fitted
              else time_base.given_rate(b - a, 1.0 / self.tb.h, self.tb.source,
                                        self.tb.tolerance))
        t0_meta = dict(self.t0_meta)
        if t0_meta:
            t0_meta["value"] = self.stamp_text(a)
        epoch = None if self.epoch is None else (int(self.ints[a]), self.epoch[1])
        out = dataclasses.replace(
            self, gyro=cut(self.gyro), accel=cut(self.accel), ref_values=cut(self.ref_values),
            labels=cut(self.labels), t=t, t0=self.t0 + float(self.t[a]), t0_meta=t0_meta,
            rows=self.rows[a:b], tb=tb, epoch=epoch, ints=cut(self.ints),
            written=cut(self.written),
            filled=None if self.filled is None else {**self.filled,
                                                      "flags": self.filled["flags"][a:b]})
        return out

    def stamp_text(self, i: int):
        """Row ``i``'s stamp as written."""
        v = self.written[i]
        return v.item() if isinstance(v, np.generic) else v


def read_file(path: Path, mapping: Mapping, mp: str, sort: bool = False,
              prefix: str = "") -> FileData:
    """Read one recording file through its mapping: every named column checked to exist
    and to hold numbers, rows put in time order, the time base fitted (not enforced:
    :meth:`FileData.enforce`). Raises :class:`SinsError` naming the file and the
    column or key at fault (``prefix``: before the keys it names, e.g. ``files.accel.``)."""
    from sinscli.recordings.sources import open_source

    base, cols = Path(mp).parent, mapping.columns
    fmt = file_format(mapping, path)
    if fmt != "rosbag":                 # a ROS 2 bag is a folder: its reader checks it
        require_file(path, "an .npz archive" if fmt == "npz" else "a CSV file")
    if fmt == "csv" and mapping.sample_rate_key is not None:
        raise ConfigError(f"{mp}: sample_rate_key names an array of an .npz archive; "
                          f"{path} is read as CSV (give sample_rate_hz or columns.time)")
    if fmt == "rosbag":
        from sinscli.recordings.rosbag import RosbagSource

        source = RosbagSource(path, mapping.topic)
    else:
        source = open_source(path, fmt, mapping.csv)
    # a column the mapping names but the file lacks: refused before any value is read
    for key, names in ((prefix + "columns.gyro", cols.gyro or ()),
                       (prefix + "columns.accel", cols.accel or ()),
                       (prefix + "columns.time", (cols.time,) if cols.time else ()),
                       (prefix + "columns.section", (cols.section,) if cols.section else ()),
                       (prefix + "reference.columns", mapping.reference.columns
                        if mapping.reference else ())):
        for name in names:
            if not source.has(name):
                raise source.missing(name, key, mp)
    first_sensor = "gyro" if cols.gyro else "accel"
    gyro = g_labels = accel = a_labels = None
    n = None
    if cols.gyro:
        gyro, g_labels = source.floats(cols.gyro, prefix + "columns.gyro", mp, 3)
        gyro = _decoded(gyro, mapping, "gyro", cols.gyro, path)
        n = len(gyro)
    if n is not None and n < 2 or n is None and source.n_rows < 2:
        raise ArtefactError(f"{path}: {n if n is not None else source.n_rows} data row(s), "
                            "need at least 2")
    if cols.accel:
        accel, a_labels = source.floats(cols.accel, prefix + "columns.accel", mp, 3)
        accel = _decoded(accel, mapping, "accel", cols.accel, path)
        if n is None:
            n = len(accel)
        _same_rows(accel, n, source, prefix + "columns.accel", cols.accel, mp, first_sensor)
    ref = mapping.reference
    ref_values = ref_labels = None
    if ref is not None:
        width = 4 if ref.kind == "quaternion" else 3
        ref_key = prefix + "reference.columns"
        ref_values, ref_labels = source.floats(ref.columns, ref_key, mp, width, nan_ok=True)
        _same_rows(ref_values, n, source, ref_key, ref.columns, mp, first_sensor)
    labels = None
    if mapping.sections_json is not None:
        from sinscli.recordings.sections import read_sections_json

        labels = read_sections_json(base / mapping.sections_json, n)
    elif cols.section is not None:
        sec_key = prefix + "columns.section"
        labels = _same_rows(source.labels(cols.section, sec_key, mp), n, source, sec_key,
                            (cols.section,), mp, first_sensor)

    # -- time: order, offset, fitted grid ---------------------------------------------------
    perm = None
    tol = mapping.time_base.jitter_tolerance
    t0_meta: dict = {}
    ints = written = epoch = None
    if cols.time:
        values, ints, factor, text = _time(source, mapping, n, mp, first_sensor, prefix)
        try:
            perm, order_info = time_base.order(values if ints is None else ints,
                                               sort or mapping.sort, source.row,
                                               source.shown(cols.time), mp, text)
        except SinsError as exc:
            raise exc.located(path)
        if perm is not None:
            values = values[perm]
            ints = ints[perm] if ints is not None else None
        first = ints[0] if ints is not None else values[0]
        rel = (ints - ints[0]).astype(float) if ints is not None else values - values[0]
        # ms, us, ns: divided by 1e3, 1e6, 1e9 (exact), so integer stamps are rounded once
        per_s = round(1.0 / factor) if factor < 1.0 else None
        t = rel / per_s if per_s else rel * factor
        t0 = float(first) / per_s if per_s else float(first) * factor
        written = values if ints is None else ints
        if text is not None:
            written = text if perm is None else [text[int(i)] for i in perm]
        t0_meta = {"column": cols.time, "unit": mapping.time_unit,
                   "value": first.item() if text is None else written[0]}
        if ints is not None:
            epoch = (int(first), factor)
        what = source.time_source(cols.time, mapping.time_unit)
        tb = time_base.fit_time_base(t, tol, what)
    else:
        if mapping.sample_rate_hz is not None:
            rate, what = mapping.sample_rate_hz, f"sample_rate_hz (mapping {mp})"
        else:
            rate = source.scalar(mapping.sample_rate_key, "sample_rate_key", mp)
            what = f"array {mapping.sample_rate_key!r} (sample_rate_key, mapping {mp})"
        tb = time_base.given_rate(n, rate, what, tol)
        t, t0, order_info = np.arange(n) / rate, 0.0, {"sorted": False, "steps_back": 0}

    def take(a):
        return a if a is None or perm is None else a[perm]

    out = FileData(path, fmt, source, mapping, take(gyro), g_labels, take(accel), a_labels,
                   take(ref_values), ref_labels, take(labels), t, t0, t0_meta, order_info,
                   perm if perm is not None else np.arange(n), tb, epoch, ints, written)
    return out


def _decoded(values, mapping, triad: str, names, path):
    """Signed counts of a raw triad whose mapping describes its encoding; else as read."""
    from sinscli.errors import SinsError
    from sinscli.sensors import counts as raw_counts

    if getattr(mapping, "raw", None) is None or getattr(mapping, f"{triad}_unit") != "raw":
        return values
    try:
        return raw_counts.decode(values, mapping.raw, f"columns {', '.join(names)}")
    except SinsError as exc:
        raise exc.located(path)

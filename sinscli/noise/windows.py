"""The stretches of a record to analyse: a time window, labelled sections, or the longest
static stretch found in the data.

Detection is the product's one static detector (:mod:`sinscli.statics`, as `sinscli align`
and `integrate --bias-window` use it) with a window of ``block_s`` and the variance factor
``factor``, in two streamed passes: the noise floor (the quietest tenth of the record's
windows), then the static samples; the stretch is the longest static interval of at
least ``min_blocks`` windows. Memory ``O(rows / window)``; the channels are the record's
own (rates or increments, any units).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sinscli.errors import SinsError
from sinscli.io.schemas import SECTION, T


@dataclass(frozen=True)
class Stretch:
    """Rows ``start:stop`` of the record (``stop`` exclusive) and their times (s)."""

    start: int
    stop: int
    t0: float
    t1: float

    @property
    def rows(self) -> int:
        return self.stop - self.start


def whole(record) -> list[Stretch]:
    """The whole record as one stretch."""
    t0 = t1 = None
    for _, data in record.chunks([], 0, 1):
        t0 = float(data[T][0])
    t1 = t0 + (record.n_rows - 1) * record.h
    return [Stretch(0, record.n_rows, t0, t1)]


def time_window(record, t_start: float, t_end: float) -> list[Stretch]:
    """Rows with ``t_start ≤ t ≤ t_end`` (s, the record's own time column)."""
    if not t_end > t_start:
        raise SinsError(f"window {t_start:g}:{t_end:g} s is empty (end must exceed start)")
    first = last = t_first = t_last = None
    lo = hi = None
    for pos, data in record.chunks([], uniform=False):     # the stretch is checked when read
        t = data[T]
        lo = float(t[0]) if lo is None else lo
        hi = float(t[-1]) if len(t) else hi
        inside = np.flatnonzero((t >= t_start) & (t <= t_end))
        if inside.size:
            if first is None:
                first, t_first = pos + int(inside[0]), float(t[inside[0]])
            last, t_last = pos + int(inside[-1]), float(t[inside[-1]])
    tol = 1e-9 * max(1.0, abs(t_start), abs(t_end))
    if lo is not None and (t_start < lo - tol - record.h or t_end > hi + tol + record.h):
        how = "reaches outside" if first is not None else "lies outside"
        raise SinsError(f"{record.path}: window {t_start:g}:{t_end:g} s {how} the record "
                        f"(time stamps {lo:g} to {hi:g} s); give a window within them")
    if first is None:
        raise SinsError(f"{record.path}: no sample in the window {t_start:g}:{t_end:g} s")
    return [Stretch(first, last + 1, t_first, t_last)]


def sections(record, names) -> list[Stretch]:
    """The runs of rows whose ``section`` label is one of ``names`` (in record order)."""
    if SECTION not in record.columns:
        raise SinsError(f"{record.path}: no 'section' column (the record has no labelled "
                        "sections; use <<window>> or <<detect>>)")
    names = set(names)
    runs: list[list] = []
    seen: set[str] = set()
    prev_in, prev_label = False, None
    for pos, data in record.chunks([SECTION], uniform=False):  # each run checked when read
        lab = data[SECTION].astype(str)
        t = data[T]
        for i in np.flatnonzero(np.isin(lab, list(names))):
            row, label = pos + int(i), lab[i]
            seen.add(label)
            if prev_in is not False and prev_in == row - 1 and label == prev_label:
                runs[-1][1], runs[-1][3] = row + 1, float(t[i])
            else:
                runs.append([row, row + 1, float(t[i]), float(t[i])])
            prev_in, prev_label = row, label
    absent = sorted(names - seen)
    if absent:
        raise SinsError(f"{record.path}: no section named {', '.join(map(repr, absent))}")
    return [Stretch(a, b, t0, t1) for a, b, t0, t1 in runs]


def _triads(channels):
    """(gyro columns, accel columns or None) of the channels judged; a triad's missing axes
    are zeros (constant: they never count as motion)."""
    from sinscli.io.schemas import ACCEL, GYRO

    g = [c if c in channels else None for c in GYRO]
    a = [c if c in channels else None for c in ACCEL]
    return g, (a if any(a) else None)


def _stack(data, cols, n):
    return np.stack([data[c] if c is not None else np.zeros(n) for c in cols], axis=1)


def detect(record, channels, block_s: float = 0.5, factor: float = 3.0,
           min_blocks: int = 4) -> list[Stretch]:
    """The longest static stretch of the record (module docstring).

    Parameters
    ----------
    record : :class:`~sinscli.noise.source.ChunkedImu`
    channels : columns judged (gyro and accelerometer axes).
    block_s : the detector's window, s.
    factor : a static window's variance over the measured noise variance, at most.
    min_blocks : fewest windows the stretch spans.

    Raises
    ------
    SinsError
        If no static stretch of ``min_blocks`` windows exists.
    """
    from sinscli.static_intervals import Runs
    from sinscli.statics import FloorAccumulator, Scanner, StaticDetector

    fs = 1.0 / record.h
    det = StaticDetector(window_s=block_s, factor=factor, min_duration_s=min_blocks * block_s)
    w = det.window_samples(fs, record.n_rows)
    if record.n_rows < (min_blocks + 2) * w:
        raise SinsError(f"{record.path}: too short to detect a static stretch "
                        f"({record.n_rows} samples, windows of {w})")
    gcols, acols = _triads(channels)
    cols = [c for c in (*gcols, *(acols or ())) if c is not None]
    acc = FloorAccumulator(fs, det, record.n_rows, acols is not None)
    for _, data in record.chunks(cols):
        n = len(data[cols[0]])
        acc.add(_stack(data, gcols, n), None if acols is None else _stack(data, acols, n))
    floor = acc.floor(str(record.path))
    scan, runs = Scanner(w, det, floor), Runs()
    for _, data in record.chunks(cols):
        n = len(data[cols[0]])
        got = scan.add(_stack(data, gcols, n), None if acols is None else _stack(data, acols, n))
        if got is not None:
            runs.add(*got)
    found = runs.intervals(record.n_rows, int(np.ceil(det.min_duration_s * fs - 1e-9)))
    if not found:
        longest = max((e - s for s, e in runs.runs), default=0)
        raise SinsError(f"{record.path}: no static stretch of {min_blocks} windows of "
                        f"{w * record.h:g} s found (the longest is {longest * record.h:.3g} s)")
    start, stop = max(found, key=lambda r: r[1] - r[0])
    t_first = _time_at(record, start)
    return [Stretch(start, stop, t_first, t_first + (stop - 1 - start) * record.h)]


def _time_at(record, row: int) -> float:
    for _, data in record.chunks([], row, row + 1):
        return float(data[T][0])
    raise SinsError(f"{record.path}: no row {row}")

"""Rows of a record found and read without loading it: the span to integrate (``--section``,
``--window``), a static window's data for the bias, a few rows — one column at a time, in
batches, for the streamed pipeline (:mod:`sinscli.pipeline.streamed`). The rules are those
of the whole-record run (:func:`sinscli.pipeline.bias.window_rows`, ``run._span``).
"""

from __future__ import annotations

import numpy as np

from sinscli.errors import SinsError
from sinscli.stream.source import BATCH_ROWS


def read_rows(stream, names, lo: int, hi: int) -> dict:
    """Columns ``names`` of rows ``lo`` … ``hi`` − 1, concatenated."""
    parts = [cols for _, cols in stream.batches(names, lo, hi)]
    if not parts:
        return {n: np.empty(0) for n in names}
    return {n: np.concatenate([p[n] for p in parts]) for n in names}


def window_span(stream, window, option: str, where: str, batch_rows: int = BATCH_ROWS) -> slice:
    """Rows whose stamps lie in ``window = (t0, t1)`` (s), read from the time column alone;
    refused as :func:`sinscli.pipeline.bias.window_rows` refuses."""
    from sinscli.io.schemas import T

    t0, t1 = window
    tol = 1e-9 * max(1.0, abs(t0), abs(t1))
    first = last = None
    ends = []
    for row, cols in stream.batches([T], 0, None, batch_rows):
        t = cols[T]
        if not ends:
            ends = [t[0], t[1] if len(t) > 1 else None]
        if ends[1] is None and row > 0:
            ends[1] = t[0]
        inside = np.flatnonzero((t >= t0 - tol) & (t <= t1 + tol))
        if len(inside):
            first = row + int(inside[0]) if first is None else first
            last = row + int(inside[-1])
        end = t[-1]
    step = ends[1] - ends[0] if ends and ends[1] is not None else 0.0
    if not ends or t0 < ends[0] - tol - step or t1 > end + tol:
        lo, hi = (ends[0], end) if ends else (np.nan, np.nan)
        raise SinsError(f"{option} {t0:g}:{t1:g} s lies outside the record ({where}: time "
                        f"stamps {lo:g} to {hi:g} s)")
    count = 0 if first is None else last - first + 1
    if count < 2:
        raise SinsError(f"{option} {t0:g}:{t1:g} s holds {count} sample(s) of {where}")
    return slice(first, last + 1)


def span_rows(stream, spec, where: str, batch_rows: int = BATCH_ROWS):
    """(first row, one past the last, label) of the span to integrate."""
    from sinscli.io.schemas import SECTION

    if spec.section is not None:
        if not stream.has(SECTION):
            raise SinsError(f"--section {spec.section}: {where} has no 'section' column")
        idx, known = [], set()
        for row, cols in stream.batches([SECTION], 0, None, batch_rows):
            labels = cols[SECTION].astype(str)
            known.update(labels)
            idx.append(row + np.flatnonzero(labels == spec.section))
        idx = np.concatenate(idx) if idx else np.empty(0, dtype=int)
        if not len(idx):
            raise SinsError(f"--section {spec.section}: no such section in {where} (it has "
                            f"{', '.join(sorted(known - {''})) or 'none'})")
        if idx[-1] - idx[0] + 1 != len(idx):
            raise SinsError(f"--section {spec.section}: its rows are not contiguous in {where}")
        return int(idx[0]), int(idx[-1]) + 1, {"section": spec.section}
    if spec.window is not None:
        s = window_span(stream, spec.window, "--window", where, batch_rows)
        return s.start, s.stop, {"window_s": list(spec.window)}
    return 0, stream.rows, {"whole": True}


def window_reader(stream, doc, where: str, h: float):
    """``window_data(option, (t0, t1))`` for :func:`sinscli.pipeline.steps.gyro_bias`: the
    window's calibrated rates, specific force (or None), stamps and rows, read alone."""
    from sinscli.io.schemas import ACCEL, GYRO, T
    from sinscli.pipeline import calibration as cal

    def window_data(option, window):
        s = window_span(stream, window, option, where)
        lo = max(s.start - 1, 0)
        accel = stream.has(*ACCEL)
        cols = read_rows(stream, [T, *GYRO, *(ACCEL if accel else ())], lo, s.stop)
        t = cols[T]
        step = np.diff(t, prepend=t[0] - h)[s.start - lo:]
        t = t[s.start - lo:]
        kind, akind = stream.meta["gyro_kind"], stream.meta.get("accel_kind")
        gyro = np.stack([cols[c] for c in GYRO], axis=1)[s.start - lo:]
        f = np.stack([cols[c] for c in ACCEL], axis=1)[s.start - lo:] if accel else None
        if doc is not None:
            if isinstance(doc.get("gyro"), dict):
                gyro, kind = cal.calibrate_outputs(doc, "gyro", gyro, kind, step)
            if f is not None and isinstance(doc.get("accel"), dict):
                f, akind = cal.calibrate_outputs(doc, "accel", f, akind, step)
        rate = gyro / step[:, None] if kind == "increment" else gyro
        if f is not None and akind == "increment":
            f = f / step[:, None]
        return rate, f, t, s
    return window_data

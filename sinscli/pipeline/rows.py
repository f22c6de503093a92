"""Rows of a record found and read without loading it: the span to integrate (``section``,
``window``), a static window's data for the bias, a few rows — a column at a time, in
batches, from any source (:class:`sinscli.stream.source.TableStream`, or
:class:`~sinscli.stream.source.MemorySource` for a table in memory).

Errors name the spec field (``SinsError.option``) and the source's file.
"""

from __future__ import annotations

import math

import numpy as np

from sinscli.errors import SinsError
from sinscli.stream.source import BATCH_ROWS


def read_rows(stream, names, lo: int, hi: int) -> dict:
    """Columns ``names`` of rows ``lo`` … ``hi`` − 1, concatenated."""
    parts = [cols for _, cols in stream.batches(names, lo, hi)]
    if not parts:
        return {n: np.empty(0) for n in names}
    return {n: np.concatenate([p[n] for p in parts]) for n in names}


def window_span(stream, window, option: str, batch_rows: int = BATCH_ROWS) -> slice:
    """Rows whose stamps lie in ``window = (t0, t1)`` (s), read from the time column alone.
    SinsError naming ``option`` when the window lies outside the record (by more than one
    sample interval before its first stamp) or holds fewer than two samples."""
    from sinscli.io.schemas import T

    t0, t1 = window
    # an open end (T0:, stored as inf) runs to the record's last stamp
    tol = 1e-9 * max(1.0, abs(t0), abs(t1) if np.isfinite(t1) else 0.0)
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
    if not ends or t0 < ends[0] - tol - step or t0 > end + tol or (
            t1 > end + tol and math.isfinite(t1)):
        lo, hi = (ends[0], end) if ends else (np.nan, np.nan)
        how = "reaches outside" if first is not None else "lies outside"
        raise SinsError(f"{how} the record (time stamps {lo:g} to {hi:g} s); give a window "
                        "within them", option=option, value=window, file=stream.path)
    count = 0 if first is None else last - first + 1
    if count < 2:
        raise SinsError(f"holds {count} sample(s) of the record", option=option,
                        value=window, file=stream.path)
    return slice(first, last + 1)


def span_rows(stream, spec, batch_rows: int = BATCH_ROWS):
    """(first row, one past the last, label) of the span to integrate."""
    from sinscli.io.schemas import SECTION

    if spec.section is not None:
        def bad(text):
            return SinsError(text, option="section", value=spec.section, file=stream.path)
        if not stream.has(SECTION):
            raise bad("the record has no 'section' column")
        idx, known = [], set()
        for row, cols in stream.batches([SECTION], 0, None, batch_rows):
            labels = cols[SECTION].astype(str)
            known.update(labels)
            idx.append(row + np.flatnonzero(labels == spec.section))
        idx = np.concatenate(idx) if idx else np.empty(0, dtype=int)
        if not len(idx):
            raise bad(f"no such section (the record has "
                      f"{', '.join(sorted(known - {''})) or 'none'})")
        if idx[-1] - idx[0] + 1 != len(idx):
            raise bad("its rows are not contiguous in the record")
        return int(idx[0]), int(idx[-1]) + 1, {"section": spec.section}
    if spec.window is not None:
        s = window_span(stream, spec.window, "window", batch_rows)
        return s.start, s.stop, {"window_s": [float(v) if math.isfinite(v) else None
                                              for v in spec.window]}
    if spec.alignment is not None:
        # the alignment's attitude holds on its static window only: with no span given the
        # integration starts there rather than being refused at the record's first stamp
        w = _alignment_window(spec.alignment)
        try:
            s = window_span(stream, (w.t_start_s, np.inf), "alignment", batch_rows)
        except SinsError as exc:
            raise alignment_not_here("", w, exc, stream.path) from None
        return s.start, s.stop, {"from_alignment_s": float(w.t_start_s)}
    return 0, stream.rows, {"whole": True}


def alignment_not_here(made: str, w, exc: SinsError, path=None) -> SinsError:
    """The error of an alignment whose static window ``w`` lies (partly) outside this
    record, from ``exc``, the window's refusal (its record's stamps kept)."""
    import re

    stamps = re.search(r"\(time stamps [^)]*\)", exc.message)
    return SinsError(f"{made + ': ' if made else ''}its static window {w.t_start_s:g}–"
                     f"{w.t_end_s:g} s is not in this record"
                     f"{' ' + stamps.group(0) if stamps else ''}: an alignment belongs to the "
                     "record it was made from; align this record", option="alignment",
                     file=path)


def _alignment_window(alignment):
    """The static window of ``alignment`` (a path or an
    :class:`~sinscli.alignment.Alignment`)."""
    from sinscli.alignment import Alignment, read_alignment

    a = alignment if isinstance(alignment, Alignment) else read_alignment(alignment)
    return a.window


def _outputs(stream, calibration, cols, step, accel: bool):
    """Calibrated rates (n, 3) rad/s and specific force (n, 3) m/s² (or None) of read rows
    whose sample intervals are ``step`` (n,)."""
    from sinscli.io.schemas import ACCEL, GYRO
    from sinscli.pipeline import calibration as cal

    kind, akind = stream.meta["gyro_kind"], stream.meta.get("accel_kind")
    n = len(step)
    gyro = np.stack([cols[c] for c in GYRO], axis=1)[-n:]
    f = np.stack([cols[c] for c in ACCEL], axis=1)[-n:] if accel else None
    if calibration is not None:
        done = cal.calibrate_triads(calibration, {"gyro": (gyro, kind), "accel": (f, akind)},
                                    step)
        (gyro, kind), (f, akind) = done["gyro"], done["accel"]
    rate = gyro / step[:, None] if kind == "increment" else gyro
    if f is not None and akind == "increment":
        f = f / step[:, None]
    return rate, f


def window_reader(stream, calibration, h: float):
    """``window_data(option, (t0, t1))`` for :func:`sinscli.pipeline.steps.gyro_bias`: the
    window's calibrated rates, specific force (or None), stamps and rows, read alone.
    ``window_data.floor()``: the noise floor of the whole record's calibrated outputs
    (:func:`sinscli.statics.noise_floor`, one streamed pass, computed once), against which
    a window is judged static."""
    from sinscli.io.schemas import ACCEL, GYRO, T

    accel = stream.has(*ACCEL)

    def window_data(option, window):
        s = window_span(stream, window, option)
        lo = max(s.start - 1, 0)
        cols = read_rows(stream, [T, *GYRO, *(ACCEL if accel else ())], lo, s.stop)
        t = cols[T]
        step = np.diff(t, prepend=t[0] - h)[s.start - lo:]
        rate, f = _outputs(stream, calibration, cols, step, accel)
        return rate, f, t[s.start - lo:], s

    cache = {}

    def floor(detector=None):
        from sinscli.statics import FloorAccumulator, StaticDetector

        key = detector or StaticDetector()
        if key not in cache:
            acc = FloorAccumulator(1.0 / h, key, stream.rows, accel)
            prev = None
            for _, cols in stream.batches([T, *GYRO, *(ACCEL if accel else ())]):
                t = cols[T]
                step = np.diff(t, prepend=t[0] - h if prev is None else prev)
                prev = t[-1]
                acc.add(*_outputs(stream, calibration, cols, step, accel))
            cache[key] = acc.floor(str(getattr(stream, "path", "record")))
        return cache[key]

    window_data.floor = floor
    return window_data

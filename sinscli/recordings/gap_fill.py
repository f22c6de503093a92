"""Fill short gaps of a recording by interpolation, on request (``--fill-gaps K``, mapping
key ``time_base.fill_gaps``), flagging every row made up.

A logger that drops one or two samples now and then (a USB buffer overrun) leaves gaps
(:mod:`.time_base`) that would otherwise refuse the record or split it. A gap of ``m``
missing samples, ``1 ≤ m ≤ K``, is filled with ``m`` rows:

- stamps equally spaced between the two stamps around the gap (each then lies on the
  fitted grid as well as its neighbours do);
- gyro and accelerometer values linear in time between the two neighbours. For rates and
  specific force this is the first-order hold of the signal; for increments (angle or
  velocity per sample) it spreads the neighbours' mean rate over the gap — the increments
  the sensor actually put out there are lost either way, and the metadata says how many;
- a reference attitude NaN (no fix), a section label kept only when both neighbours carry
  the same one.

A gap is filled only when its length is a whole number of intervals to within the jitter
tolerance (``|length − (m + 1) h| ≤ tolerance · h``, half what two stamps on the grid
allow, so that the rows put in stay on it): a step of 2.5 intervals is a clock pause, not
missing samples, and stays a gap.
The output's ``filled`` column is 1 on the rows made up, 0 elsewhere; the metadata
(``time_base.filled``) lists each gap filled (time, samples) and the total.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from sinscli.recordings import time_base

#: the IMU table's column flagging interpolated rows (1) among measured ones (0)
FILLED = "filled"


def fillable(tb: time_base.TimeBase, t: np.ndarray, k_max: int) -> list[tuple[int, int]]:
    """(first row after the gap, samples missing) of each gap of at most ``k_max``
    missing samples whose length is a whole number of intervals within the tolerance."""
    out = []
    for a in tb.starts[1:]:
        length = float(t[a] - t[a - 1])
        m = int(round(length / tb.h)) - 1
        whole = abs(length - (m + 1) * tb.h) <= tb.tolerance * tb.h
        if 1 <= m <= k_max and whole:
            out.append((int(a), m))
    return out


def _insert(values, where: np.ndarray, new):
    """``values`` (N, ...) with ``new`` rows inserted before rows ``where``."""
    return None if values is None else np.insert(values, where, new, axis=0)


def fill_gaps(f, k_max: int):
    """``(FileData, report)``: ``f`` (:class:`~.reader.FileData`) with its gaps of at most
    ``k_max`` samples filled and its time base refitted; the report is None when nothing
    was filled, else ``{"max_samples", "gaps": [{t_s, samples}], "rows"}`` and the
    (N,) int8 ``flags`` (1 on filled rows)."""
    gaps = fillable(f.tb, f.t, k_max)
    if not gaps:
        return f, None
    where, frac = [], []
    for a, m in gaps:
        where += [a] * m
        frac += [j / (m + 1) for j in range(1, m + 1)]
    where, frac = np.asarray(where), np.asarray(frac)

    def between(v):
        if v is None:
            return None
        lo, hi = v[where - 1].astype(float), v[where].astype(float)
        w = frac.reshape(-1, *([1] * (v.ndim - 1)))
        return lo + w * (hi - lo)

    labels = None
    if f.labels is not None:
        lo, hi = f.labels[where - 1], f.labels[where]
        labels = np.insert(f.labels, where, np.where(lo == hi, lo, ""))
    ints = None
    if f.ints is not None:
        lo, hi = f.ints[where - 1], f.ints[where]
        ints = np.insert(f.ints, where, lo + np.round(frac * (hi - lo)).astype(lo.dtype))
    written = f.written
    if isinstance(written, np.ndarray):
        written = np.insert(written, where, between(written) if ints is None
                            else ints[where + np.arange(len(where))])
    elif written is not None:                   # date-times as text: the row before's
        written = list(written)
        for k, i in enumerate(where):
            written.insert(int(i) + k, written[int(i) + k - 1])
    ref = None
    if f.ref_values is not None:
        ref = _insert(f.ref_values, where, np.full((len(where), f.ref_values.shape[1]), np.nan))
    t = np.insert(f.t, where, between(f.t))
    flags = np.insert(np.zeros(len(f.t), dtype=np.int8), where, 1)
    tb = time_base.fit_time_base(t, f.tb.tolerance, f.tb.source)
    out = dataclasses.replace(
        f, gyro=_insert(f.gyro, where, between(f.gyro)),
        accel=_insert(f.accel, where, between(f.accel)), ref_values=ref, labels=labels,
        t=t, rows=np.insert(f.rows, where, f.rows[where - 1]), tb=tb, ints=ints,
        written=written)
    report = {"max_samples": int(k_max),
              "gaps": [{"t_s": float(f.t[a - 1]), "samples": int(m)} for a, m in gaps],
              "rows": int(len(where))}
    return out, {**report, "flags": flags}

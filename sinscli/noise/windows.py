"""The stretches of a record to analyse: a time window, labelled sections, or the longest
static stretch found in the data.

Detection works on blocks of ``block_s`` seconds, one streaming pass, ``O(rows / block)``
memory. A block is *quiet* on a channel (each gyro and accelerometer axis) when its sample
standard deviation is at most ``factor`` times the channel's reference scatter — the
5th percentile of the block standard deviations, i.e. the scatter of the stillest
blocks — and its mean lies within ``factor`` reference scatters of the median mean of the
quiet blocks (a slow turn or a tilt changes the means, not the scatter). A block is static
when it is quiet on every channel; the window is the longest run of static blocks,
trimmed by one block at each end (the blocks next to a motion carry its start or end).
The rule assumes that at least a twentieth of the record is static.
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
    for pos, data in record.chunks([]):
        t = data[T]
        inside = np.flatnonzero((t >= t_start) & (t <= t_end))
        if inside.size:
            if first is None:
                first, t_first = pos + int(inside[0]), float(t[inside[0]])
            last, t_last = pos + int(inside[-1]), float(t[inside[-1]])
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
    for pos, data in record.chunks([SECTION]):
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


def block_stats(record, channels, block: int):
    """Per-block mean and standard deviation of each channel, shapes (B, C) each, and the
    first row of each block (B,). A last partial block is dropped."""
    means, stds, starts = [], [], []
    carry = {c: np.zeros(0) for c in channels}
    row0 = 0
    for pos, data in record.chunks(channels):
        stacked = []
        for c in channels:
            carry[c] = np.concatenate([carry[c], data[c]])
            stacked.append(carry[c])
        n_blocks = len(stacked[0]) // block
        if n_blocks:
            cut = n_blocks * block
            arr = np.stack([s[:cut].reshape(n_blocks, block) for s in stacked], axis=-1)
            means.append(arr.mean(axis=1))
            stds.append(arr.std(axis=1, ddof=1))
            starts.append(row0 + block * np.arange(n_blocks))
            row0 += cut
            for c in channels:
                carry[c] = carry[c][cut:]
    if not means:
        return np.zeros((0, len(channels))), np.zeros((0, len(channels))), np.zeros(0, int)
    return np.concatenate(means), np.concatenate(stds), np.concatenate(starts)


def static_blocks(means: np.ndarray, stds: np.ndarray, factor: float) -> np.ndarray:
    """Boolean (B,): blocks quiet on every channel (module docstring)."""
    ref = np.quantile(stds, 0.05, axis=0)
    pos = np.where(stds > 0, stds, np.inf).min(axis=0)
    ref = np.where(ref > 0, ref, np.where(np.isfinite(pos), pos, 0.0))
    quiet = stds <= factor * ref
    static = quiet.all(axis=1)
    if static.any():
        centre = np.median(means[static], axis=0)
        static &= (np.abs(means - centre) <= factor * ref).all(axis=1)
    return static


def detect(record, channels, block_s: float = 0.5, factor: float = 3.0,
           min_blocks: int = 4) -> list[Stretch]:
    """The longest static stretch of the record (module docstring).

    Parameters
    ----------
    record : :class:`~sinscli.noise.source.ChunkedImu`
    channels : columns judged (gyro and accelerometer axes).
    block_s : block length, s.
    factor : how much noisier than the stillest blocks a static block may be.
    min_blocks : fewest static blocks (after trimming) accepted.

    Raises
    ------
    SinsError
        If no static stretch of ``min_blocks`` blocks exists.
    """
    block = max(int(round(block_s / record.h)), 8)
    means, stds, starts = block_stats(record, channels, block)
    if len(starts) < min_blocks + 2:
        raise SinsError(f"{record.path}: too short to detect a static stretch "
                        f"({len(starts)} blocks of {block} samples)")
    static = static_blocks(means, stds, factor)
    best, run_start, best_len = None, None, 0
    for i, s in enumerate(np.append(static, False)):
        if s and run_start is None:
            run_start = i
        elif not s and run_start is not None:
            if i - run_start > best_len:
                best, best_len = (run_start, i), i - run_start
            run_start = None
    if best is None:
        raise SinsError(f"{record.path}: no static stretch found")
    lo, hi = best
    if lo > 0:
        lo += 1
    if hi < len(static):
        hi -= 1
    if hi - lo < min_blocks:
        raise SinsError(f"{record.path}: the longest static stretch is {hi - lo} blocks of "
                        f"{block * record.h:g} s, fewer than {min_blocks}")
    start, stop = int(starts[lo]), int(starts[hi - 1]) + block
    t_first = _time_at(record, start)
    return [Stretch(start, stop, t_first, t_first + (stop - 1 - start) * record.h)]


def _time_at(record, row: int) -> float:
    for _, data in record.chunks([], row, row + 1):
        return float(data[T][0])
    raise SinsError(f"{record.path}: no row {row}")

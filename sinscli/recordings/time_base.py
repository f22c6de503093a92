"""The time base of a recording with real time stamps: sample interval, jitter, gaps.

Time stamps of real recordings are neither exact nor always complete: a logger rounds them
(to 1 ms, say, which for a 102.4 Hz sensor makes steps of 9 and 10 ms), a USB or network
clock jitters, a buffer overrun drops samples. The importer therefore fits a uniform grid
to the stamps instead of reading the interval off one step.

The fit
    The stamps ``t_i`` of each segment (a run of samples without a gap) are fitted by
    least squares with ``t_i = a_s + h (i - i_s)``: one interval ``h`` for the whole
    recording (one clock), one intercept ``a_s`` per segment (``i_s`` its first row). The
    sample interval is ``h``. A median of the steps would instead return the most common
    rounded step: 10 ms, i.e. 100 Hz, for millisecond stamps of a 102.4 Hz sensor; the fit
    returns 102.4 Hz to about the rounding error over the recording's length.
Jitter
    The residual ``r_i = t_i - a_s - h (i - i_s)`` of each stamp. The recording is
    accepted when every ``|r_i|`` is at most ``jitter_tolerance`` (mapping key
    ``time_base.jitter_tolerance``, default :data:`JITTER_TOLERANCE` = a quarter of the
    sample interval): then every sample lies within a quarter interval of a uniform grid,
    and a fixed-step integrator may use ``h``. Millisecond rounding of a 102.4 Hz
    recording stays below 0.05 intervals, a 0.1 us clock jitter far below. Beyond the
    tolerance the recording is refused, naming the first stamp beyond it.
Gaps
    A step longer than ``(1 + 2 jitter_tolerance) h`` is a gap: two stamps each within the
    tolerance of a uniform grid cannot be further apart, so at least one sample is missing
    or the clock paused. Gaps are found with the fitted ``h`` (iterated from the mean step
    until the set of gaps no longer changes). A recording with gaps is refused
    (naming the first gap's time and length, and how many there are) unless splitting was
    asked for (``time_base.gaps: split`` or ``sinscli import --split-gaps``): then each
    segment becomes an IMU table of its own, all sharing ``h``.

Time axis
    The table's ``t`` is the stamp minus ``t0``, the stamp of the recording's first sample
    (after sorting), so ``t`` starts at 0 and ``t0`` is kept in the metadata as ``t0_s``
    (s, in the recording's own clock). Segments keep that one axis: segment 2 starts where
    its first stamp is, not at 0. ``t`` holds the measured stamps, not the fitted grid; the
    grid of a table is ``time_base.fit_intercept_s + k * sample_interval_s`` for row ``k``.
    Absolute stamps (Unix time in ns, say) are subtracted exactly when the column holds
    integers, before the conversion to seconds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from sinscli.errors import ArtefactError

#: default largest |stamp - fitted grid| accepted, as a fraction of the sample interval
JITTER_TOLERANCE = 0.25
#: the longest gap (missing samples) for which a refusal suggests ``--fill-gaps``: beyond
#: it a straight line through the gap is not a measurement anyone should integrate
FILL_SUGGESTED = 10
#: iterations of the gap search at most (it settles in two or three)
_MAX_ITERATIONS = 20


@dataclass(frozen=True)
class TimeBase:
    """A fitted time base (see the module docstring).

    Attributes
    ----------
    h : sample interval, s
    starts, stops : first row and one past the last row of each segment
    intercepts : fitted ``t`` of each segment's first sample, s
    residual : per row, stamp minus fitted grid, s (zeros for a given rate)
    tolerance : jitter tolerance, fraction of ``h``
    median_step : median of the steps, s (for comparison only)
    source : what gave the time (``"time column 't' (ms)"``, ``"sample_rate_hz …"``)
    fitted : whether ``h`` was fitted to stamps (False: a rate was given)
    """

    h: float
    starts: np.ndarray
    stops: np.ndarray
    intercepts: np.ndarray
    residual: np.ndarray
    tolerance: float
    median_step: float
    source: str
    fitted: bool = True

    @property
    def gap_threshold(self) -> float:
        """A step longer than this is a gap, s."""
        return self.h * (1.0 + 2.0 * self.tolerance)


def given_rate(n: int, rate_hz: float, source: str, tolerance: float) -> TimeBase:
    """The time base of a recording without stamps: ``t = k / rate``."""
    h = 1.0 / rate_hz
    return TimeBase(h, np.array([0]), np.array([n]), np.array([0.0]), np.zeros(n), tolerance,
                    h, source, fitted=False)


def _fit(t: np.ndarray, breaks: np.ndarray):
    n = len(t)
    seg = np.zeros(n, dtype=np.int64)
    seg[breaks + 1] = 1
    seg = np.cumsum(seg)
    idx = np.arange(n, dtype=float)
    count = np.bincount(seg).astype(float)
    di = idx - (np.bincount(seg, idx) / count)[seg]
    dt = t - (np.bincount(seg, t) / count)[seg]
    den = float(di @ di)
    if den == 0.0:
        return None, None
    h = float(di @ dt) / den
    return h, dt - h * di


def fit_time_base(t: np.ndarray, tolerance: float, source: str) -> TimeBase:
    """Fit the uniform grid of strictly increasing stamps ``t`` (s, at least 2).

    Parameters
    ----------
    t : stamps, s, strictly increasing (relative to the first: precision)
    tolerance : jitter tolerance, fraction of the sample interval (0 < tolerance < 0.5)
    source : what gave the stamps, for the metadata

    Returns
    -------
    TimeBase
    """
    steps = np.diff(t)
    median = float(np.median(steps))
    # start from the mean step: gaps only lengthen it (they are found as the fit shrinks
    # it), while the median of coarse stamps can sit a whole rounding step off (1 ms
    # stamps of a 700 Hz sensor: steps of 1 and 2 ms, median 1 ms)
    h, breaks, residual = float((t[-1] - t[0]) / (len(t) - 1)), None, None
    for _ in range(_MAX_ITERATIONS):
        new = np.flatnonzero(steps > h * (1.0 + 2.0 * tolerance))
        if breaks is not None and np.array_equal(new, breaks):
            break
        fit_h, fit_r = _fit(t, new)
        if fit_h is None:              # every segment a single sample: keep the last fit
            break
        breaks, h, residual = new, fit_h, fit_r
    if residual is None:
        breaks = np.flatnonzero(steps > h * (1.0 + 2.0 * tolerance))
        residual = np.zeros(len(t))
    starts = np.concatenate([[0], breaks + 1])
    stops = np.concatenate([breaks + 1, [len(t)]])
    intercepts = t[starts] - residual[starts]
    return TimeBase(h, starts, stops, intercepts, residual, tolerance, median, source)


def gaps(tb: TimeBase, t: np.ndarray, row: Callable[[int], str], t0: float) -> list[dict]:
    """Each gap: the last row before it, its start and end (``t`` and the recording's own
    clock, s), its length and about how many samples are missing."""
    out = []
    for a in tb.starts[1:]:
        before, after = int(a) - 1, int(a)
        length = float(t[after] - t[before])
        out.append({"after_row": row(before), "t_s": float(t[before]),
                    "end_t_s": float(t[after]), "source_t_s": t0 + float(t[before]),
                    "length_s": length,
                    "missing_samples": max(int(round(length / tb.h)) - 1, 0)})
    return out


def record(tb: TimeBase, t: np.ndarray, row: Callable[[int], str], t0: float,
           segment: int | None = None) -> dict:
    """The ``time_base`` metadata of the whole recording (``segment`` None) or of one
    segment (index into ``tb.starts``; its gaps are those of the whole recording, listed
    under ``recording_gaps``)."""
    if segment is None:
        a, b, intercept = 0, len(t), float(tb.intercepts[0])
    else:
        a, b = int(tb.starts[segment]), int(tb.stops[segment])
        intercept = float(tb.intercepts[segment])
    r = tb.residual[a:b]
    absr = np.abs(r)
    k = int(np.argmax(absr)) if len(r) else 0
    inside = np.ones(b - a, dtype=bool)
    inside[tb.starts[(tb.starts > a) & (tb.starts < b)] - a - 1] = False     # no gap steps
    steps = np.diff(t[a:b])[inside[:-1]] if b - a > 1 else np.array([])
    all_gaps = gaps(tb, t, row, t0)
    limit = tb.tolerance * tb.h
    out = {
        "source": tb.source,
        "method": ("least squares of the stamps on the sample index (one interval, one "
                   "intercept per segment)" if tb.fitted else "sample rate given"),
        "sample_interval_s": tb.h, "sample_rate_hz": 1.0 / tb.h,
        "fit_intercept_s": intercept,
        "median_step_s": tb.median_step,
        "step_min_s": float(steps.min()) if len(steps) else tb.h,
        "step_max_s": float(steps.max()) if len(steps) else tb.h,
        "residual_rms_s": float(np.sqrt(np.mean(r * r))) if len(r) else 0.0,
        "residual_max_s": float(absr[k]) if len(r) else 0.0,
        "residual_max_row": row(a + k),
        "jitter_tolerance": tb.tolerance, "jitter_tolerance_s": limit,
        "within_tolerance": bool(absr.max() <= limit) if len(r) else True,
        "gap_threshold_s": tb.gap_threshold,
    }
    if segment is None:
        out.update(gaps=all_gaps, segments=len(tb.starts))
    else:
        out.update(gaps=[], recording_gaps=all_gaps, segments=1)
    return out


def _ms(v: float) -> str:
    return f"{v * 1e3:.4g} ms" if abs(v) < 1.0 else f"{v:.6g} s"


#: samples each side of a long step whose median residual tells a gap from jitter
_SIDE = 32


def jitter_not_gaps(tb: TimeBase, t: np.ndarray) -> tuple[float, float, float] | None:
    """When every "gap" of ``tb`` is jitter — no sample missing: the stamps after each long
    step come back onto the one uniform grid fitted to all stamps (the median residual of
    the :data:`_SIDE` samples after the step is within half an interval of that of the
    samples before it; a lost sample would shift it by a whole interval; steps within
    ``_SIDE / 4`` samples of an end are not judged) — that grid's (h, largest |residual|, residual rms), s; else None.
    """
    if len(tb.starts) < 2 or len(t) < 3:
        return None
    h, r = _fit(t, np.array([], dtype=np.int64))
    if h is None or h <= 0:
        return None
    judged = 0
    for a in tb.starts[1:]:
        before = r[max(int(a) - _SIDE, 0):int(a)]
        after = r[int(a):int(a) + _SIDE]
        if min(len(before), len(after)) < _SIDE // 4:
            continue                   # too near an end to tell
        judged += 1
        if abs(float(np.median(after)) - float(np.median(before))) >= 0.5 * h:
            return None
    if not judged:
        return None
    return h, float(np.max(np.abs(r))), float(np.sqrt(np.mean(r * r)))


def _refuse_jitter_taken_for_gaps(tb: TimeBase, t: np.ndarray, found: list, mapping: str):
    """Long steps that lose no sample are jitter: say so, with the jitter measured and the
    tolerance that would accept it (or why none can)."""
    jitter = jitter_not_gaps(tb, t)
    if jitter is None:
        return
    h, worst, rms = jitter
    frac = worst / h
    longest = max(g["length_s"] for g in found)
    head = (f"{tb.source} jitters, it does not gap: {len(found)} step(s) over the "
            f"{_ms(tb.gap_threshold)} gap threshold (the longest {_ms(longest)}, the first "
            f"after {found[0]['after_row']}) lose no sample: the stamps after each come back "
            f"onto one uniform grid of {_ms(h)} ({1.0 / h:.6g} Hz); they are up to "
            f"{_ms(worst)} off it ({frac:.3g} x the interval; rms {_ms(rms)}), beyond "
            f"time_base.jitter_tolerance {tb.tolerance:g}")
    if frac < 0.5:
        need = math.ceil(frac * 100.0 + 1e-9) / 100.0
        need = min(max(need, tb.tolerance), 0.49)
        if need * h >= worst:
            raise ArtefactError(f"{head}; accept it with mapping {mapping} "
                                f"time_base.jitter_tolerance: {need:g} (below 0.5)")
    raise ArtefactError(f"{head}: more than half an interval, so no tolerance (it must stay "
                        f"below 0.5) places the samples on a uniform grid; if the stamps "
                        f"are arrival times, give the rate instead (mapping {mapping} "
                        "sample_rate_hz, without columns.time)")


def enforce(tb: TimeBase, t: np.ndarray, row: Callable[[int], str], t0: float, split: bool,
            mapping: str, fill: int = 0) -> None:
    """Refuse gaps (unless ``split``) and jitter beyond the tolerance, in one line.

    Raises
    ------
    ArtefactError
        Naming the first gap (its time, length, missing samples) and how many there are;
        or the first stamp beyond the tolerance (row, time, residual, tolerance, rms); not
        the file (the caller adds it).
    """
    found = gaps(tb, t, row, t0)
    if found:                        # jitter taken for gaps is neither refused nor split as such
        _refuse_jitter_taken_for_gaps(tb, t, found, mapping)
    if found and not split:
        g = found[0]
        clock = f" ({g['source_t_s']:.9g} s on the recording's clock)" if t0 != 0.0 else ""
        raise ArtefactError(
            f"{len(found)} gap(s) in {tb.source}, the first after {g['after_row']} "
            f"at t = {g['t_s']:.6g} s{clock}: {_ms(g['length_s'])} without a sample "
            f"(about {g['missing_samples']} missing at {1.0 / tb.h:.6g} Hz; a gap is a step "
            f"over {_ms(tb.gap_threshold)}); "
            + (f"gaps of up to {fill} whole samples were filled (<<fill_gaps>>), this one is "
               "longer or not a whole number of intervals; " if fill else
               "fill gaps of up to K samples by interpolation with <<fill_gaps>> K, or "
               if max(x["missing_samples"] for x in found) <= FILL_SUGGESTED else "")
            + f"split the recording into segments with <<split_gaps>> (mapping {mapping} "
              "time_base.gaps: split)")
    limit = tb.tolerance * tb.h
    beyond = np.abs(tb.residual) > limit
    if beyond.any():
        i = int(np.argmax(beyond))
        rms = float(np.sqrt(np.mean(tb.residual ** 2)))
        raise ArtefactError(
            f"{tb.source} jitters beyond the tolerance: the stamp at {row(i)} "
            f"(t = {t[i]:.6g} s) is {_ms(float(tb.residual[i]))} off the fitted uniform grid, "
            f"more than {tb.tolerance:g} x the {_ms(tb.h)} sample interval = {_ms(limit)} "
            f"({int(beyond.sum())} stamp(s) beyond it; residual rms {_ms(rms)}); a larger "
            f"tolerance, below 0.5, is mapping {mapping} time_base.jitter_tolerance")


def order(t: np.ndarray, sort: bool, row: Callable[[int], str], column: str, mapping: str,
          text: list[str] | None = None) -> tuple[np.ndarray | None, dict]:
    """Rows in time order: None if they already are, else the stable sorting permutation
    (when ``sort``); and what was done, for the metadata.

    Raises
    ------
    ArtefactError
        A row earlier than the one before it (not ``sort``; naming the first), or two rows
        with the same stamp (always: sorting cannot order them); not the file (the caller
        adds it).
    """
    def shown(i: int):
        return text[i] if text is not None else t[i].item()

    steps = np.diff(t)
    back = np.flatnonzero(steps < 0)
    perm = None
    if back.size:
        i = int(back[0]) + 1
        if not sort:
            raise ArtefactError(f"rows out of time order: column {column!r} goes "
                                f"back at {row(i)} ({shown(i)!r} after {shown(i - 1)!r}; "
                                f"{back.size} such step(s)); sort them with <<sort>> (mapping "
                                f"{mapping} sort: true)")
        perm = np.argsort(t, kind="stable")
    ts = t if perm is None else t[perm]
    same = np.flatnonzero(np.diff(ts) == 0)
    if same.size:
        j = int(same[0])
        a, b = (j, j + 1) if perm is None else (int(perm[j]), int(perm[j + 1]))
        raise ArtefactError(f"column {column!r} repeats the stamp {shown(a)!r} at "
                            f"{row(a)} and {row(b)} ({same.size} repeated stamp(s)): two "
                            "samples cannot share one instant")
    info = {"sorted": perm is not None, "steps_back": int(back.size)}
    if perm is not None:
        info["rows_moved"] = int(np.count_nonzero(perm != np.arange(len(perm))))
    return perm, info

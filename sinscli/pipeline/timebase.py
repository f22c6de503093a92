"""The time base a record may have for integration: uniform within a tolerance.

A simulated record is uniform to rounding; a real one has jittered, rounded stamps around a
fitted sample interval. ``sinscli import`` writes what it measured under the metadata key
``time_base`` (the fitted ``sample_interval_s`` is the record's ``sample_interval_s``); the
tolerance it accepted the record with is read from the first of these keys present:

- ``jitter_tolerance_s`` or ``tolerance_s``: seconds;
- ``jitter_tolerance_fraction`` or ``tolerance_fraction``: a fraction of the interval.

A record without one must be uniform to ``1e-6 h + 1e-9 s`` (what a simulation gives).
Steps farther from the interval are refused naming the row, the step and the tolerance: a
gap is the import's to report (or split), not something integration can bridge.

Increments cover the actual intervals, so integrating them over a jittered base is exact up
to the method's rate-polynomial fit (which assumes equal steps: an error of second order in
the jitter). A rate method scales rate samples by the nominal interval, so jitter enters to
first order, ``|w| |h_k − h|`` per sample: the figures are written to the attitude's metadata
(:func:`check_time_base`) and the rates can be converted to increments over the actual
intervals instead (:mod:`sinscli.pipeline.conversion`).
"""

from __future__ import annotations

import numpy as np

from sinscli.errors import SinsError

#: metadata keys read for the tolerance, in order: (key, multiply by h?)
TOLERANCE_KEYS = (("jitter_tolerance_s", False), ("tolerance_s", False),
                  ("jitter_tolerance_fraction", True), ("tolerance_fraction", True))


def tolerance(meta: dict, h: float) -> tuple[float, str]:
    """(tolerance in s, where it came from) for the steps of a record with interval h."""
    tb = meta.get("time_base")
    if isinstance(tb, dict):
        for key, relative in TOLERANCE_KEYS:
            value = tb.get(key)
            if isinstance(value, (int, float)) and not isinstance(value, bool) \
                    and np.isfinite(value) and value >= 0:
                return (float(value) * h if relative else float(value)), f"metadata time_base.{key}"
    return 1e-6 * h + 1e-9, "uniform (no time_base tolerance in the metadata)"


def check_time_base(t: np.ndarray, h: float, meta: dict) -> dict:
    """Check the steps of ``t`` (s) against the interval ``h`` (s) and the tolerance.

    Returns
    -------
    dict : ``sample_interval_s``, ``tolerance_s``, ``tolerance_source``,
        ``max_abs_step_error_s`` and ``rms_step_error_s`` (of ``t_{k+1} − t_k − h``), and
        the import's own ``time_base`` statistics when it wrote them.

    Raises
    ------
    SinsError
        A step off the interval by more than the tolerance (row, step, tolerance named).
    """
    tol, source = tolerance(meta, h)
    dt = np.diff(np.asarray(t, dtype=float))
    err = dt - h
    out = {"sample_interval_s": float(h), "tolerance_s": tol, "tolerance_source": source,
           "max_abs_step_error_s": float(np.max(np.abs(err))) if len(err) else 0.0,
           "rms_step_error_s": float(np.sqrt(np.mean(err ** 2))) if len(err) else 0.0}
    if len(err) and out["max_abs_step_error_s"] > tol:
        row = int(np.argmax(np.abs(err))) + 1
        raise SinsError(f"column 't' is not uniformly sampled at sample_interval_s = {h:.9g} s "
                        f"(row {row}: step {dt[row - 1]:.9g} s, off by {err[row - 1]:.3g} s; "
                        f"tolerance {tol:.3g} s, {source}); a gap or jitter beyond the "
                        "tolerance is the import's to report or split")
    if isinstance(meta.get("time_base"), dict):
        out["import"] = meta["time_base"]
    return out

"""The time base a record may have for integration: uniform within a tolerance.

A simulated record is uniform to rounding; a real one has jittered, rounded stamps around a
fitted grid. ``sinscli import`` (:mod:`sinscli.recordings.time_base`) fits
``t_k ≈ a + k h`` by least squares and writes under the metadata key ``time_base`` the
intercept ``fit_intercept_s``, the tolerance it accepted the stamps with,
``jitter_tolerance_s`` (largest ``|t_k − a − k h|``; a quarter interval by default), and
the residual and step statistics; ``h`` is the record's ``sample_interval_s``.

- With that metadata every stamp must lie within the tolerance of the fitted grid (the
  import's own criterion, rechecked here: a table edited since is caught).
- Without it (a simulated record) every step must equal ``h`` to ``1e-6 h + 1e-9 s``.

Beyond that the record is refused naming the row, the stamp's offset and the tolerance: a
gap is the import's to report (or split), not something integration can bridge.

Increments cover the actual intervals, so integrating them over a jittered base is exact up
to the method's rate-polynomial fit (which assumes equal steps: an error of second order in
the jitter). A rate method scales rate samples by the nominal interval, so jitter enters to
first order, ``|w| |h_k − h|`` per sample: the figures are written to the attitude's metadata
(:func:`check_time_base`), and the rates can instead be turned into increments over the
actual intervals (:mod:`sinscli.pipeline.conversion`).
"""

from __future__ import annotations

import numpy as np

from sinscli.errors import SinsError

#: strict step tolerance of a record without an import time base: (relative, absolute s)
UNIFORM = (1e-6, 1e-9)


def check_time_base(t: np.ndarray, h: float, meta: dict, first_row: int = 0) -> dict:
    """Check the stamps ``t`` (s) of a record with interval ``h`` (s) — or of the rows from
    ``first_row`` on that will be integrated.

    Returns
    -------
    dict : ``sample_interval_s``, ``criterion``, ``tolerance_s``, the largest offset
        found (``max_offset_s``: from the fitted grid, or of a step from ``h``), the
        step statistics ``max_abs_step_error_s`` and ``rms_step_error_s``, and the
        import's ``time_base`` when it wrote one.

    Raises
    ------
    SinsError
        A stamp off the fitted grid, or (no import time base) a step off ``h``, by more
        than the tolerance: row, offset and tolerance named.
    """
    t = np.asarray(t, dtype=float)
    dt = np.diff(t)
    err = dt - h
    tb = meta.get("time_base")
    out = {"sample_interval_s": float(h),
           "max_abs_step_error_s": float(np.max(np.abs(err))) if len(err) else 0.0,
           "rms_step_error_s": float(np.sqrt(np.mean(err ** 2))) if len(err) else 0.0}
    grid = isinstance(tb, dict) and all(_number(tb.get(k)) for k in ("fit_intercept_s",
                                                                   "jitter_tolerance_s"))
    if grid:
        tol = float(tb["jitter_tolerance_s"])
        r = t - (float(tb["fit_intercept_s"]) + h * (first_row + np.arange(len(t))))
        k = int(np.argmax(np.abs(r)))
        row = first_row + k
        out.update(criterion="stamps within time_base.jitter_tolerance_s of the import's "
                             "fitted grid fit_intercept_s + k h", tolerance_s=tol,
                   max_offset_s=float(abs(r[k])))
        if abs(r[k]) > tol:
            raise SinsError(f"column 't' is off the import's fitted time grid at row {row} "
                            f"(t = {t[k]:.9g} s, {r[k]:.3g} s from fit_intercept_s + k h "
                            f"with sample_interval_s = {h:.9g} s; tolerance "
                            f"time_base.jitter_tolerance_s {tol:.3g} s): re-import the record")
    else:
        tol = UNIFORM[0] * h + UNIFORM[1]
        out.update(criterion="uniform steps (no import time base in the metadata)",
                   tolerance_s=tol, max_offset_s=out["max_abs_step_error_s"])
        if len(err) and out["max_abs_step_error_s"] > tol:
            row = first_row + int(np.argmax(np.abs(err))) + 1
            raise SinsError(f"column 't' is not uniformly sampled at sample_interval_s = "
                            f"{h:.9g} s (row {row}: step {dt[row - first_row - 1]:.9g} s, off "
                            f"by {err[row - first_row - 1]:.3g} s; tolerance {tol:.3g} s, and no import "
                            "time base in the metadata): import the recording with `sinscli "
                            "import`, which fits its time base")
    if isinstance(tb, dict):
        out["import"] = tb
    return out


def _number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and bool(np.isfinite(v))

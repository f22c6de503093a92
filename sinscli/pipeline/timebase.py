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
    check = TimeBaseCheck(h, meta, first_row)
    check.add(t)
    return check.result()


class TimeBaseCheck:
    """:func:`check_time_base` over stamps given in consecutive pieces (``add``), for a
    record read in batches; ``result()`` is the figures of all the stamps added."""

    def __init__(self, h: float, meta: dict, first_row: int = 0):
        self.h = float(h)
        self.tb = meta.get("time_base")
        self.grid = isinstance(self.tb, dict) and all(
            _number(self.tb.get(k)) for k in ("fit_intercept_s", "jitter_tolerance_s"))
        self.tol = (float(self.tb["jitter_tolerance_s"]) if self.grid
                    else UNIFORM[0] * self.h + UNIFORM[1])
        self.row = first_row             # row of the next stamp
        self.last = None                 # the previous piece's last stamp
        self.steps = 0
        self.sum_sq = 0.0
        self.max_step = 0.0
        self.max_offset = 0.0

    def add(self, t: np.ndarray) -> None:
        from sinscli.stream.prepare import step_figures

        t = np.asarray(t, dtype=float)
        if not len(t):
            return
        h = self.h
        first = self.row
        before = np.nan if self.last is None else self.last
        intercept = float(self.tb["fit_intercept_s"]) if self.grid else 0.0
        sum_sq, max_step, k_step, max_off, k_off = step_figures(t, before, h, intercept,
                                                                first, self.grid)
        steps = len(t) - (1 if self.last is None else 0)
        if steps > 0:
            self.steps += steps
            self.sum_sq += sum_sq
            self.max_step = max(self.max_step, max_step)
        if self.grid:
            self.max_offset = max(self.max_offset, max_off)
            if max_off > self.tol:
                r = t[k_off] - (intercept + h * (first + k_off))
                raise SinsError(f"column 't' is off the import's fitted time grid at row "
                                f"{first + k_off} (t = {t[k_off]:.9g} s, {r:.3g} s from "
                                f"fit_intercept_s + k h with sample_interval_s = {h:.9g} s; "
                                f"tolerance time_base.jitter_tolerance_s {self.tol:.3g} s): "
                                "re-import the record")
        elif steps > 0 and max_step > self.tol:
            step = t[k_step] - (t[k_step - 1] if k_step > 0 else before)
            raise SinsError(f"column 't' is not uniformly sampled at sample_interval_s = "
                            f"{h:.9g} s (row {first + k_step}: step {step:.9g} s, off by "
                            f"{step - h:.3g} s; tolerance {self.tol:.3g} s, and no import time "
                            "base in the metadata): import the recording with `sinscli "
                            "import`, which fits its time base")
        self.row += len(t)
        self.last = float(t[-1])

    def result(self) -> dict:
        out = {"sample_interval_s": self.h, "max_abs_step_error_s": self.max_step,
               "rms_step_error_s": float(np.sqrt(self.sum_sq / self.steps)) if self.steps else 0.0}
        if self.grid:
            out.update(criterion="stamps within time_base.jitter_tolerance_s of the import's "
                                 "fitted grid fit_intercept_s + k h", tolerance_s=self.tol,
                       max_offset_s=self.max_offset)
        else:
            out.update(criterion="uniform steps (no import time base in the metadata)",
                       tolerance_s=self.tol, max_offset_s=self.max_step)
        if isinstance(self.tb, dict):
            out["import"] = self.tb
        return out


def _number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and bool(np.isfinite(v))

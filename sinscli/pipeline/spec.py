"""What an integration is asked to do (:class:`PipelineSpec`), checked as a whole before
any input is read: every rule between options lives in :meth:`PipelineSpec.validate`.

The field names are the keywords of :func:`sinscli.integrate` and, with ``_`` → ``-``, the
flags of ``sinscli integrate``; an error names the field (``SinsError.option``).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sinscli.errors import SinsError, UsageError


@dataclass(frozen=True)
class PipelineSpec:
    """An integration: the method, where its initial attitude and gyro bias come from, the
    frame, the mounting, the span, the coning compensation and the output.

    Angles in degrees where the name says so, times in s, spans as (t0, t1) s.

    Attributes
    ----------
    method : name or alias of a registered method (``sinscli methods``).
    initial : "truth", "level" or "reference"; or one of ``initial_euler_deg`` (yaw, pitch,
        roll of the body), ``initial_quaternion`` (4, scalar first), ``initial_dcm`` (9,
        row by row), ``alignment`` (an ``align`` YAML: the IMU's attitude),
        ``continue_from`` (the attitude Parquet of the previous segment of a split import:
        its last attitude, carried across the gap); at most one.
    alignment_bias : remove the alignment's gyro bias. bias_window : (t0, t1) s, remove
        the mean rate of this static window.
    calibration : a ``calibrate`` YAML applied to the outputs.
    mounting_euler_deg : the body's attitude relative to the IMU; estimate_mounting :
        (t0, t1) s, estimated against the reference attitude instead.
    earth_rate : integrate relative to the geographic frame, at ``latitude_deg`` (or the
        alignment's).
    rate_to_increment : "cubic" or "trapezoid", rates to increments for an increment method.
    section, window : integrate this section, or the samples stamped in (t0, t1) s.
    coning_compensation : "law" or a ``sweep-coning`` fits YAML (model 13);
        coning_window_s : its sliding window (s).
    columns : attitude columns to write (None: time, quaternion, angles and the errors the
        record allows); dcm : add the raw DCM to the default columns.
    every : keep every K-th update. batch_rows : rows read per batch.
    """

    method: str = "SAKS3h4"
    initial: str | None = None
    initial_euler_deg: tuple | None = None
    initial_quaternion: tuple | None = None
    initial_dcm: tuple | None = None
    alignment: Path | str | None = None
    continue_from: Path | str | None = None
    alignment_bias: bool = False
    calibration: Path | str | None = None
    bias_window: tuple | None = None
    mounting_euler_deg: tuple | None = None
    estimate_mounting: tuple | None = None
    earth_rate: bool = False
    latitude_deg: float | None = None
    rate_to_increment: str | None = None
    section: str | None = None
    window: tuple | None = None
    dcm: bool = False
    coning_compensation: str | None = None
    coning_window_s: float | None = 1.0
    columns: tuple | None = None
    every: int = 1
    batch_rows: int | None = None

    def validate(self) -> "PipelineSpec":
        """Check every rule between the options; returns the spec.

        Raises :class:`~sinscli.errors.UsageError` (options that do not go together, or a
        value outside its domain) or :class:`~sinscli.errors.SinsError` (an unknown
        method), each naming the field at fault. Reads no file but the existence of a
        coning model.
        """
        from sinscli.integrators import get_method

        try:
            get_method(self.method)
        except SinsError as exc:
            raise SinsError(exc.message, option="method", value=self.method) from None
        given = [n for n in ("initial", "initial_euler_deg", "initial_quaternion",
                             "initial_dcm", "alignment", "continue_from")
                 if getattr(self, n) is not None]
        if len(given) > 1:
            _conflict(given[0], given[1])
        if self.initial not in (None, "truth", "level", "reference"):
            raise UsageError("choose truth, level or reference", option="initial",
                             value=self.initial)
        for name, n in (("initial_euler_deg", 3), ("initial_quaternion", 4), ("initial_dcm", 9),
                        ("mounting_euler_deg", 3)):
            v = getattr(self, name)
            if v is not None and np.shape(v) != (n,):
                raise UsageError(f"give {n} numbers", option=name)
        if self.initial_euler_deg is not None and not np.all(np.isfinite(self.initial_euler_deg)):
            raise UsageError("angles must be finite", option="initial_euler_deg")
        if self.mounting_euler_deg is not None and not np.all(np.isfinite(self.mounting_euler_deg)):
            raise UsageError("angles must be finite", option="mounting_euler_deg",
                             value=tuple(float(v) for v in self.mounting_euler_deg))
        for name in ("initial_quaternion", "initial_dcm"):
            v = getattr(self, name)
            if v is not None and not np.all(np.isfinite(v)):
                raise UsageError("elements must be finite", option=name,
                                 value=tuple(float(x) for x in v))
        for name in ("bias_window", "estimate_mounting", "window"):
            _check_span(name, getattr(self, name))
        if self.alignment_bias and self.alignment is None:
            raise UsageError(f"needs {_flag('alignment')}", option="alignment_bias")
        if self.alignment_bias and self.bias_window is not None:
            _conflict("alignment_bias", "bias_window")
        if self.mounting_euler_deg is not None and self.estimate_mounting is not None:
            _conflict("mounting_euler_deg", "estimate_mounting")
        if self.section is not None and self.window is not None:
            _conflict("section", "window")
        if self.earth_rate and self.latitude_deg is None and self.alignment is None:
            raise UsageError(f"{_flag('earth_rate')} needs {_flag('latitude_deg')}",
                             option="latitude_deg")
        if self.latitude_deg is not None:
            if not self.earth_rate:
                raise UsageError(f"used only with {_flag('earth_rate')}", option="latitude_deg")
            if not (np.isfinite(self.latitude_deg) and -90 <= self.latitude_deg <= 90):
                raise UsageError("must be a latitude in degrees, -90 to 90",
                                 option="latitude_deg", value=self.latitude_deg)
        if self.initial == "reference" and self.earth_rate and self.bias_window is not None:
            raise UsageError(f"with {_flag('earth_rate')} it needs the attitude on the window "
                             f"before integrating: not with {_flag('initial')} reference",
                             option="bias_window")
        if self.rate_to_increment not in (None, "cubic", "trapezoid"):
            raise UsageError("choose cubic or trapezoid", option="rate_to_increment",
                             value=self.rate_to_increment)
        cw = self.coning_window_s
        if cw is not None and not (np.isfinite(cw) and cw > 0):
            raise UsageError("must be a positive number of seconds", option="coning_window_s")
        comp = self.coning_compensation
        if comp is not None:
            if comp != "law" and Path(comp).is_dir():
                raise UsageError(f"{comp}: is a folder, expected a coning-fits YAML",
                                 option="coning_compensation")
            if comp != "law" and not Path(comp).is_file():
                raise UsageError(f"{comp}: no such file", option="coning_compensation")
            if self.initial == "reference" or self.estimate_mounting is not None:
                other = "initial" if self.initial == "reference" else "estimate_mounting"
                raise UsageError(f"not with {_flag(other)}"
                                 + (" reference" if other == "initial" else "")
                                 + " (the attitude is refitted to the reference after the "
                                 "integration)", option="coning_compensation")
        if not (isinstance(self.every, (int, np.integer)) and self.every >= 1):
            raise UsageError("must be a whole number ≥ 1", option="every", value=self.every)
        if self.batch_rows is not None and not self.batch_rows >= 1024:
            raise UsageError("must be at least 1024 rows", option="batch_rows",
                             value=self.batch_rows)
        return self

    def history_passes(self) -> tuple[str, ...]:
        """The whole-history stages this spec needs, each an extra streamed pass before the
        one that writes: ``bias`` (a window's bias less the Earth's rate, twice),
        ``reference`` (the reference's first fix), ``mounting`` (the mounting fit),
        ``coning`` (the gyros' coning estimates and the cone axis)."""
        out = []
        if self.bias_window is not None and self.earth_rate:
            out.append("bias")
        if self.estimate_mounting is not None:
            out.append("mounting")
        elif self.initial == "reference":
            out.append("reference")
        if self.coning_compensation is not None:
            out.append("coning")
        return tuple(out)


def _flag(name: str) -> str:
    """An option named inside a message: the caller spells it (:meth:`SinsError.render`)."""
    return f"<<{name}>>"


def _conflict(a: str, b: str):
    raise UsageError(f"give {_flag(a)} or {_flag(b)}, not both", option=b)


def _check_span(name: str, span) -> None:
    if span is None:
        return
    # T1 = +inf is an open end (``T0:``): up to the record's last stamp
    if (np.shape(span) != (2,) or not np.isfinite(span[0]) or np.isnan(span[1])
            or not span[0] < span[1]):
        raise UsageError("give T0:T1 (or T0: to the end) with T0 < T1 (s)", option=name,
                         value=span)

"""The attitude pipeline behind ``sinscli integrate`` and :func:`sinscli.integrate`: a
record's gyro outputs to an attitude history, in the thesis's order (calibrate → initial
attitude → integrate → Euler–Krylov angles). One pipeline, two drivers:
:func:`integrate_file` (a Parquet record to a Parquet attitude, streamed) and
:func:`run_pipeline` (a table in memory to a DataFrame: a source with one batch).

For the span integrated (the whole record, a ``section`` or a time window):

1. the time base is checked (:mod:`sinscli.pipeline.timebase`);
2. a calibration is applied to the outputs (:mod:`sinscli.pipeline.calibration`);
3. a gyro bias is removed — the alignment's, or a static window's
   (:mod:`sinscli.pipeline.bias`);
4. rate samples feeding an increment method are turned into increments over the actual
   intervals when asked (:mod:`sinscli.pipeline.conversion`);
5. the method integrates the IMU's attitude from the initial one
   (:mod:`sinscli.pipeline.initial`), relative to inertial space or, with the Earth's rate
   removed, to the geographic frame (the frame's turn is an exact left factor,
   :func:`sinscli.integrators.integrate.frame_step`);
6. a mounting rotation ``M`` (given, or estimated by least squares against a reference
   attitude, :mod:`sinscli.pipeline.mounting`) gives the body's attitude ``C M``;
7. against the truth of a simulated record and the reference attitude of a real one
   (``ref_q`` columns), the Euler–Krylov and rotation-angle errors are written per update.

Everything streams: the whole-history stages (a window's bias in the geographic frame, the
reference start, the mounting fit, the coning compensation) are passes of their own before
the one that writes (:mod:`sinscli.pipeline.history`). Each update is stamped with the
record's own time stamp of its end.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from sinscli.errors import SinsError
from sinscli.pipeline.passes import Plan, run_pass
from sinscli.pipeline.spec import PipelineSpec

__all__ = ["PipelineSpec", "execute", "integrate_file", "run_pipeline"]


@dataclass
class Resolved:
    """What a run has resolved before its passes (:func:`resolve`): the plan every pass
    shares, the IMU's initial attitude ``c0`` and the start of the integration ``c_init``
    (the identity for a reference start), the mounting, the frame's rate, the bias, the
    columns, and the metadata and summary lines gathered so far."""

    spec: PipelineSpec
    plan: Plan
    label: dict                 # the span: section, window or whole
    t_start: float              # s, the instant of the initial attitude
    c0: np.ndarray
    source_label: str
    mount: np.ndarray
    frame_rate: np.ndarray | None
    bias: np.ndarray
    bias_info: dict | None
    want: tuple
    meta: dict = field(default_factory=dict)
    lines: list = field(default_factory=list)

    @property
    def reference(self) -> bool:
        return self.spec.initial == "reference"

    @property
    def c_init(self) -> np.ndarray:
        return np.eye(3) if self.reference else self.c0


def resolve(source, spec: PipelineSpec) -> Resolved:
    """Everything decided before the first pass, each from the few rows it needs: the spec
    checked, the span, the calibration (refused for other units or another layout), the
    data kind and its conversion, the initial attitude, the frame, the bias, the columns."""
    from sinscli.attitude import dcm_from_euler
    from sinscli.integrators import get_method
    from sinscli.integrators.attitude_table import initial_from_meta
    from sinscli.io.schemas import REF_Q, T, TRUTH_Q
    from sinscli.pipeline import calibration as cal
    from sinscli.pipeline.output import default_columns
    from sinscli.pipeline.rows import read_rows, span_rows, window_reader
    from sinscli.pipeline.steps import converts, frame_of, gyro_bias, initial_attitude
    from sinscli.stream.source import BATCH_ROWS

    spec.validate()
    path = source.path
    m = get_method(spec.method)
    meta = source.meta
    conv = meta.get("frame") or "enu-rfu"
    h = float(meta["sample_interval_s"])
    kind = meta["gyro_kind"]
    batch_rows = spec.batch_rows or BATCH_ROWS
    a, b, label = span_rows(source, spec, batch_rows)
    if b - a < 2:
        raise SinsError(f"the record has {b - a} sample(s): nothing to integrate", file=path)
    out_meta: dict = {}
    lines: list[str] = []
    doc = None
    if spec.calibration is not None:
        doc, cal_name = cal.resolve_calibration(spec.calibration)
        info = cal.check_compatible(doc, cal_name, meta, str(path))
        if isinstance(doc.get("gyro"), dict):
            kind = "rate" if kind == "raw" else kind
        out_meta["calibration"] = info
        lines.append(cal.applied_line(cal_name, info))
        rate_warning = cal.session_rate_warning(doc, cal_name, h)
        if rate_warning:
            info["warning"] = rate_warning
            lines.append(rate_warning)
    cal.refuse_raw(kind)
    increments = kind == "increment"
    converts(spec, m, kind)
    truth, ref = source.has(*TRUTH_Q), source.has(*REF_Q)
    if (spec.initial == "reference" or spec.estimate_mounting is not None) and not ref:
        reference = spec.initial == "reference"
        raise SinsError(f"the record has no reference attitude (columns {', '.join(REF_Q)})",
                        option="initial" if reference else "estimate_mounting",
                        value="reference" if reference else spec.estimate_mounting, file=path)
    head = read_rows(source, [T, *(TRUTH_Q if truth else ())], max(a - 1, 0), a + 1)
    t_start = (head[T][0] if a > 0 else head[T][0] - h) if increments else head[T][-1]
    mount = np.eye(3)
    if spec.mounting_euler_deg is not None:
        mount = dcm_from_euler(np.radians(np.asarray(spec.mounting_euler_deg, float)), conv)

    def truth_start():
        from sinscli.attitude import dcm_from_quat

        r = a - 1 if increments else a
        if truth and r >= 0:
            return dcm_from_quat(np.stack([head[c] for c in TRUTH_Q], axis=1)[r - max(a - 1, 0)])
        if a > 0:
            raise SinsError("the record has no truth columns for a start after its first "
                            "row; give <<initial_euler_deg>> instead of <<initial>> truth",
                            file=path)
        return initial_from_meta(meta)

    c0, source_label, alignment = initial_attitude(spec, conv, mount, t_start, h, truth_start, a,
                                                   meta)
    if alignment is not None:
        from sinscli.pipeline.initial import check_alignment_calibration

        check_alignment_calibration(alignment, out_meta.get("calibration")
                                    or (meta.get("calibration") if meta.get("calibrated")
                                        else None), path)
    lat, frame_rate = frame_of(spec, alignment, conv)
    if spec.latitude_deg is not None:
        from sinscli.alignment.provenance import check_latitude

        check_latitude(np.radians(spec.latitude_deg), meta, str(path))
    out_meta["latitude_deg"] = lat
    plan = Plan(source, m, h, kind, a, b, conv, doc, truth, ref, spec.rate_to_increment,
                batch_rows)
    plan.window_data = window_reader(source, doc, h)
    if alignment is not None:
        from sinscli.pipeline.steps import alignment_name, alignment_provenance

        check = alignment_provenance(alignment, alignment_name(spec), plan.window_data, h)
        out_meta["alignment_check"] = check
        if "warning" in check:
            lines.append(check["warning"])
    bias, bias_info = gyro_bias(spec, alignment, plan.window_data, h)
    if bias_info is not None:
        bias_info.pop("needs_attitude")
    want = tuple(spec.columns) if spec.columns is not None else default_columns(truth, ref,
                                                                                spec.dcm)
    for c in want:
        if (c.startswith("err_") and not truth) or (c.startswith("ref_err_") and not ref):
            what = ("truth", TRUTH_Q) if c.startswith("err_") else ("reference attitude", REF_Q)
            raise SinsError(f"the record has no {what[0]} columns ({', '.join(what[1])})",
                            option="columns", value=c, file=path)
    return Resolved(spec, plan, label, float(t_start), c0, source_label, mount, frame_rate,
                    bias, bias_info, want, out_meta, lines)


def execute(source, spec: PipelineSpec, make_sink, tick=None):
    """Integrate the IMU table ``source`` (a :class:`~sinscli.stream.source.TableStream` or
    :class:`~sinscli.stream.source.MemorySource`) as ``spec`` says: :func:`resolve`, the
    whole-history passes the spec needs, then the pass that writes.

    Parameters
    ----------
    make_sink : callable(columns) -> sink with ``write``, ``close(meta)``, ``abandon``.
    tick : called with (rows read, rows to read) after each batch of the pass that writes.

    Returns
    -------
    meta : dict, the attitude's metadata (method, frame, update interval, span, time base,
        calibration, bias, mounting, conversion, reference errors, initial attitude,
        columns, every). lines : list of str, the summary lines (the initial attitude
        first). sink : the sink, for the driver to close with ``meta``. rows : int, rows
        written.
    """
    from sinscli.pipeline import history
    from sinscli.pipeline.output import Output
    from sinscli.pipeline.timebase import TimeBaseCheck

    r = resolve(source, spec)
    plan = r.plan
    _check_every(plan, spec.every, source)
    stages = spec.history_passes()
    if "bias" in stages:
        r.bias = history.window_bias(plan, spec, plan.window_data, r.c_init, r.frame_rate)
        r.bias_info.update(bias_rad_s=r.bias.tolist(), passes=3)
    est = c0_fit = transform = coning_info = None
    if "mounting" in stages:
        r.mount, c0_fit, est = history.fit_mounting(plan, spec, r.bias, r.c_init, r.frame_rate,
                                                    r.reference, plan.conv, source.path)
    if r.reference:
        r.c0, anchor, transform = history.reference_start(plan, r.bias, r.mount, r.frame_rate,
                                                          source.path, c0_fit)
        w = spec.estimate_mounting
        r.source_label = (f"reference (ref_q at its first fix, t = {anchor:g} s, through the "
                          "gyros)" if anchor is not None else
                          f"reference (fitted with the mounting over {w[0]:g}–{w[1]:g} s, "
                          "through the gyros)")
    if "coning" in stages:
        transform, coning_info = history.coning(plan, spec, r.bias, r.c_init, r.frame_rate)
    sink = make_sink(("t", *[c for c in r.want if c != "t"]))
    given = spec.mounting_euler_deg is not None
    output = Output(plan, sink, r.want, spec.every,
                    mount=r.mount if (given or est is not None) else None, transform=transform,
                    use_quat=not given and est is None)
    timebase = TimeBaseCheck(plan.h, source.meta, first_row=plan.a)
    convert = plan.conversion()
    rows = plan.b - max(plan.a - 1, 0)
    run_pass(plan, r.bias, r.c_init, None if r.reference else r.frame_rate, output,
             None if tick is None else (lambda done: tick(done, rows)), timebase, convert)
    r.meta["time_base"] = timebase.result()
    if convert is not None:
        r.meta["rate_to_increment"] = convert.estimate()
    if coning_info is not None:
        from sinscli.drift.compensation import summary_line

        r.meta["coning_compensation"] = coning_info()
        r.lines.append(summary_line(r.meta["coning_compensation"]))
    if est is not None:
        r.lines.append(est["summary"])
    if plan.ref:
        r.meta["reference"] = output.ref_stats.info()
        r.lines.append(r.meta["reference"]["summary"])
    _finish(r, est, output, sink)
    return r.meta, r.lines, sink, output.written


def _check_every(plan, every: int, source) -> None:
    """``every`` past the last update would write the initial attitude alone: refused,
    with the updates the span gives."""
    updates = max((plan.b - 1 - plan.base) // plan.method.span, 0)
    if every > 1 and every > updates:
        raise SinsError(f"the span integrated ({plan.b - plan.a} samples) gives "
                        f"{updates} update(s) of {plan.T:.6g} s after the initial attitude, "
                        "so only the initial attitude would be written; give at most "
                        f"<<every>> {max(updates, 1)}", option="every", value=every,
                        file=getattr(source, "path", None))


def _finish(r: Resolved, est, output, sink) -> None:
    """The metadata and lines of the bias, the mounting, the span and the initial attitude."""
    from sinscli.attitude import euler_from_dcm, quat_from_dcm
    from sinscli.pipeline.carry import record_identity

    plan, spec, conv = r.plan, r.spec, r.plan.conv
    if r.bias_info is not None:
        r.meta["gyro_bias"] = r.bias_info
        r.lines.append(f"gyro bias removed: [{', '.join(f'{v:.4g}' for v in r.bias)}] rad/s "
                       f"({r.bias_info['source']})")
    if est is not None:
        r.meta["mounting"] = est
    elif spec.mounting_euler_deg is not None:
        from sinscli.pipeline.mounting import describe

        r.meta["mounting"] = {"given": True, **describe(r.mount, conv)}
    b0 = r.c0 @ r.mount
    # an unknown heading is yaw 0 up to rounding: print 0, not -1.3e-22
    euler_deg = [float(v) if abs(v) > 1e-12 else 0.0
                 for v in np.degrees(euler_from_dcm(b0, conv))]
    t_end = output.t_end if output.t_end is not None else r.t_start
    r.meta.update({
        "method": plan.method.name, "frame": conv, "update_interval_s": plan.T,
        "span": {**r.label, "rows": [plan.a, plan.b], "t_start_s": r.t_start,
                 "t_end_s": float(t_end)},
        "initial_attitude": {"source": r.source_label, "frame": conv, "euler_deg": euler_deg,
                             "q": [float(v) for v in quat_from_dcm(b0)]},
        "record": record_identity(plan.source.meta),
        "columns": list(sink.names), "every": int(spec.every),
        "streamed": {"batch_rows": int(plan.batch_rows)}})
    if "from_alignment_s" in r.label:
        r.lines.insert(0, f"starting at {r.t_start:g} s, on the alignment's static window "
                          "(give --window or --section for another span)")
    r.lines.insert(0, f"initial attitude: {r.source_label}: yaw {euler_deg[0]:.6g}, pitch "
                      f"{euler_deg[1]:.6g}, roll {euler_deg[2]:.6g} deg ({conv})")


def integrate_file(path, spec: PipelineSpec, output_tmp, tick=None, extra_meta=None):
    """The driver of ``sinscli integrate``: the IMU Parquet ``path`` integrated and the
    attitude table written to ``output_tmp`` (a temporary the caller renames) as it goes.
    Returns (meta, lines, rows written); ``extra_meta`` is added to the metadata."""
    from sinscli.integrators.attitude_table import ATTITUDE
    from sinscli.stream.sink import TableSink
    from sinscli.stream.source import TableStream

    source = TableStream(path, "imu")
    meta, lines, sink, rows = _located(path, execute, source, spec,
                                       lambda names: TableSink(output_tmp, ATTITUDE, names,
                                                               ATTITUDE.units()), tick)
    meta.update(extra_meta or {})
    sink.close(meta)
    return meta, lines, rows


def run_pipeline(table, spec: PipelineSpec, name: str = "record"):
    """The driver for a table in memory (:class:`sinscli.io.parquet.Table`): the same
    pipeline on a source of one batch.

    Returns
    -------
    df : pandas.DataFrame, the ``attitude`` schema (:mod:`sinscli.integrators.attitude_table`).
    units : dict. meta : dict (as :func:`execute`'s). lines : list of str.
    """
    from sinscli.integrators.attitude_table import ATTITUDE
    from sinscli.stream.sink import FrameSink
    from sinscli.stream.source import MemorySource

    source = MemorySource(table, "imu", name)
    rows = max(len(table.data), 1)
    spec = spec if spec.batch_rows is not None else _replace(spec, batch_rows=max(rows, 1024))
    meta, lines, sink, _ = _located(name, execute, source, spec,
                                    lambda names: FrameSink(ATTITUDE, names, ATTITUDE.units()))
    sink.close(meta)
    return sink.frame(), ATTITUDE.units(), meta, lines


def _replace(spec, **changes):
    from dataclasses import replace

    return replace(spec, **changes)


def _located(path, func, *args):
    """``func(*args)``; a domain error that names neither a file nor an option is located
    at the record (one whose message starts with a file or an option is left alone)."""
    from sinscli.errors import ArtefactError, ResourceError

    try:
        return func(*args)
    except (ArtefactError, ResourceError):
        raise
    except SinsError as exc:
        first = exc.message.split(" ")[0]
        if exc.option is None and not first.endswith(":") and not first.startswith("-"):
            exc.located(path)
        raise

"""The integration pipeline on a record read and written in batches: memory bounded by the
batch, whatever the record's length, and the three stages — decoding, integrating,
encoding — overlapping on two cores (:mod:`sinscli.stream`).

It does what :func:`sinscli.pipeline.run.run_pipeline` does, in the same order and with the
same metadata, for every option whose work is per sample or per update: the time-base
check, a calibration, a gyro bias (an alignment's, or a static window's read first), the
initial attitude, the geographic frame, a given mounting, errors against truth and a
reference attitude. The options that need the whole attitude history or the whole rate
record at once (:func:`whole_record_reason`) run on the whole record instead.

Update instants, their stamps and truth rows follow :func:`run_pipeline` exactly: update
``j`` ends at row ``a + j·span − 1`` of increments (``a − 1``: the instant before the first
interval) or at row ``a + j·span`` of rates (also of rates turned into increments); ``--every K`` keeps updates ``j ≡ 0 (mod K)``.
"""

from __future__ import annotations

import numpy as np

from sinscli.errors import SinsError
from sinscli.stream.source import BATCH_ROWS


def whole_record_reason(spec) -> str | None:
    """Why ``spec`` needs the whole record in memory (None: it streams)."""
    if spec.estimate_mounting is not None:
        return "--estimate-mounting fits the whole attitude history to the reference"
    if spec.initial == "reference":
        return "--initial reference refits the attitude to the reference after integrating"
    if spec.coning_compensation is not None:
        return "--coning-compensation estimates the coning over the whole record"
    if spec.bias_window is not None and spec.earth_rate:
        return "--bias-window with --earth-rate integrates the window's attitude first"
    return None


class _Rows:
    """Per-row columns (stamps, truth, reference) of the rows read and still needed."""

    def __init__(self, names):
        self.names = tuple(names)
        self.start = 0
        self.data = {n: np.empty(0) for n in self.names}

    def extend(self, first: int, cols: dict):
        if not len(self.data[self.names[0]]):
            self.start = first
            self.data = {n: cols[n] for n in self.names}
        else:
            self.data = {n: np.concatenate([self.data[n], cols[n]]) for n in self.names}

    @property
    def stop(self) -> int:
        return self.start + len(self.data[self.names[0]])

    def drop_before(self, row: int):
        k = max(0, min(row - self.start, self.stop - self.start))
        if k:
            self.data = {n: v[k:] for n, v in self.data.items()}
            self.start += k



def _take(data: dict, names, idx) -> np.ndarray:
    """(len(idx), len(names)): rows ``idx`` of the columns ``names`` of ``data``."""
    out = np.empty((len(idx), len(names)))
    for i, n in enumerate(names):
        out[:, i] = data[n][idx]
    return out


def run_streamed(stream, spec, output_tmp, columns=None, every: int = 1,
                 batch_rows: int = BATCH_ROWS, where: str = "record", tick=None):
    """Integrate the IMU table ``stream`` (:class:`sinscli.stream.source.TableStream`) as
    ``spec`` says, writing the attitude table to ``output_tmp`` as it goes.

    Parameters
    ----------
    columns : sequence of column names (None: :func:`default_columns`).
    every : int ≥ 1, write every K-th update (the initial attitude is update 0).
    batch_rows : rows read per batch.
    tick : called with the number of rows done after each batch (progress), or None.

    Returns
    -------
    meta : dict, the attitude's metadata (as :func:`run_pipeline`'s, plus ``columns``,
        ``every`` and ``streamed``). lines : list of str, the summary lines. rows : int.
    """
    from sinscli.attitude import dcm_from_euler, euler_from_dcm, quat_from_dcm
    from sinscli.integrators import get_method
    from sinscli.integrators.record import ATTITUDE, initial_from_meta
    from sinscli.io.schemas import REF_Q, T, TRUTH_Q
    from sinscli.pipeline import calibration as cal
    from sinscli.pipeline.stream_rows import read_rows, span_rows, window_reader
    from sinscli.pipeline.steps import converts, frame_of, gyro_bias, initial_attitude
    from sinscli.stream.sink import TableSink

    m = get_method(spec.method)
    meta = stream.meta
    conv = meta.get("frame") or "enu-rfu"
    h = float(meta["sample_interval_s"])
    kind = meta["gyro_kind"]
    a, b, label = span_rows(stream, spec, where, batch_rows)
    if b - a < 2:
        raise SinsError(f"the record has {b - a} sample(s): nothing to integrate")
    out_meta: dict = {}
    lines: list[str] = []
    doc = None
    if spec.calibration is not None:
        doc = cal.load_calibration(spec.calibration)
        info = cal.check_compatible(doc, spec.calibration, meta, where)
        if isinstance(doc.get("gyro"), dict):
            kind = "rate" if kind == "raw" else kind
        out_meta["calibration"] = info
        lines.append(cal.applied_line(spec.calibration, info))
    cal.refuse_raw(kind)
    increments = kind == "increment"
    converts(spec, m, kind)
    truth = stream.has(*TRUTH_Q)
    ref = stream.has(*REF_Q)
    head = read_rows(stream, [T, *(TRUTH_Q if truth else ())], max(a - 1, 0), a + 1)
    t_head = head[T]
    t_start = (t_head[0] if a > 0 else t_head[0] - h) if increments else t_head[-1]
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
                            "row; give --initial-euler-deg instead of --initial truth")
        return initial_from_meta(meta)

    c0, source, alignment = initial_attitude(spec, conv, mount, t_start, h, truth_start, a,
                                             where)
    lat, frame_rate = frame_of(spec, alignment, conv)
    out_meta["latitude_deg"] = lat
    bias, bias_info = gyro_bias(spec, alignment, window_reader(stream, doc, where, h), h)
    if bias_info is not None:
        bias_info.pop("needs_attitude")
    want = tuple(columns) if columns is not None else default_columns(truth, ref)
    missing = [c for c in want if c.startswith("err_") and not truth] + \
        [c for c in want if c.startswith("ref_err_") and not ref]
    if missing:
        raise SinsError(f"--columns {missing[0]}: {where} has no "
                        + ("truth" if missing[0].startswith("err_") else "reference attitude")
                        + f" columns ({', '.join(TRUTH_Q if missing[0].startswith('err_') else REF_Q)})")
    sink = TableSink(output_tmp, ATTITUDE, ("t", *[c for c in want if c != "t"]),
                     ATTITUDE.units())
    try:
        n_rows, ref_stats = _run(stream, spec, m, sink, want, every, batch_rows, a, b, h,
                                 kind, increments, doc, bias, c0, frame_rate, mount, conv,
                                 truth, ref, out_meta, tick)
    except BaseException:
        sink.abandon()
        raise
    if ref:
        out_meta["reference"] = ref_stats.info()
        lines.append(out_meta["reference"]["summary"])
    if bias_info is not None:
        out_meta["gyro_bias"] = bias_info
        lines.append(f"gyro bias removed: [{', '.join(f'{v:.4g}' for v in bias)}] rad/s "
                     f"({bias_info['source']})")
    if spec.mounting_euler_deg is not None:
        from sinscli.pipeline.mounting import describe

        out_meta["mounting"] = {"given": True, **describe(mount, conv)}
    b0 = c0 @ mount
    euler_deg = [float(v) + 0.0 for v in np.degrees(euler_from_dcm(b0, conv))]
    out_meta.update({
        "method": m.name, "frame": conv, "update_interval_s": m.span * h,
        "span": {**label, "rows": [a, b], "t_start_s": float(t_start),
                 "t_end_s": float(out_meta.pop("_t_end", t_start))},
        "initial_attitude": {"source": source, "frame": conv, "euler_deg": euler_deg,
                             "q": [float(v) for v in quat_from_dcm(b0)]},
        "columns": list(sink.names), "every": int(every),
        "streamed": {"batch_rows": int(batch_rows)}})
    lines.insert(0, f"initial attitude: {source}: yaw {euler_deg[0]:.6g}, pitch "
                    f"{euler_deg[1]:.6g}, roll {euler_deg[2]:.6g} deg ({conv})")
    return out_meta, lines, sink, n_rows


def default_columns(truth: bool, ref: bool) -> tuple[str, ...]:
    """The default columns: time, quaternion, Euler–Krylov angles, and the errors against
    the truth and the reference where the record has them."""
    from sinscli.integrators.record import column_group

    groups = ["time", "quaternion", "euler"] + (["errors"] if truth else []) + \
        (["ref_errors"] if ref else [])
    return tuple(c for g in groups for c in column_group(g))


def _run(stream, spec, m, sink, want, every, batch_rows, a, b, h, kind, increments, doc,
         bias, c0, frame_rate, mount, conv, truth, ref, out_meta, tick):
    """The batch loop of :func:`run_streamed`: (rows written, reference statistics)."""
    from sinscli.integrators.record import REF_ERR_ANGLE
    from sinscli.io.schemas import GYRO, REF_Q, T, TRUTH_Q
    from sinscli.pipeline import calibration as cal
    from sinscli.pipeline.reference import RefStats
    from sinscli.pipeline.timebase import TimeBaseCheck
    from sinscli.stream.engine import AttitudeStream
    from sinscli.stream.fused import attitude_outputs
    from sinscli.stream.prepare import gyro_samples
    from sinscli.stream.threads import Background, Prefetch

    convert = None
    if spec.rate_to_increment is not None:
        from sinscli.pipeline.conversion import StreamedConversion

        convert = StreamedConversion(spec.rate_to_increment, h)
    engine = AttitudeStream(m, h, "increment" if convert is not None else kind, c0, frame_rate)
    timebase = TimeBaseCheck(h, stream.meta, first_row=a)
    rows = _Rows((T, *(TRUTH_Q if truth else ()), *(REF_Q if ref else ())))
    out_cols = [c for c in want if c != "t"]
    if ref and REF_ERR_ANGLE not in out_cols:      # for the reference figures, not written
        out_cols.append(REF_ERR_ANGLE)
    ref_stats = RefStats()
    n_all = stream.rows
    q_init = stream.meta.get("truth_initial_q")
    use_quat = spec.mounting_euler_deg is None
    given_mount = None if spec.mounting_euler_deg is None else mount
    # update j ends at row base + j·span (increments: the row of its last interval; the
    # initial attitude, j = 0, at the instant before the first interval)
    base = a - 1 if increments else a
    state = {"dcm": np.asarray(c0, float)[None], "quat": None if engine.q is None
             else engine.q[None], "next": 0, "written": 0, "t0": np.nan}

    def emit(final):
        """Hand the updates whose stamp rows have been read to the output stage."""
        dcm, quat, j0 = state["dcm"], state["quat"], state["next"]
        n = len(dcm)
        if not final:
            n = min(n, max(0, (rows.stop - 1 - base) // m.span - j0 + 1))
        if n == 0:
            return
        # the row arrays are never written in place (extend and drop make new ones), so
        # the output stage may read them while this thread goes on
        output.submit((dcm[:n], None if quat is None else quat[:n], j0, rows.start,
                       dict(rows.data), stream_last[0]))
        state["next"] = j0 + n
        state["dcm"] = dcm[n:]
        state["quat"] = None if quat is None else quat[n:]
        rows.drop_before(base + state["next"] * m.span)

    def write(item):
        """The output stage: choose, gather, compute the columns (one compiled pass) and
        hand them to the sink; runs beside the integration (the kernels release the GIL)."""
        dcm, quat, j0, start, data, last_t = item
        j = j0 + np.arange(len(dcm))
        sel = np.flatnonzero(j % every == 0) if every > 1 else None
        r = base + (j if sel is None else j[sel]) * m.span
        stop = start + len(data[T])
        inside = (r >= start) & (r < stop)
        idx = np.where(inside, r - start, 0)
        t_row = data[T][idx] if len(data[T]) else np.zeros(len(r))
        t_upd = t_row if inside.all() else np.where(
            inside, t_row, np.where(r < 0, state["t0"] - h, last_t + (r - n_all + 1) * h))
        tq = rq = None
        ok = None
        if truth:
            tq = _take(data, TRUTH_Q, idx)
            tq[~inside] = np.nan
            if r[0] < 0 and q_init is not None:
                tq[r < 0] = np.asarray(q_init, dtype=float)
            ok = np.all(np.isfinite(tq), axis=1)
            if ok.all():
                ok = None
        if ref:
            rq = _take(data, REF_Q, idx)
            rq[~inside] = np.nan
        pick = sel
        if ok is not None:
            pick = np.flatnonzero(ok) if sel is None else sel[ok]
        c_k = dcm if pick is None else dcm[pick]
        q_k = None if quat is None or not use_quat else (quat if pick is None else quat[pick])
        cols = attitude_outputs(c_k, conv, out_cols, quat=q_k, mount=given_mount,
                                truth_q=None if tq is None else (tq if ok is None else tq[ok]),
                                ref_q=None if rq is None else (rq if ok is None else rq[ok]))
        cols["t"] = t_upd if ok is None else t_upd[ok]
        if ref:
            ref_stats.add(cols["t"], cols)
        if len(cols["t"]):
            out_meta["_t_end"] = float(cols["t"][-1])
            sink.write(cols)
        state["written"] += len(cols["t"])

    def add(step):
        if len(step.dcm):
            state["dcm"] = np.concatenate([state["dcm"], step.dcm])
            if step.quat is not None:
                state["quat"] = np.concatenate([state["quat"], step.quat])

    read_from = max(a - 1, 0)
    names = [T, *GYRO, *(TRUTH_Q if truth else ()), *(REF_Q if ref else ())]
    # the other numeric columns are read to be checked as the whole-table reader checks
    # them (a NaN in the accelerometers is bad input even where they are not used)
    names += [c for c in stream.numeric if c not in names]
    stream_last = [np.nan]
    t_before = None
    calibrate = doc is not None and isinstance(doc.get("gyro"), dict)
    # a rate method's last stamps may lie a few rows past the span: read them (not their gyros)
    stop = min(b + m.span, stream.rows)
    source = Prefetch(stream.batches(names, read_from, stop, batch_rows), depth=2)
    output = Background(write, depth=2)
    try:
        for first, cols in source:
            t = cols[T]
            if first == 0:
                state["t0"] = float(t[0])
                t_before = float(t[0]) - h      # the record's first row covers h
            rows.extend(first, cols)
            stream_last[0] = float(t[-1])
            skip = max(a - first, 0)            # the row before the span: stamps and truth
            if skip:
                t_before = float(t[skip - 1])
            end = max(min(b - first, len(t)), skip)
            g = [cols[c][skip:end] for c in GYRO]
            t = t[skip:end]
            if not len(t):
                continue
            timebase.add(t)
            if calibrate:
                step = np.diff(t, prepend=t_before)
                g3, _ = cal.calibrate_outputs(doc, "gyro", np.stack(g, axis=1),
                                              stream.meta["gyro_kind"], step)
                g = [g3[:, 0], g3[:, 1], g3[:, 2]]
            v = gyro_samples(*g, t, t_before, bias, increments)
            t_before = float(t[-1])
            if convert is not None:       # N rates to N − 1 increments, over the actual stamps
                v = convert.push(v, t)
            add(engine.push(v, final=False))
            emit(final=False)
            if tick is not None:
                tick(first + len(cols[T]) - read_from)
        last = np.empty((0, 3)) if convert is None else \
            convert.push(np.empty((0, 3)), np.empty(0), final=True)
        add(engine.push(last, final=True))
        if engine.updates == 0:
            raise SinsError(f"record too short for method {m.name!r} ({b - a} samples)")
        emit(final=True)
        output.close()
    except BaseException:
        output.abandon()
        raise
    finally:
        source.close()
    out_meta["time_base"] = timebase.result()
    if convert is not None:
        out_meta["rate_to_increment"] = convert.estimate()
    return state["written"], ref_stats

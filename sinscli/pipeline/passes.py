"""One pass of the attitude pipeline over the span: the record read in batches, calibrated,
the bias removed, rates turned into increments, integrated, and each block of completed
updates pushed to a :class:`Stage` with the rows (stamps, truth, reference) it needs.

Every pass of a run — the whole-history ones (:mod:`sinscli.pipeline.history`) and the one
that writes (:mod:`sinscli.pipeline.output`) — is this loop; a whole record in memory is a
source with one batch. The integration is bit for bit one call of
:func:`sinscli.integrators.integrate` whatever the batches (:mod:`sinscli.stream.engine`).

Update ``j`` ends at row ``base + j·span``: ``base = a − 1`` for increments (update 0, the
initial attitude, at the instant before the first interval), ``a`` for rates (also rates
turned into increments).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from sinscli.errors import SinsError


@dataclass
class Plan:
    """What every pass of a run shares, resolved before the first (see
    :func:`sinscli.pipeline.run.plan_run`)."""

    source: object              # TableStream or MemorySource
    method: object              # the registered Method
    h: float                    # sample interval (s)
    kind: str                   # gyro data kind after the calibration: "increment" | "rate"
    a: int                      # first row of the span
    b: int                      # one past its last row
    conv: str                   # frame convention
    calibration: dict | None    # the calibration document applied to the gyros, or None
    truth: bool                 # the record has truth columns
    ref: bool                   # the record has reference columns
    rule: str | None            # rate-to-increment rule, or None
    batch_rows: int
    t0: float = np.nan          # the record's first stamp (read by the first pass)
    window_data: object = None  # window_data(option, (t0, t1)): a window's data, read alone

    @property
    def increments(self) -> bool:
        return self.kind == "increment"

    @property
    def base(self) -> int:
        return self.a - 1 if self.increments else self.a

    @property
    def T(self) -> float:
        return self.method.span * self.h

    def conversion(self):
        """A fresh rate-to-increment conversion for one pass (None: no rule)."""
        if self.rule is None:
            return None
        from sinscli.pipeline.conversion import StreamedConversion

        return StreamedConversion(self.rule, self.h)


@dataclass
class Block:
    """Updates ``j0 …`` of one pass, with the rows read around their stamps.

    dcm : (k, 3, 3) the IMU's attitudes as integrated; quat : (k, 4) or None.
    start : first row held in ``data``; data : {column: (n,) array} of those rows.
    last_t : the last stamp read so far (s).
    """

    dcm: np.ndarray
    quat: np.ndarray | None
    j0: int
    start: int
    data: dict
    last_t: float
    plan: Plan = field(repr=False)

    @property
    def j(self) -> np.ndarray:
        return self.j0 + np.arange(len(self.dcm))

    def rows(self, j: np.ndarray) -> np.ndarray:
        """Row of the stamp of each update ``j`` (−1: before the record's first row)."""
        return self.plan.base + j * self.plan.method.span

    def locate(self, j: np.ndarray):
        """(rows, inside, index into ``data``, stamps s) of updates ``j``: a stamp before
        the first row is t0 − h, one past the last row the last stamp plus whole steps (a
        rate method holding its last sample)."""
        from sinscli.io.schemas import T

        p = self.plan
        r = self.rows(j)
        stop = self.start + len(self.data[T])
        inside = (r >= self.start) & (r < stop)
        idx = np.where(inside, r - self.start, 0)
        t_row = self.data[T][idx] if len(self.data[T]) else np.zeros(len(r))
        t = t_row if inside.all() else np.where(
            inside, t_row, np.where(r < 0, p.t0 - p.h,
                                    self.last_t + (r - p.source.rows + 1) * p.h))
        return r, inside, idx, t

    def take(self, names, idx: np.ndarray, inside: np.ndarray) -> np.ndarray:
        """(len(idx), len(names)) values of columns ``names`` at ``idx``, NaN outside."""
        out = np.empty((len(idx), len(names)))
        for i, n in enumerate(names):
            out[:, i] = self.data[n][idx]
        out[~inside] = np.nan
        return out


def span_gyro(plan: Plan, first: int, cols: dict, t_before: float | None):
    """The span's gyro outputs in a batch read from row ``first`` (the row before the span
    is read for its stamp only): ([x, y, z] columns, calibrated when the plan has a gyro
    calibration; their stamps (n,) s; the stamp before the first of them, s; the sample
    intervals (n,) s when the calibration needed them, else None). ``t_before`` is the
    stamp before this batch's first row (None for the record's first batch)."""
    from sinscli.io.schemas import ACCEL, GYRO, T
    from sinscli.pipeline import calibration as cal

    t = cols[T]
    if first == 0:
        t_before = float(t[0]) - plan.h         # the record's first row covers h
    skip = max(plan.a - first, 0)               # the row before the span
    if skip:
        t_before = float(t[skip - 1])
    end = max(min(plan.b - first, len(t)), skip)
    g = [cols[c][skip:end] for c in GYRO]
    t = t[skip:end]
    step = None
    doc = plan.calibration
    if len(t) and doc is not None and isinstance(doc.get("gyro"), dict):
        step = np.diff(t, prepend=t_before)
        given = {"gyro": (np.stack(g, axis=1), plan.source.meta["gyro_kind"])}
        if cal.needs_accel(doc):            # the pass read the accelerometers too
            given["accel"] = (np.stack([cols[c][skip:end] for c in ACCEL], axis=1),
                              plan.source.meta["accel_kind"])
        g3, _ = cal.calibrate_triads(doc, given, step)["gyro"]
        g = [g3[:, 0], g3[:, 1], g3[:, 2]]
    return g, t, t_before, step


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


class Stop(Exception):
    """Raised by a stage that has what it needs: the pass ends there."""


class Stage:
    """What a pass pushes its blocks to, in order: ``push(block)`` (may raise
    :class:`Stop`), then ``finish()`` once the pass is over (also after a Stop), or
    ``abandon()`` when it failed."""

    def push(self, block: Block) -> None:
        raise NotImplementedError

    def finish(self) -> None:
        pass

    def abandon(self) -> None:
        pass


def run_pass(plan: Plan, bias, c_init, frame_rate, stage: Stage, tick=None, timebase=None,
             convert=None) -> int:
    """Integrate the span once, from ``c_init`` relative to a frame turning at
    ``frame_rate`` (rad/s or None), the gyros less ``bias`` (rad/s); push every
    :class:`Block` to ``stage`` in order.

    ``timebase`` (a :class:`sinscli.pipeline.timebase.TimeBaseCheck`) and ``convert`` (a
    :class:`sinscli.pipeline.conversion.StreamedConversion`) are fed when given. ``tick``
    is called with the rows read so far. Returns the number of updates integrated.
    """
    from sinscli.io.schemas import ACCEL, GYRO, REF_Q, T, TRUTH_Q
    from sinscli.pipeline import calibration as cal
    from sinscli.stream.engine import AttitudeStream
    from sinscli.stream.prepare import gyro_samples
    from sinscli.stream.threads import Prefetch

    m, h, a, b, src = plan.method, plan.h, plan.a, plan.b, plan.source
    engine = AttitudeStream(m, h, "increment" if convert is not None else plan.kind, c_init,
                            frame_rate)
    rows = _Rows((T, *(TRUTH_Q if plan.truth else ()), *(REF_Q if plan.ref else ())))
    base = plan.base
    state = {"dcm": np.asarray(engine.c, float)[None],
             "quat": None if engine.q is None else engine.q[None], "next": 0}
    last_t = [np.nan]

    def emit(final):
        """Push the updates whose stamp rows have been read to the stage."""
        dcm, quat, j0 = state["dcm"], state["quat"], state["next"]
        n = len(dcm)
        if not final:
            n = min(n, max(0, (rows.stop - 1 - base) // m.span - j0 + 1))
        if n == 0:
            return
        # the row arrays are never written in place (extend and drop make new ones), so
        # a stage in another thread may read them while this one goes on
        stage.push(Block(dcm[:n], None if quat is None else quat[:n], j0, rows.start,
                      dict(rows.data), last_t[0], plan))
        state["next"] = j0 + n
        state["dcm"] = dcm[n:]
        state["quat"] = None if quat is None else quat[n:]
        rows.drop_before(base + state["next"] * m.span)

    def add(step):
        # emit leaves nothing behind but the updates past the rows read: usually none,
        # and then the step's arrays are taken as they are, not copied
        if len(step.dcm):
            state["dcm"] = np.concatenate([state["dcm"], step.dcm]) if len(state["dcm"]) \
                else step.dcm
            if step.quat is not None:
                state["quat"] = np.concatenate([state["quat"], step.quat]) \
                    if len(state["quat"]) else step.quat

    read_from = max(a - 1, 0)
    names = [T, *GYRO, *(TRUTH_Q if plan.truth else ()), *(REF_Q if plan.ref else ()),
             *(ACCEL if cal.needs_accel(plan.calibration) else ())]
    # only the columns the pass uses are read (and checked): decoding the accelerometers
    # too cost 30 % more reading on the 1-hour record (measured), for values integrate
    # never uses; calibrate, align, noise and info check them where they are used
    t_before = None
    # a rate method's last stamps may lie a few rows past the span: read them (not their gyros)
    stop = min(b + m.span, src.rows)
    source = Prefetch(src.batches(names, read_from, stop, plan.batch_rows), depth=2)
    try:
        for first, cols in source:
            t = cols[T]
            if first == 0:
                plan.t0 = float(t[0])
            rows.extend(first, cols)
            last_t[0] = float(t[-1])
            g, t, t_before, _ = span_gyro(plan, first, cols, t_before)
            if not len(t):
                continue
            if timebase is not None:
                timebase.add(t)
            if convert is None:           # written straight after the samples held
                gyro_samples(*g, t, t_before, bias, plan.increments, out=engine.reserve(len(t)))
                step = engine.push(None, final=False)
            else:                         # N rates to N − 1 increments, over the actual stamps
                v = gyro_samples(*g, t, t_before, bias, plan.increments)
                step = engine.push(convert.push(v, t), final=False)
            t_before = float(t[-1])
            add(step)
            emit(final=False)
            if tick is not None:
                tick(first + len(cols[T]) - read_from)
        last = np.empty((0, 3)) if convert is None else \
            convert.push(np.empty((0, 3)), np.empty(0), final=True)
        add(engine.push(last, final=True))
        if engine.updates == 0:
            raise SinsError(f"record too short for method {m.name!r} ({b - a} samples)")
        emit(final=True)
    except Stop:
        pass
    except BaseException:
        stage.abandon()
        raise
    finally:
        source.close()
    try:
        stage.finish()
    except BaseException:
        stage.abandon()
        raise
    return engine.updates

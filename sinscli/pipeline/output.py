"""The stage of the pass that writes: the attitude table's columns of each block of
updates, in one compiled pass (:func:`sinscli.stream.fused.attitude_outputs`), handed to a
sink — a Parquet file written as it goes (:class:`sinscli.stream.sink.TableSink`) or
columns gathered in memory (:class:`sinscli.stream.sink.FrameSink`). It runs in a thread
beside the integration (the kernels release the GIL).

A whole-history stage that changes the attitude (the reference carried to the start, the
coning drift subtracted) is a ``transform(dcm, t, j) -> dcm`` applied to every update
before the choice of ``every``; the method's own quaternions are then not used.
"""

from __future__ import annotations

import numpy as np

from sinscli.pipeline.passes import Stage


def default_columns(truth: bool, ref: bool, dcm: bool = False) -> tuple[str, ...]:
    """The default columns: time, quaternion, Euler–Krylov angles (the raw DCM with
    ``dcm``), and the errors against the truth and the reference where the record has
    them."""
    from sinscli.integrators.attitude_table import column_group

    groups = ["time", "quaternion", "euler"] + (["dcm"] if dcm else []) + \
        (["errors"] if truth else []) + (["ref_errors"] if ref else [])
    return tuple(c for g in groups for c in column_group(g))


class Output(Stage):
    """The stage of the pass that writes: columns ``want`` of its updates, every
    ``every``-th, to ``sink``.

    ``mount`` (3, 3) or None turns the IMU's attitude into the body's; ``transform`` as in
    the module's docstring. After :meth:`finish`: ``written`` rows, ``t_end`` the last
    stamp written (s), ``ref_stats`` the figures of the errors against the reference.
    An abandoned output abandons its sink.
    """

    def __init__(self, plan, sink, want, every: int = 1, mount=None, transform=None,
                 use_quat: bool = True):
        from sinscli.integrators.attitude_table import REF_ERR_ANGLE
        from sinscli.pipeline.reference import RefStats
        from sinscli.stream.threads import Background

        self.plan = plan
        self.sink = sink
        self.every = int(every)
        self.mount = mount
        self.transform = transform
        self.use_quat = use_quat and transform is None
        self.cols = [c for c in want if c != "t"]
        if plan.ref and REF_ERR_ANGLE not in self.cols:   # for the reference figures
            self.cols.append(REF_ERR_ANGLE)
        self.ref_stats = RefStats()
        self.written = 0
        self.t_end = None
        self._stage = Background(self._write, depth=2)

    def push(self, block) -> None:
        self._stage.submit(block)

    def _write(self, block) -> None:
        from sinscli.io.schemas import REF_Q, TRUTH_Q
        from sinscli.stream.fused import attitude_outputs

        p = self.plan
        j = block.j
        dcm, quat = block.dcm, block.quat
        if self.transform is not None:
            _, _, _, t_all = block.locate(j)
            dcm = self.transform(dcm, t_all, j)
        sel = np.flatnonzero(j % self.every == 0) if self.every > 1 else None
        if sel is not None and not len(sel):
            return
        r, inside, idx, t_upd = block.locate(j if sel is None else j[sel])
        tq = rq = None
        ok = None
        if p.truth:
            tq = block.take(TRUTH_Q, idx, inside)
            q_init = p.source.meta.get("truth_initial_q")
            if r[0] < 0 and q_init is not None:
                tq[r < 0] = np.asarray(q_init, dtype=float)
            ok = np.all(np.isfinite(tq), axis=1)
            if ok.all():
                ok = None
        if p.ref:
            rq = block.take(REF_Q, idx, inside)
        pick = sel
        if ok is not None:
            pick = np.flatnonzero(ok) if sel is None else sel[ok]
        c_k = dcm if pick is None else dcm[pick]
        q_k = None if quat is None or not self.use_quat else (quat if pick is None else quat[pick])
        cols = attitude_outputs(c_k, p.conv, self.cols, quat=q_k, mount=self.mount,
                                truth_q=None if tq is None else (tq if ok is None else tq[ok]),
                                ref_q=None if rq is None else (rq if ok is None else rq[ok]))
        cols["t"] = t_upd if ok is None else t_upd[ok]
        if p.ref:
            self.ref_stats.add(cols["t"], cols)
        if len(cols["t"]):
            self.t_end = float(cols["t"][-1])
            # the columns were made for this write (attitude_outputs allocates them, the
            # stamps are never written in place): the sink writes them without a copy
            self.sink.write(cols, owned=True)
        self.written += len(cols["t"])

    def finish(self) -> None:
        self._stage.close()

    def abandon(self) -> None:
        self._stage.abandon()
        self.sink.abandon()

"""The attitude integration carried across batches of a gyro record.

:class:`AttitudeStream` takes the gyro data in pieces of any size and returns the
attitudes of the updates they complete, exactly as :func:`sinscli.integrators.integrate`
returns them for the whole record at once — bit for bit, whatever the pieces: the state
carried is the last attitude (DCM or quaternion), the last window (a transition may read
the one before its own) and the samples not yet used (a partial window, and a rate
method's node shared with the next update); the kernels are fed whole
blocks of :data:`BLOCK` updates until the last piece, so every update is computed in the
same lane of the same block as in one pass.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sinscli.errors import SinsError
from sinscli.integrators.method import Method

#: updates per call of a kernel, a multiple of the kernels' own block (64 updates)
BLOCK = 64


@dataclass
class Step:
    """Attitudes of the updates completed by one piece of data.

    dcm : (k, 3, 3) the method's DCMs (body → reference, as computed).
    quat : (k, 4) the method's quaternions (quaternion and Bortz methods), or None.
    first : int, the index of the first of these updates (update 0 is the initial attitude).
    """

    dcm: np.ndarray
    quat: np.ndarray | None
    first: int


class AttitudeStream:
    """Integrate gyro data piece by piece with method ``method``.

    Parameters
    ----------
    method : a registered :class:`Method` (not an analytic-input one).
    h : float, sample interval (s).
    kind : "increment" (rad per sample) or "rate" (rad/s), as the method takes.
    initial_dcm : (3, 3) body → reference at the start, or None for the identity.
    frame_rate : (3,) rad/s, the reference frame's rate in its own axes, or None.
    """

    def __init__(self, method: Method, h: float, kind: str, initial_dcm=None, frame_rate=None):
        from sinscli.attitude import quat_from_dcm
        from sinscli.integrators.integrate import check_input, frame_step

        check_input(method, kind)
        if method.input == "analytic":
            raise SinsError(f"method {method.name!r} needs the rate between samples: it "
                            "cannot integrate a record")
        self.method = method
        self.h = h
        self.scale = h if kind == "rate" else 1.0
        T = method.span * h
        self.c = np.eye(3) if initial_dcm is None else np.array(initial_dcm, dtype=float)
        self._left_dcm = frame_step(frame_rate, T, "dcm")
        self._left_quat = frame_step(frame_rate, T, "quat")
        self.q = None if method.output == "dcm" else quat_from_dcm(self.c)
        self._buf = np.empty((0, 3))
        self._reserved = None
        self._previous = None            # the last window used (a transition may read it)
        self.updates = 0                 # updates completed so far (the initial one not counted)
        nodes = np.asarray(method.nodes)
        self._reach = 0 if method.input == "increment" else int(nodes.max())

    def _windows_in(self, n: int) -> int:
        m = self.method
        if m.input == "increment":
            return n // m.span
        return (n - 1 - self._reach) // m.span + 1 if n > self._reach else 0

    def reserve(self, n: int) -> np.ndarray:
        """A buffer (n, 3) for the next ``n`` samples, to be filled and then pushed with
        ``push(None)``: the samples held from the last push already stand before it, so
        the batch is not copied again to join them."""
        held = len(self._buf)
        whole = np.empty((held + n, 3))
        whole[:held] = self._buf
        self._reserved = whole
        return whole[held:]

    def push(self, samples: np.ndarray | None, final: bool = False) -> Step:
        """Add gyro ``samples`` (n, 3) — None: those written into :meth:`reserve`'s
        buffer — and return the updates they complete (all the rest of the record's
        updates when ``final``)."""
        from sinscli.integrators.integrate import advance, windows

        m = self.method
        if samples is None:
            buf, self._reserved = self._reserved, None
        elif len(self._buf):
            buf = np.concatenate([self._buf, np.asarray(samples, dtype=float)])
        else:
            buf = np.asarray(samples, dtype=float)
        k = self._windows_in(len(buf))
        if not final:
            k -= k % BLOCK
        first = self.updates + 1
        if k == 0:
            self._buf = buf
            return Step(np.empty((0, 3, 3)), None if self.q is None else np.empty((0, 4)), first)
        used = k * m.span
        need = used if m.input == "increment" else used - m.span + self._reach + 1
        v = windows(buf[:need], m)
        if self.scale != 1.0:
            v = v * self.scale
        dcm, quat = advance(m, v, self.h, self.c, self.q, self._left_dcm, self._left_quat,
                            self._previous)
        self._previous = v[-1].copy()
        self.c = dcm[-1].copy()
        if quat is not None:
            self.q = quat[-1].copy()
        self._buf = buf[used:].copy()
        self.updates += k
        return Step(dcm[1:], None if quat is None else quat[1:], first)

    @property
    def pending(self) -> int:
        """Samples held for the next update."""
        return len(self._buf)

"""Run a registered method over a gyro record."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sinscli.errors import SinsError
from sinscli.integrators.method import Method
from sinscli.integrators.registry import get_method


@dataclass
class AttitudeHistory:
    """Attitude at the update instants.

    Attributes
    ----------
    t : (K,) s, update instants (t[0] is the initial attitude's time).
    dcm : (K, 3, 3) body -> reference. Poisson methods return their DCM as computed (not
        re-orthonormalised: its drift from orthonormality is part of the method's error).
    quat : (K, 4) or None, scalar-first, for quaternion-propagating methods.
    method : the method used.
    """

    t: np.ndarray
    dcm: np.ndarray
    quat: np.ndarray | None
    method: Method


def windows(gyro: np.ndarray, method: Method) -> np.ndarray:
    """Cut a gyro record (N, 3) into the method's per-update windows (M, nodes, 3)."""
    gyro = np.asarray(gyro, dtype=float)
    n = len(gyro)
    if method.input == "increment":
        m = n // method.span
        return gyro[: m * method.span].reshape(m, method.span, 3)
    nodes = np.asarray(method.nodes)
    if not np.all(nodes == np.round(nodes)):
        raise SinsError(f"method {method.name!r} needs the rate between samples (analytic "
                        "input); use it with a simulated motion")
    nodes = nodes.astype(int)
    m = (n - 1 - nodes.max()) // method.span + 1 if n > nodes.max() else 0
    idx = np.arange(m)[:, None] * method.span + nodes[None, :]
    return gyro[idx]


def frame_step(frame_rate: np.ndarray | None, T: float, output: str) -> np.ndarray:
    """Left factor for a reference frame rotating at ``frame_rate`` (rad/s, reference axes).

    C(t) = exp(−[ω×] t) C_b(t) exactly for a constant ω, since left and right factors
    commute; so each update multiplies by exp(−[ω×] T) on the left.
    """
    from sinscli.attitude import dcm_from_rotvec, quat_from_rotvec

    rv = np.zeros(3) if frame_rate is None else -np.asarray(frame_rate, dtype=float) * T
    return dcm_from_rotvec(rv) if output == "dcm" else quat_from_rotvec(rv)


def integrate(gyro: np.ndarray, h: float, method: str | Method, kind: str,
              initial_dcm: np.ndarray | None = None, frame_rate: np.ndarray | None = None,
              t0: float = 0.0) -> AttitudeHistory:
    """Integrate attitude from gyro data.

    Parameters
    ----------
    gyro : (N, 3) increments (rad) over [t0 + k h, t0 + (k+1) h] for ``kind="increment"``,
        or rates (rad/s) at t0 + k h for ``kind="rate"``; for analytic methods, rates at
        the method's nodes, already windowed, shape (M, nodes, 3).
    h : float, sample interval (s).
    method : name, alias or :class:`Method`.
    kind : "increment", "rate" (or "analytic").
    initial_dcm : (3, 3) body -> reference at t0; identity if None.
    frame_rate : (3,) rad/s, angular rate of the reference frame in its own axes (e.g. the
        Earth rate in ENU to integrate relative to the geographic frame), or None.
    """
    from sinscli.attitude import dcm_from_quat, quat_from_dcm, quat_from_rotvec
    from sinscli.integrators import kernels

    m = get_method(method) if isinstance(method, str) else method
    if m.input == "analytic" and kind != "analytic":
        raise SinsError(f"method {m.name!r} needs the exact rate between gyro samples, which "
                        "only an analytic motion gives: use it in `sinscli sweep-coning`")
    if kind != m.input:
        raise SinsError(f"method {m.name!r} takes gyro {m.input}s, the data are {kind}s "
                        f"(`sinscli methods` lists the methods for {kind}s)")
    if m.input == "analytic":
        v = np.asarray(gyro, dtype=float) * h
    else:
        v = windows(gyro, m) * (h if kind == "rate" else 1.0)
    if len(v) == 0:
        raise SinsError(f"record too short for method {m.name!r} ({len(gyro)} samples)")
    c0 = np.eye(3) if initial_dcm is None else np.asarray(initial_dcm, dtype=float)
    T = m.span * h
    t = t0 + T * np.arange(len(v) + 1)
    if m.run is not None:
        return AttitudeHistory(t, m.run(v, c0, frame_step(frame_rate, T, "dcm")), None, m)
    trans = m.transition(v, h)
    if m.output == "dcm":
        dcm = kernels.chain_dcm(c0, np.ascontiguousarray(trans), frame_step(frame_rate, T, "dcm"))
        return AttitudeHistory(t, dcm, None, m)
    if m.output == "rotvec":
        trans = quat_from_rotvec(trans)
    q = kernels.chain_quat(quat_from_dcm(c0), np.ascontiguousarray(trans),
                           frame_step(frame_rate, T, "quat"))
    return AttitudeHistory(t, dcm_from_quat(q), q, m)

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

    if frame_rate is None:           # the identity, exactly as the formulas give it for 0
        return np.eye(3) if output == "dcm" else np.array([1.0, 0.0, 0.0, 0.0])
    rv = -np.asarray(frame_rate, dtype=float) * T
    return dcm_from_rotvec(rv) if output == "dcm" else quat_from_rotvec(rv)


def check_input(m: Method, kind: str) -> None:
    """Refuse gyro data of ``kind`` that method ``m`` does not take."""
    if m.input == "analytic" and kind != "analytic":
        raise SinsError(f"method {m.name!r} needs the exact rate between gyro samples, which "
                        "only an analytic motion gives: use it in `sinscli sweep-coning`")
    if kind != m.input:
        raise SinsError(f"method {m.name!r} takes gyro {m.input}s, the data are {kind}s "
                        f"(`sinscli methods` lists the methods for {kind}s)")


def advance(m: Method, v: np.ndarray, h: float, c0: np.ndarray, q0: np.ndarray | None,
            left_dcm: np.ndarray, left_quat: np.ndarray, previous: np.ndarray | None = None,
            dcm: bool = True):
    """The attitudes over windows ``v`` (M, nodes, 3) rad (sample interval ``h`` s).

    From ``c0`` (3, 3), or from ``q0`` (4,) for a method that keeps a quaternion; returns
    (dcm (M + 1, 3, 3), quat (M + 1, 4) or None), row 0 the start. A transition may read
    the window before its own (``bortz-1sample-prev`` does): ``previous`` (nodes, 3) is the
    window before ``v[0]`` when ``v`` continues a record (None at its start). So consecutive
    calls, carrying the last attitude and window, give what one call gives
    (:mod:`sinscli.stream.engine`). With ``dcm=False`` a quaternion method's DCMs are
    not formed (None): a caller reading a few rows converts those.
    """
    from sinscli.attitude import dcm_from_quat, quat_from_rotvec
    from sinscli.integrators import kernels

    if m.run is not None:
        return m.run(v, c0, left_dcm), None
    if previous is None:
        trans = m.transition(v, h)
    else:
        trans = m.transition(np.concatenate([previous[None], v]), h)[1:]
    if m.output == "dcm":
        return kernels.chain_dcm(c0, np.ascontiguousarray(trans), left_dcm), None
    if m.output == "rotvec":
        trans = quat_from_rotvec(trans)
    q = kernels.chain_quat(q0, np.ascontiguousarray(trans), left_quat)
    return (dcm_from_quat(q) if dcm else None), q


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
    from sinscli.attitude import quat_from_dcm

    m = get_method(method) if isinstance(method, str) else method
    check_input(m, kind)
    if m.input == "analytic":
        v = np.asarray(gyro, dtype=float) * h
    else:
        v = windows(gyro, m)
        if kind == "rate":           # increments are used as they are (no copy)
            v = v * h
    if len(v) == 0:
        raise SinsError(f"record too short for method {m.name!r} ({len(gyro)} samples)")
    c0 = np.eye(3) if initial_dcm is None else np.asarray(initial_dcm, dtype=float)
    T = m.span * h
    t = t0 + T * np.arange(len(v) + 1)
    q0 = None if m.output == "dcm" else quat_from_dcm(c0)
    dcm, q = advance(m, v, h, c0, q0, frame_step(frame_rate, T, "dcm"),
                     frame_step(frame_rate, T, "quat"))
    return AttitudeHistory(t, dcm, q, m)

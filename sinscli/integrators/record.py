"""Integrate an IMU table (the `sinscli integrate` library function)."""

from __future__ import annotations

import numpy as np

from sinscli.errors import SinsError
from sinscli.io.schemas import Column, Schema, register_schema

ERRORS = ("err_yaw", "err_pitch", "err_roll")
DCM = tuple(f"c{i}{j}" for i in range(3) for j in range(3))

#: attitude time series written by `sinscli integrate`: orthonormalised attitude as a
#: quaternion, Euler–Krylov angles, the method's raw DCM and, for a record with truth,
#: the angle errors (computed minus true)
ATTITUDE = register_schema(Schema(
    name="attitude",
    version=1,
    columns=(Column("t", ("s",)),
             *(Column(f"q{i}", ("-",)) for i in range(4)),
             Column("yaw", ("rad",)), Column("pitch", ("rad",)), Column("roll", ("rad",)),
             *(Column(c, ("-",)) for c in DCM),
             *(Column(c, ("rad",), required=False) for c in ERRORS)),
    time_column="t",
))


def initial_from_truth(table) -> np.ndarray:
    """The exact initial DCM of a simulated record (metadata ``truth_initial_q``)."""
    from sinscli.attitude import dcm_from_quat

    q = table.meta.get("truth_initial_q")
    if q is None:
        raise SinsError("the record has no truth (metadata 'truth_initial_q'); give "
                        "--initial-euler-deg instead of --initial truth")
    try:
        q = np.asarray(q, dtype=float)
        if q.shape != (4,) or not np.all(np.isfinite(q)) or np.linalg.norm(q) < 0.5:
            raise ValueError
    except (TypeError, ValueError):
        raise SinsError("metadata 'truth_initial_q' is not a unit quaternion [q0, q1, q2, q3]") from None
    return dcm_from_quat(q)


def integrate_record(table, method: str, initial_dcm: np.ndarray, frame_rate=None):
    """Attitude table (pandas) and units from an IMU table.

    Returns columns t, q0..q3 (orthonormalised attitude as a quaternion), yaw, pitch, roll
    (rad, read from the raw DCM elements), c00..c22 (the raw DCM) and, when the record
    holds truth quaternions, err_yaw, err_pitch, err_roll (rad; computed minus true,
    wrapped to (−π, π]).
    """
    import pandas as pd

    from sinscli.attitude import (dcm_from_quat, euler_from_dcm, orthonormalize, quat_from_dcm,
                                  yaw_from_elements)
    from sinscli.integrators import get_method, integrate
    from sinscli.io.schemas import GYRO, T, TRUTH_Q

    m = get_method(method)
    meta = table.meta
    kind = meta["gyro_kind"]
    if kind == "raw":
        raise SinsError("gyro outputs are raw (uncalibrated): calibrate the record first")
    h = float(meta["sample_interval_s"])
    data = table.data
    if len(data) < 2:
        raise SinsError(f"the record has {len(data)} sample(s): nothing to integrate")
    gyro = data[list(GYRO)].to_numpy(dtype=float)
    t = data[T].to_numpy(dtype=float)
    t0 = t[0] - h if kind == "increment" else t[0]
    dt = np.diff(t)
    if len(dt) and np.max(np.abs(dt - h)) > 1e-6 * h + 1e-9:
        row = int(np.argmax(np.abs(dt - h))) + 1
        raise SinsError(f"column 't' is not uniformly sampled at sample_interval_s = {h} "
                        f"(row {row}); resample the record first")
    hist = integrate(gyro, h, m, kind, initial_dcm=initial_dcm, frame_rate=frame_rate, t0=t0)
    conv = meta.get("frame", "enu-rfu")
    c = hist.dcm
    ortho = orthonormalize(c)
    euler = euler_from_dcm(ortho, conv)
    # yaw from the raw elements keeps a Poisson method's non-orthonormality visible, but at
    # gimbal lock those elements are rounding noise: there the Euler split is used
    free = np.cos(euler[:, 1]) > 1e-6
    euler[free, 0] = yaw_from_elements(c[free], conv)
    q = quat_from_dcm(ortho) if hist.quat is None else hist.quat / np.linalg.norm(hist.quat, axis=1)[:, None]
    cols = {T: hist.t, "q0": q[:, 0], "q1": q[:, 1], "q2": q[:, 2], "q3": q[:, 3],
            "yaw": euler[:, 0], "pitch": euler[:, 1], "roll": euler[:, 2]}
    for name, value in zip(DCM, c.reshape(-1, 9).T):
        cols[name] = value
    if all(col in data.columns for col in TRUTH_Q):
        # truth at the update instants: the record's samples at the same times
        tq = data[list(TRUTH_Q)].to_numpy(dtype=float)
        truth_t = t
        idx = np.searchsorted(truth_t, hist.t - 1e-9 * h)
        ok = (idx < len(truth_t)) & (np.abs(truth_t[np.minimum(idx, len(truth_t) - 1)] - hist.t) < 1e-6 * h)
        true_c = np.full((len(hist.t), 3, 3), np.nan)
        true_c[ok] = dcm_from_quat(tq[idx[ok]])
        if not ok[0] and meta.get("truth_initial_q") is not None:
            # increments: the initial instant t₀ − h has no sample row; its truth is kept
            # in the metadata
            true_c[0] = initial_from_truth(table)
            ok[0] = True
        true_e = np.full((len(hist.t), 3), np.nan)
        true_e[ok] = euler_from_dcm(true_c[ok], conv)
        err = np.angle(np.exp(1j * (euler - true_e)))
        keep = ok
        cols = {k: v[keep] for k, v in cols.items()}
        for i, name in enumerate(ERRORS):
            cols[name] = err[keep, i]
    return pd.DataFrame(cols), ATTITUDE.units(), {"method": m.name, "frame": conv,
                                       "update_interval_s": m.span * h}

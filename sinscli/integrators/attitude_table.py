"""The attitude table `sinscli integrate` writes: its schema (declared here, once) and the
columns of an attitude history.

The pipeline that fills it (calibration, bias, mounting, rate-to-increment conversion,
initial attitude, reference errors) is :mod:`sinscli.pipeline`.
"""

from __future__ import annotations

import numpy as np

from sinscli.errors import SinsError
from sinscli.io.schemas import Column, Schema, register_schema

#: Euler–Krylov angle errors against the truth (computed minus true, wrapped to (−π, π])
ERRORS = ("err_yaw", "err_pitch", "err_roll")
#: rotation angle between the computed and the true attitude, [0, π]
ERR_ANGLE = "err_angle"
#: the same against another system's reference attitude (NaN where it had no fix)
REF_ERRORS = ("ref_err_yaw", "ref_err_pitch", "ref_err_roll")
REF_ERR_ANGLE = "ref_err_angle"
DCM = tuple(f"c{i}{j}" for i in range(3) for j in range(3))
#: groups of columns that ``--columns`` takes by name, beside single column names
COLUMN_GROUPS = {"time": ("t",), "quaternion": ("q0", "q1", "q2", "q3"),
                 "euler": ("yaw", "pitch", "roll"), "dcm": DCM, "errors": (*ERRORS, ERR_ANGLE),
                 "ref_errors": (*REF_ERRORS, REF_ERR_ANGLE)}


def column_group(name: str) -> tuple[str, ...]:
    """The columns of group ``name`` of :data:`COLUMN_GROUPS`, or (``name``,) for one of the
    schema's own column names; ValueError for anything else."""
    if name in COLUMN_GROUPS:
        return COLUMN_GROUPS[name]
    if name in {c.name for c in ATTITUDE.columns}:
        return (name,)
    raise ValueError(f"{name!r} is not an attitude column or group (groups: "
                     f"{', '.join(COLUMN_GROUPS)}; columns: "
                     f"{', '.join(c.name for c in ATTITUDE.columns)})")


def columns_named(items) -> tuple[str, ...]:
    """The columns of groups or names ``items`` (each once, in order), the time first;
    UsageError naming the parameter ``columns`` for an unknown one."""
    from sinscli.errors import UsageError

    names: list[str] = []
    for item in items:
        try:
            names += [c for c in column_group(item) if c not in names]
        except ValueError as exc:
            raise UsageError(str(exc), option="columns", value=item) from None
    return tuple(names) if "t" in names else ("t", *names)


#: attitude time series written by `sinscli integrate`, one row per update instant (or
#: every K-th, --every): by default the orthonormalised attitude as a quaternion and
#: Euler–Krylov angles, for a record with truth the errors against it, for a record with
#: a reference attitude (ref_q columns) the errors against that (NaN where it had no fix);
#: the method's raw DCM on request (--columns dcm). Only the time is always there.
ATTITUDE = register_schema(Schema(
    name="attitude",
    version=1,
    columns=(Column("t", ("s",)),
             *(Column(f"q{i}", ("-",), required=False) for i in range(4)),
             *(Column(c, ("rad",), required=False) for c in ("yaw", "pitch", "roll")),
             *(Column(c, ("-",), required=False) for c in DCM),
             *(Column(c, ("rad",), required=False) for c in ERRORS),
             Column(ERR_ANGLE, ("rad",), required=False),
             *(Column(c, ("rad",), required=False) for c in REF_ERRORS),
             Column(REF_ERR_ANGLE, ("rad",), required=False)),
    time_column="t",
    nan_ok=(*REF_ERRORS, REF_ERR_ANGLE),
))


def initial_from_truth(table) -> np.ndarray:
    """The exact initial DCM of a simulated record (metadata ``truth_initial_q``)."""
    return initial_from_meta(table.meta)


def initial_from_meta(meta: dict) -> np.ndarray:
    """The exact initial DCM in a simulated record's metadata ``truth_initial_q``."""
    from sinscli.attitude import dcm_from_quat

    q = meta.get("truth_initial_q")
    if q is None:
        raise SinsError("the record has no truth (metadata 'truth_initial_q'); give "
                        "<<initial_euler_deg>> instead of <<initial>> truth")
    try:
        q = np.asarray(q, dtype=float)
        if q.shape != (4,) or not np.all(np.isfinite(q)) or np.linalg.norm(q) < 0.5:
            raise ValueError
    except (TypeError, ValueError):
        raise SinsError("metadata 'truth_initial_q' is not a unit quaternion [q0, q1, q2, q3]") from None
    return dcm_from_quat(q)


def attitude_columns(t: np.ndarray, c: np.ndarray, conv: str, quat: np.ndarray | None = None,
                     dcm: bool = True) -> dict:
    """The columns t, q0..q3, yaw, pitch, roll (and c00..c22) of an attitude history.

    Parameters
    ----------
    t : (K,) s, the update instants.
    c : (K, 3, 3) DCMs body → reference as computed (a Poisson method's are not
        orthonormal: that is part of its error).
    conv : frame convention of the Euler–Krylov angles.
    quat : (K, 4) the method's own quaternions (quaternion methods), or None.
    dcm : also the raw DCM elements.

    Yaw is read from the raw elements (an on-board program would; it keeps a Poisson
    method's non-orthonormality visible) except at gimbal lock, where those elements are
    rounding noise and the Euler split of the orthonormalised DCM is used.
    """
    from sinscli.attitude import euler_from_dcm, orthonormalize, quat_from_dcm, yaw_from_elements

    ortho = orthonormalize(c)
    euler = euler_from_dcm(ortho, conv)
    free = np.cos(euler[:, 1]) > 1e-6
    euler[free, 0] = yaw_from_elements(c[free], conv)
    q = quat_from_dcm(ortho) if quat is None else quat / np.linalg.norm(quat, axis=1)[:, None]
    cols = {"t": np.asarray(t, float), "q0": q[:, 0], "q1": q[:, 1], "q2": q[:, 2],
            "q3": q[:, 3], "yaw": euler[:, 0], "pitch": euler[:, 1], "roll": euler[:, 2]}
    if dcm:
        for name, value in zip(DCM, c.reshape(-1, 9).T):
            cols[name] = value
    return cols


def error_columns(cols: dict, c_true: np.ndarray, conv: str, names=ERRORS,
                  angle: str = ERR_ANGLE) -> dict:
    """Errors of the attitude in ``cols`` against ``c_true`` (K, 3, 3): the Euler–Krylov
    angle differences (computed minus true, wrapped to (−π, π]) under ``names`` and the
    rotation angle between the two attitudes under ``angle``; NaN where ``c_true`` is NaN."""
    from sinscli.attitude import euler_from_dcm, quat_conjugate, quat_from_dcm, quat_multiply

    ok = np.all(np.isfinite(c_true), axis=(1, 2))
    euler = np.stack([cols["yaw"], cols["pitch"], cols["roll"]], axis=1)
    true_e = np.full_like(euler, np.nan)
    true_e[ok] = euler_from_dcm(c_true[ok], conv)
    err = np.angle(np.exp(1j * (euler - true_e)))
    out = {n: err[:, i] for i, n in enumerate(names)}
    q = np.stack([cols[f"q{i}"] for i in range(4)], axis=1)
    ang = np.full(len(q), np.nan)
    if ok.any():
        rel = quat_multiply(quat_conjugate(q[ok]), quat_from_dcm(c_true[ok]))
        ang[ok] = 2.0 * np.arctan2(np.linalg.norm(rel[:, 1:], axis=1), np.abs(rel[:, 0]))
    out[angle] = ang
    return out

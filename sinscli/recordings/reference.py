"""A reference attitude from another system (motion capture, a reference INS), converted
to sinscli's convention and stored beside the IMU data as ``ref_q0..ref_q3``.

sinscli's attitude is the body -> reference rotation ``C`` (``v_ref = C v_body``) and its
scalar-first Hamilton quaternion, in the record's frame convention (mapping ``frame``,
:mod:`sinscli.attitude.conventions`). A reference system states its attitude in its own
way; the mapping's ``reference`` keys say how:

``kind: quaternion``, ``order: scalar_first | scalar_last``
    ``[w, x, y, z]`` or ``[x, y, z, w]`` (the latter is scipy's and ROS's order), Hamilton
    product. A quaternion whose norm is off 1 by more than :data:`NORM_TOLERANCE` is
    refused (the columns are probably wrong); the others are normalised.
``kind: euler``, ``sequence``, ``angle_unit: rad | deg``
    Three angles in the order of ``sequence``, scipy's notation: uppercase ``"ZYX"`` are
    intrinsic rotations, ``C = R_Z(a1) R_Y(a2) R_X(a3)``; lowercase ``"zyx"`` are
    extrinsic (about the fixed axes, first ``z``), ``C = R_x(a3) R_y(a2) R_z(a1)``; ``R``
    active and right-handed. Without ``sequence``: the Euler-Krylov angles of
    ``convention`` (``[yaw, pitch, roll]``, e.g. ``ZXY`` for enu-rfu).
``direction: body_to_reference | reference_to_body``
    whether the stated attitude maps the body to the reference (as sinscli's) or back
    (then it is transposed).
``convention``
    the reference system's frames; when they differ from the record's, the axes are
    renamed: ``C_record = A C B^T`` with ``A`` (``B``) the matrix taking reference (body)
    coordinates of the reference system's frames to the record's, built from the axis
    names (east = -west, up = -down, ...).

A row where any component is missing (empty or NaN: the reference had no fix) is NaN in
all four ``ref_q`` columns. The quaternion stored has ``ref_q0 >= 0``.
"""

from __future__ import annotations

import numpy as np

from sinscli.attitude import dcm_from_quat, elementary_dcm, get_convention, quat_from_dcm
from sinscli.errors import ArtefactError
from sinscli.recordings.mapping import ReferenceMap
from sinscli.units import ANGLE_UNITS

#: largest | |q| - 1 | of a reference quaternion accepted (normalised then)
NORM_TOLERANCE = 1e-2
_OPPOSITE = {"east": "west", "north": "south", "up": "down", "right": "left",
             "forward": "back"}
_OPPOSITE.update({v: k for k, v in list(_OPPOSITE.items())})


def axis_change(src: tuple[str, str, str], dst: tuple[str, str, str]) -> np.ndarray:
    """The matrix ``M`` with ``v_dst = M v_src`` for frames named by their axes.

    Raises
    ------
    ValueError
        When an axis of ``dst`` is neither an axis of ``src`` nor its opposite.
    """
    m = np.zeros((3, 3))
    for i, name in enumerate(dst):
        if name in src:
            m[i, src.index(name)] = 1.0
        elif _OPPOSITE.get(name) in src:
            m[i, src.index(_OPPOSITE[name])] = -1.0
        else:
            raise ValueError(f"axis {name!r} of {dst} is not along an axis of {src}")
    return m


def euler_dcm(angles: np.ndarray, sequence: str) -> np.ndarray:
    """Body -> reference DCMs of Euler angles ``(N, 3)`` (rad) in scipy's notation
    (uppercase intrinsic, lowercase extrinsic; see the module docstring)."""
    axes = ["xyz".index(c.lower()) for c in sequence]
    mats = [elementary_dcm(ax, angles[:, k]) for k, ax in enumerate(axes)]
    if sequence.isupper():
        return mats[0] @ mats[1] @ mats[2]
    return mats[2] @ mats[1] @ mats[0]


def default_sequence(convention: str) -> str:
    """The Euler-Krylov sequence of a convention as an intrinsic sequence string."""
    return "".join("XYZ"[i] for i in get_convention(convention).sequence)


def convert(values: np.ndarray, ref: ReferenceMap, frame: str, labels: list[str], row) -> tuple[np.ndarray, dict]:
    """Reference attitude rows -> scalar-first quaternions body -> reference in ``frame``.

    Parameters
    ----------
    values : (N, 4) quaternion components or (N, 3) angles as the mapping orders them;
        NaN where the reference had no fix
    ref : the mapping's ``reference``
    frame : the record's convention
    labels, row : the columns' names and a row namer, for messages (which name no file:
        the caller adds it)

    Returns
    -------
    q : (N, 4), NaN rows where any component is NaN
    meta : what was converted, for the metadata (``reference``)

    Raises
    ------
    ArtefactError
        A quaternion whose norm is off 1 by more than :data:`NORM_TOLERANCE`.
    """
    n = len(values)
    fix = np.all(np.isfinite(values), axis=1)
    conv = ref.convention or frame
    out = np.full((n, 4), np.nan)
    meta = {"kind": ref.kind, "columns": labels, "direction": ref.direction,
            "convention": conv, "record_frame": frame, "rows_with_fix": int(fix.sum()),
            "rows_without_fix": int(n - fix.sum())}
    if ref.kind == "quaternion":
        q = values[fix] if ref.order == "scalar_first" else values[fix][:, [3, 0, 1, 2]]
        norm = np.linalg.norm(q, axis=1)
        bad = np.abs(norm - 1.0) > NORM_TOLERANCE
        if bad.any():
            k = int(np.flatnonzero(fix)[int(np.argmax(bad))])
            raise ArtefactError(f"reference quaternion {', '.join(labels)} has norm "
                                f"{norm[int(np.argmax(bad))]:.6g} at {row(k)} ({int(bad.sum())} "
                                f"row(s) off 1 by more than {NORM_TOLERANCE:g}): not a unit "
                                "quaternion; check reference.columns and reference.order")
        meta.update(order=ref.order, norm_max_deviation=float(np.max(np.abs(norm - 1.0)))
                    if len(norm) else 0.0)
        c = dcm_from_quat(q)
    else:
        seq = ref.sequence or default_sequence(conv)
        meta.update(sequence=seq, angle_unit=ref.angle_unit)
        c = euler_dcm(values[fix] * ANGLE_UNITS[ref.angle_unit], seq)
    if ref.direction == "reference_to_body":
        c = np.swapaxes(c, -1, -2)
    if conv != frame:
        src, dst = get_convention(conv), get_convention(frame)
        a = axis_change(src.reference_axes, dst.reference_axes)
        b = axis_change(src.body_axes, dst.body_axes)
        c = a @ c @ b.T
        meta.update(reference_axes_change=a.tolist(), body_axes_change=b.tolist())
    out[fix] = quat_from_dcm(c)
    return out, meta

"""Where the initial attitude of an integration comes from, checked.

Sources (exactly one; the default is level with zero yaw):

- ``truth``: a simulated record's exact attitude at the integration's start (metadata
  ``truth_initial_q`` at the record's start, else the truth column of the row there);
- ``level``: the identity (level, zero yaw) — the default when nothing is given;
- ``reference``: another system's attitude (``ref_q`` columns) at its first fix, carried
  to the start through the gyros (:mod:`sinscli.pipeline.mounting`);
- given angles, a quaternion or a DCM (``--initial-euler-deg``, ``--initial-quaternion``,
  ``--initial-dcm``): the attitude of the **body** (the IMU turned by the mounting, if one
  is given: the IMU's is then ``B₀ Mᵀ``);
- an alignment (``--alignment``, :func:`sinscli.alignment.read_alignment`): the **IMU**'s
  attitude on its static window, which the integration must start in.

Truth, alignment and reference describe the IMU, since that is what they measured.
"""

from __future__ import annotations

import numpy as np

from sinscli.errors import SinsError

#: a given quaternion's norm, or a given DCM's |CᵀC − I|, may be off by this much (typed
#: numbers); it is then normalised
GIVEN_TOLERANCE = 1e-3


def given_attitude(conv: str, euler_deg=None, quaternion=None, dcm=None) -> tuple[np.ndarray, str]:
    """(DCM body → reference, source label) of a given attitude; SinsError naming the option
    for non-finite values, a quaternion that is not unit or a DCM that is not a rotation."""
    from sinscli.attitude import dcm_from_euler, dcm_from_quat, orthonormality_error, orthonormalize

    if euler_deg is not None:
        e = np.asarray(euler_deg, dtype=float)
        if not np.all(np.isfinite(e)):
            raise SinsError("angles must be finite", option="initial_euler_deg")
        return dcm_from_euler(np.radians(e), conv), "--initial-euler-deg"
    if quaternion is not None:
        q = np.asarray(quaternion, dtype=float)
        n = float(np.linalg.norm(q)) if np.all(np.isfinite(q)) else float("nan")
        if not abs(n - 1.0) <= GIVEN_TOLERANCE:
            raise SinsError(f"|q| = {n:.6g}, not a unit quaternion "
                            f"(within {GIVEN_TOLERANCE:g}); give q0 q1 q2 q3, scalar first",
                            option="initial_quaternion")
        return dcm_from_quat(q / n), "--initial-quaternion"
    c = np.asarray(dcm, dtype=float).reshape(3, 3)
    if not np.all(np.isfinite(c)):
        raise SinsError("elements must be finite", option="initial_dcm")
    err = float(orthonormality_error(c))
    if not err <= GIVEN_TOLERANCE or np.linalg.det(c) <= 0:
        raise SinsError(f"not a rotation (|C^T C - I| = {err:.3g}, det "
                        f"{np.linalg.det(c):.6g}); give the 9 elements row by row",
                        option="initial_dcm")
    return orthonormalize(c), "--initial-dcm"


def alignment_attitude(path, conv: str, t_start: float, h: float):
    """The alignment at ``path`` (read and checked) or given as an
    :class:`~sinscli.alignment.Alignment`, refused when its frame is not the record's or
    when the integration does not start on its window."""
    from sinscli.alignment import Alignment, read_alignment

    a = path if isinstance(path, Alignment) else read_alignment(path)
    path = path if not isinstance(path, Alignment) else (a.path or "alignment (in memory)")
    if a.frame != conv:
        raise SinsError(f"the alignment is in frame {a.frame!r}, the record in {conv!r}",
                        file=path)
    w = a.window
    if not (w.t_start_s - 2 * h <= t_start <= w.t_end_s + 2 * h):
        raise SinsError(f"the alignment holds on its static window {w.t_start_s:g}–"
                        f"{w.t_end_s:g} s, but the integration starts at {t_start:g} s "
                        "(integrate from a start on that window, or align there)", file=path)
    return a


def check_alignment_calibration(alignment, calibration: dict | None, where) -> None:
    """Refuse an alignment made on outputs corrected otherwise than the integration's.

    ``calibration`` is the integration's (``{file, digest}`` of ``--calibration``, else the
    calibrated record's own, else None). An alignment levels on the accelerometers and
    measures the gyro bias as the outputs were then: on raw outputs its tilt carries the
    accelerometer bias (bias/g rad) and its bias is the raw one, which a calibrated
    integration would remove twice. Alignments older than the record of it pass
    unchecked."""
    made = alignment.calibration
    if isinstance(made, dict) and made.get("recorded") is False:
        return
    name = alignment.path or "the alignment"
    mine = (calibration or {}).get("digest")
    theirs = (made or {}).get("digest")
    if made is not None and theirs is None and calibration is not None:
        return                  # calibrated, by coefficients not recorded: cannot compare
    if mine == theirs:
        return
    if made is None:
        why = (f"was made on uncorrected outputs, but the integration applies "
               f"{calibration.get('file')}: align with --calibration {calibration.get('file')}"
               " (the attitude was leveled on the raw accelerometers, and its gyro bias is "
               "the raw one)")
    elif calibration is None:
        why = (f"was made on outputs corrected by {made.get('file')}, but {where} is "
               f"integrated uncorrected: give --calibration {made.get('file')}")
    else:
        why = (f"was made on outputs corrected by {made.get('file')} (coefficients "
               f"{theirs}), but the integration applies {calibration.get('file')} "
               f"({mine}): align and integrate with the same calibration")
    raise SinsError(f"the alignment {why}", file=name)

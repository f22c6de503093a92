"""The figures of the chapter-5 checks and of the real recordings, measured on the attitude
tables `sinscli integrate` writes (and, for the truth, the IMU records they came from).

Used by the report items ``ch5_*`` and ``real_*``; every function takes tables as
:func:`sinscli.io.read_table` returns them and gives SI numbers (rad, rad/s, s).
"""

from __future__ import annotations

import numpy as np

from sinscli.report.attitude_figures import (dcms, relative_angle, sinusoid, static_change,
                                             turn_angle)


def truth_at(imu, t: np.ndarray) -> np.ndarray:
    """The exact attitude (K, 3, 3) of a simulated record at instants ``t`` (its rows'
    stamps, or the instant before the first row: metadata ``truth_initial_q``)."""
    from sinscli.attitude import dcm_from_quat
    from sinscli.io.schemas import TRUTH_Q

    ti = imu.data["t"].to_numpy(float)
    t = np.asarray(t, float)
    idx = np.searchsorted(ti, t - 1e-9)
    ok = (idx < len(ti)) & (np.abs(ti[np.minimum(idx, len(ti) - 1)] - t) < 1e-9)
    c = np.empty((len(t), 3, 3))
    c[ok] = dcm_from_quat(imu.data[list(TRUTH_Q)].to_numpy(float)[idx[ok]])
    c[~ok] = dcm_from_quat(np.asarray(imu.meta["truth_initial_q"], float))
    return c


def error_rotvec(att, imu) -> np.ndarray:
    """Rotation vector (K, 3) of ``C T⁻¹`` in reference axes: the attitude error."""
    from sinscli.attitude import rotvec_from_dcm

    t = att.data["t"].to_numpy(float)
    return rotvec_from_dcm(dcms(att.data) @ np.swapaxes(truth_at(imu, t), -1, -2))


def earth_rate_drift(att, imu, latitude: float) -> dict:
    """Slope (rad/s) of the error rotation vector of an inertial-space run on a fixed base,
    beside the Earth rate in reference axes (which it should equal)."""
    from sinscli.earth import earth_rate_reference

    t = att.data["t"].to_numpy(float)
    slope = np.polyfit(t, error_rotvec(att, imu), 1)[0]
    return {"slope_rad_s": slope, "earth_rate_rad_s": earth_rate_reference(latitude,
                                                                          att.meta.get("frame", "enu-rfu"))}


def rotation_turn(att, imu, t0: float, t1: float) -> dict:
    """Angle turned between the updates at ``t0`` and the first at or after ``t1`` (rad),
    the truth's over the same instants, and the angle of the relative rotation's error."""
    t = att.data["t"].to_numpy(float)
    i0, i1 = np.searchsorted(t, t0 - 1e-9), np.searchsorted(t, t1 - 1e-9)
    c = dcms(att.data)
    tr = truth_at(imu, t[[i0, i1]])
    return {"t0": float(t[i0]), "t1": float(t[i1]),
            "turned": relative_angle(c[i0], c[i1]), "true": relative_angle(tr[0], tr[1]),
            "relative_error": relative_angle(c[i0].T @ c[i1], tr[0].T @ tr[1])}


def coning_figures(att, imu, t0: float, t1: float, omega: float, method: str) -> dict:
    """Over ``[t0, t1]``: amplitude at ω of each Euler–Krylov angle, computed and true; the
    yaw error's trend and its formal standard error; the closed-form law's drift for the
    method at μ = ω h (rad/s, for the record's amplitudes ``theta_m``, ``phi_m`` of its
    stand session)."""
    from sinscli.attitude import euler_from_dcm
    from sinscli.drift.laws import small_amplitude_delta
    from sinscli.integrators import get_method

    t = att.data["t"].to_numpy(float)
    sel = (t >= t0) & (t <= t1)
    te = euler_from_dcm(truth_at(imu, t[sel]), att.meta.get("frame", "enu-rfu"))
    out = {}
    for i, name in enumerate(("yaw", "pitch", "roll")):
        out[name] = {"computed": sinusoid(t[sel], att.data[name].to_numpy(float)[sel], omega)["amplitude"],
                     "true": sinusoid(t[sel], te[:, i], omega)["amplitude"]}
    fit = sinusoid(t[sel], att.data["err_yaw"].to_numpy(float)[sel], omega)
    h = float(imu.meta["sample_interval_s"])
    theta = phi = epsilon = None
    for s in (imu.meta.get("config") or {}).get("segments", []):
        if s.get("kind") == "coning":
            theta, phi, epsilon = float(s["theta_m"]), float(s["phi_m"]), float(s["epsilon"])
    if theta is None:
        theta = phi = float(np.radians(1.0))
        epsilon = float(np.pi / 2)
    law = small_amplitude_delta(get_method(method), omega * h, epsilon) * theta * phi * omega
    out.update(trend=fit["trend"], trend_se=fit["trend_se"], law_drift_rad_s=float(law),
               duration_s=float(t[sel][-1] - t[sel][0]), mu=omega * h)
    return out


def section_turn(att) -> dict:
    """A hand turn integrated on its own: the angle turned about its mean axis (signed,
    rad), that axis (body), and the angle between the attitudes at its two ends."""
    c = dcms(att.data)
    angle, axis = turn_angle(c)
    return {"turn": angle, "axis": axis.tolist(), "ends": relative_angle(c[0], c[-1]),
            "t0": float(att.data["t"].iloc[0]), "t1": float(att.data["t"].iloc[-1])}


def vertical_errors(att, imu, up=(0.0, 0.0, 1.0)) -> tuple[np.ndarray, np.ndarray]:
    """At each update: the angle (rad) between the vertical the attitude predicts (``Cᵀ
    up`` in body axes) and the accelerometers' ``f/|f|`` at the same row (meaningful at
    rest only). Returns (t, angle)."""
    from sinscli.attitude import orthonormalize
    from sinscli.io.schemas import ACCEL

    t = att.data["t"].to_numpy(float)
    ti = imu.data["t"].to_numpy(float)
    idx = np.clip(np.searchsorted(ti, t - 1e-9), 0, len(ti) - 1)
    f = imu.data[list(ACCEL)].to_numpy(float)[idx]
    pred = np.einsum("kji,j->ki", orthonormalize(dcms(att.data)), np.asarray(up, float))
    f = f / np.linalg.norm(f, axis=1)[:, None]
    ang = np.arctan2(np.linalg.norm(np.cross(pred, f), axis=1), np.sum(pred * f, axis=1))
    return t, ang


def rest_vertical_error(att, imu, t_from: float, up=(0.0, 0.0, 1.0)) -> float:
    """The vertical the attitude predicts on a rest from ``t_from`` against the
    accelerometers' there, both averaged over the rest (rad)."""
    from sinscli.io.schemas import ACCEL
    from sinscli.report.attitude_figures import vertical_error

    t = att.data["t"].to_numpy(float)
    ti = imu.data["t"].to_numpy(float)
    return vertical_error(dcms(att.data[t >= t_from]),
                          imu.data[list(ACCEL)].to_numpy(float)[ti >= t_from], np.asarray(up, float))


__all__ = ["truth_at", "error_rotvec", "earth_rate_drift", "static_change", "rotation_turn",
           "coning_figures", "section_turn", "vertical_errors", "rest_vertical_error"]

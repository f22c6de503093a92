"""Figures of an attitude history used by the chapter-5 checks and the real recordings:
angles turned, relative attitude between two instants, the vertical against the
accelerometers, oscillation amplitudes, the change over a static stretch.

All take DCMs body → reference (K, 3, 3) or the attitude table's columns, SI in and out.
"""

from __future__ import annotations

import numpy as np


def dcms(df) -> np.ndarray:
    """(K, 3, 3) attitude DCMs from an attitude table's quaternion columns."""
    from sinscli.attitude import dcm_from_quat

    return dcm_from_quat(df[["q0", "q1", "q2", "q3"]].to_numpy(dtype=float))


def relative_angle(c_a: np.ndarray, c_b: np.ndarray) -> float:
    """Rotation angle (rad) of ``c_aᵀ c_b``: how far the attitude moved from a to b."""
    from sinscli.pipeline.mounting import angle_between

    return float(angle_between(c_a, c_b))


def turn_angle(c: np.ndarray) -> tuple[float, np.ndarray]:
    """Angle (rad, signed) turned about the mean axis over a history, and that axis.

    The body-frame rotation vectors of successive updates ``rv(C_kᵀ C_{k+1})`` are summed
    projected on the unit axis of their sum: for a turn about one body axis this is the
    unwrapped angle (one full turn → ±2π), whatever the initial attitude.
    """
    from sinscli.attitude import orthonormalize, rotvec_from_dcm

    o = orthonormalize(c)
    rv = rotvec_from_dcm(np.swapaxes(o[:-1], -1, -2) @ o[1:])
    total = rv.sum(axis=0)
    axis = total / np.linalg.norm(total)
    return float(np.sum(rv @ axis)), axis


def vertical_error(c: np.ndarray, accel: np.ndarray, up: np.ndarray) -> float:
    """Angle (rad) between the vertical the attitude predicts and the accelerometers'.

    Parameters
    ----------
    c : (K, 3, 3) attitudes over a static stretch. accel : (N, 3) specific force there
        (m/s², body axes). up : (3,) unit up vector of the reference frame.

    At rest the specific force points up: ``f/|f|`` should equal ``Cᵀ up``. The mean of
    each over the stretch is compared.
    """
    from sinscli.attitude import orthonormalize

    pred = np.einsum("kji,j->ki", orthonormalize(c), up).mean(axis=0)
    f = np.asarray(accel, float).mean(axis=0)
    a, b = pred / np.linalg.norm(pred), f / np.linalg.norm(f)
    return float(np.arctan2(np.linalg.norm(np.cross(a, b)), a @ b))


def sinusoid(t: np.ndarray, x: np.ndarray, omega: float) -> dict:
    """Least-squares fit ``x ≈ c₀ + c₁ t + A sin(ωt + φ)`` (ω known): amplitude ``A`` (same
    unit as x), the trend ``c₁`` (per s) and its standard error, the residual RMS."""
    t = np.asarray(t, float)
    x = np.asarray(x, float)
    tc = t - t.mean()
    g = np.stack([np.ones_like(t), tc, np.sin(omega * t), np.cos(omega * t)], axis=1)
    coef, *_ = np.linalg.lstsq(g, x, rcond=None)
    r = x - g @ coef
    dof = max(len(t) - 4, 1)
    s2 = float(r @ r) / dof
    cov = s2 * np.linalg.inv(g.T @ g)
    return {"amplitude": float(np.hypot(coef[2], coef[3])), "trend": float(coef[1]),
            "trend_se": float(np.sqrt(cov[1, 1])), "residual_rms": float(np.sqrt(s2))}


def static_change(df, t0: float, t1: float) -> dict:
    """Over [t0, t1] (s): the largest rotation angle from the attitude at t0, and the
    largest change of each Euler–Krylov angle from its value there (rad)."""
    t = df["t"].to_numpy(float)
    sel = np.flatnonzero((t >= t0) & (t <= t1))
    c = dcms(df.iloc[sel])
    from sinscli.pipeline.mounting import angle_between

    ang = angle_between(np.broadcast_to(c[0], c.shape), c)
    out = {"max_angle": float(ang.max()), "final_angle": float(ang[-1]),
           "t_start": float(t[sel[0]]), "t_end": float(t[sel[-1]])}
    for name in ("yaw", "pitch", "roll"):
        v = df[name].to_numpy(float)[sel]
        d = np.angle(np.exp(1j * (v - v[0])))
        out[f"max_{name}_change"] = float(np.abs(d).max())
    return out

"""A constant mounting rotation between the IMU and a body (or another system's frame):
given, or estimated by least squares from a reference attitude; and angle errors.

Convention. ``M`` (3 × 3) maps body axes to IMU axes, ``v_imu = M v_body`` — the body's
attitude relative to the IMU, given as Euler–Krylov angles of the record's convention
(``--mounting-euler-deg``). With ``C(t)`` the IMU's attitude (IMU → reference) the body's is

    B(t) = C(t) M.

Estimation from a reference attitude ``R(t)`` (the ``ref_q`` columns: the other system's
body → the record's reference frame) over a window of update instants ``t_k``:

- **absolute** (the IMU's initial attitude is known from elsewhere — truth, an alignment,
  given angles): minimise ``Σ_k ‖C_k M − R_k‖²_F``. Since ``‖C M‖`` is constant this is
  the orthogonal Procrustes problem ``max tr(Mᵀ Σ C_kᵀ R_k)``, solved by the nearest
  rotation to ``S = Σ_k C_kᵀ R_k`` (SVD, det +1; Schönemann 1966; Markley 1988);
- **relative** (the IMU starts from the reference's own attitude, so its initial attitude
  itself depends on ``M``): with ``Δ(t)`` the gyros' rotation since the start and the
  reference frame turning at ``E(t)`` (identity, or the Earth's turn for the geographic
  frame), ``R(t) = E(t) C₀ Δ(t) M`` and, from an anchor ``a`` with ``C₀ = E_aᵀ R_a Mᵀ Δ_aᵀ``,

      G_k ≡ R_aᵀ E_a E_kᵀ R_k = Mᵀ (Δ_aᵀ Δ_k) M,

  a conjugation, so the rotation vectors obey ``rv(G_k) = Mᵀ rv(Δ_aᵀ Δ_k)`` (the
  "AX = XB" hand–eye relation; Park & Martin 1994). ``Mᵀ`` is the rotation taking the
  IMU's rotation vectors to the reference's in the least-squares sense: Wahba's problem,
  the nearest rotation to ``Σ_k b_k a_kᵀ``. It is observable only when the window turns
  about two axes at least (a single axis leaves a rotation about it free): the second
  singular value of that sum is checked.
"""

from __future__ import annotations

import numpy as np

from sinscli.errors import SinsError

#: the second singular value of the relative problem's sum, over the first, below which
#: the rotations of the window are called single-axis (mounting not observable)
MIN_SECOND_SINGULAR = 1e-3


def nearest_rotation(s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(R, singular values) with ``R = argmax tr(Rᵀ S)`` over rotations (det +1)."""
    u, sv, vt = np.linalg.svd(np.asarray(s, dtype=float))
    d = np.sign(np.linalg.det(u @ vt)) or 1.0
    return u @ np.diag([1.0, 1.0, d]) @ vt, sv


def angle_between(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Rotation angle (rad, [0, π]) of ``aᵀ b`` for DCMs (..., 3, 3), via the quaternion
    (``2 atan2(|v|, |s|)``: accurate near 0 and π)."""
    from sinscli.attitude import orthonormalize, quat_from_dcm

    rel = np.swapaxes(orthonormalize(a), -1, -2) @ orthonormalize(b)
    q = quat_from_dcm(rel)
    return 2.0 * np.arctan2(np.linalg.norm(q[..., 1:], axis=-1), np.abs(q[..., 0]))


def estimate_absolute(c_imu: np.ndarray, c_ref: np.ndarray) -> dict:
    """Mounting from IMU and reference attitudes at the same instants.

    Parameters
    ----------
    c_imu, c_ref : (K, 3, 3), IMU → reference and other body → reference.

    Returns
    -------
    dict : ``dcm`` (3, 3) M, ``residual_rms_rad`` (RMS over the window of the angle between
        ``C_k M`` and ``R_k``), ``samples`` K, ``method`` ``absolute``.
    """
    from sinscli.attitude import orthonormalize

    c = orthonormalize(c_imu)
    s = np.einsum("kji,kjl->il", c, c_ref)                 # Σ C_kᵀ R_k
    m, _ = nearest_rotation(s)
    res = angle_between(c @ m, c_ref)
    return {"dcm": m, "residual_rms_rad": float(np.sqrt(np.mean(res ** 2))),
            "samples": int(len(c)), "method": "absolute (orthogonal Procrustes of C_k M = R_k)"}


def estimate_relative(delta: np.ndarray, g: np.ndarray, where: str = "window") -> dict:
    """Mounting from the gyros' rotations and the reference's over the same spans.

    Parameters
    ----------
    delta : (K, 3, 3) ``Δ_aᵀ Δ_k``, the IMU's rotation from the anchor to ``t_k``.
    g : (K, 3, 3) ``G_k``, the reference's rotation over the same span (module docstring).
    where : what the window is, for messages.

    Returns
    -------
    dict : ``dcm`` M, ``residual_rms_rad`` (RMS of ``|rv(G_k) − Mᵀ rv(Δ_aᵀ Δ_k)|``),
        ``singular_values`` of the sum, ``samples``, ``method`` ``relative``.

    Raises
    ------
    SinsError
        Fewer than two instants, or rotations about a single axis (not observable).
    """
    from sinscli.attitude import orthonormalize, rotvec_from_dcm

    a = rotvec_from_dcm(orthonormalize(delta))
    b = rotvec_from_dcm(orthonormalize(g))
    # a rotation vector near π flips its axis between samples: use the spans below 170°
    keep = (np.linalg.norm(a, axis=1) < np.radians(170)) & (np.linalg.norm(b, axis=1) < np.radians(170))
    a, b = a[keep], b[keep]
    if len(a) < 2:
        raise SinsError(f"{where}: {len(a)} usable instant(s) with a reference fix; the "
                        "mounting needs the reference over a stretch of motion")
    s = b.T @ a                                             # Σ b_k a_kᵀ
    mt, sv = nearest_rotation(s)
    ratio = float(sv[1] / sv[0]) if sv[0] > 0 else 0.0
    if not ratio >= MIN_SECOND_SINGULAR:
        turn = float(np.degrees(np.max(np.linalg.norm(a, axis=1))))
        raise SinsError(f"{where}: the IMU turns about one axis only there (largest turn "
                        f"{turn:.3g}°, second/first singular value {ratio:.3g} < "
                        f"{MIN_SECOND_SINGULAR:g}): a mounting rotation is not observable; "
                        "choose a window with turns about two axes")
    resid = b - a @ mt.T
    return {"dcm": mt.T, "residual_rms_rad": float(np.sqrt(np.mean(np.sum(resid ** 2, axis=1)))),
            "singular_values": [float(v) for v in sv], "samples": int(len(a)),
            "method": "relative (Wahba / hand-eye: rv(G_k) = M^T rv(Δ_a^T Δ_k))"}


def describe(m: np.ndarray, conv: str) -> dict:
    """Euler angles (deg), quaternion and rotation angle (deg) of a mounting DCM."""
    from sinscli.attitude import euler_from_dcm, quat_canonical, quat_from_dcm

    e = np.degrees(euler_from_dcm(m, conv))
    q = quat_canonical(quat_from_dcm(m))
    return {"euler_deg": [float(v) + 0.0 for v in e], "q": [float(v) for v in q],
            "dcm": np.asarray(m, float).tolist(),
            "angle_deg": float(np.degrees(2 * np.arctan2(np.linalg.norm(q[1:]), abs(q[0]))))}

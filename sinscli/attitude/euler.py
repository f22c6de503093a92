"""Euler-Krylov (Tait-Bryan) angles <-> DCM for any convention.

The code is generic over ``Convention.sequence == (i, j, k)`` (three distinct
axes), ``C = R_i(a) @ R_j(b) @ R_k(c)`` with ``a, b, c = yaw, pitch, roll``; see
:mod:`sinscli.attitude.conventions`. With parity ``e = +1`` for a cyclic
``(i, j, k)`` and ``-1`` otherwise, row ``i`` of ``C`` does not depend on ``a``:
``C[i, k] = e sin b``, ``C[i, i] = cos b cos c``, ``C[i, j] = -e cos b sin c``.
"""

from __future__ import annotations

import numpy as np

from .conventions import Convention, get_convention
from .rotations import _last, elementary_dcm

__all__ = ["dcm_from_euler", "euler_from_dcm", "yaw_from_elements"]

# cos(pitch) at or below which yaw and roll are taken as not separable. Roll then
# becomes 0 (it would be rounding noise); forcing it costs at most ~pi * this in the DCM.
_GIMBAL_LOCK_COS = 8 * np.finfo(float).eps


def _wrap(x: np.ndarray) -> np.ndarray:
    """Map atan2's -pi to +pi so angles lie in (-pi, pi]."""
    return np.where(x <= -np.pi, x + 2 * np.pi, x)


def dcm_from_euler(angles, convention: str | Convention = "enu-rfu") -> np.ndarray:
    """DCM from Euler-Krylov angles.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        ``[yaw, pitch, roll]``, rad (any values; no range is required).
    convention : str or Convention
        E.g. ``"enu-rfu"`` (``C = R_z(yaw) R_x(pitch) R_y(roll)``) or ``"ned-frd"``
        (``C = R_z(yaw) R_y(pitch) R_x(roll)``).

    Returns
    -------
    ndarray, shape (..., 3, 3)
        Body-to-reference DCM, ``v_ref = C @ v_body``.
    """
    i, j, k = get_convention(convention).sequence
    angles = _last(angles, (3,), "angles")
    return (
        elementary_dcm(i, angles[..., 0])
        @ elementary_dcm(j, angles[..., 1])
        @ elementary_dcm(k, angles[..., 2])
    )


def euler_from_dcm(c, convention: str | Convention = "enu-rfu") -> np.ndarray:
    """Euler-Krylov angles from a DCM.

    Pitch is ``atan2(e C[i, k], hypot(C[i, i], C[i, j]))``, accurate up to and at
    +-90 deg (unlike ``arcsin``). Roll is ``atan2(-e C[i, j], C[i, i])``. Yaw is
    then taken from the residual ``C R_k(-roll) R_j(-pitch) = R_i(yaw)``, which
    uses only O(1) elements, so the angles reproduce the DCM to rounding even
    where roll itself is ill-determined.

    Gimbal lock: when ``cos(pitch) <= 8 eps`` (about 1.8e-15) yaw and roll are not
    separable; roll is set to 0 and all of the remaining rotation is put in yaw.
    (At pitch = +90 deg yaw then equals ``yaw + e roll`` of the original angles,
    at -90 deg ``yaw - e roll``, with ``e = +1`` for enu-rfu and ``-1`` for ned-frd.)
    Near, but not at, lock the returned yaw and roll may differ from the angles
    that built ``C`` by up to ~eps/cos(pitch), while ``dcm_from_euler`` of them
    still equals ``C``.

    Parameters
    ----------
    c : array_like, shape (..., 3, 3)
        Body-to-reference DCM (assumed orthonormal).
    convention : str or Convention

    Returns
    -------
    ndarray, shape (..., 3)
        ``[yaw, pitch, roll]``, rad; pitch in ``[-pi/2, pi/2]``, yaw and roll in
        ``(-pi, pi]``.
    """
    i, j, k = get_convention(convention).sequence
    e = 1.0 if j == (i + 1) % 3 else -1.0
    c = _last(c, (3, 3), "c")
    roll_cos, roll_sin = c[..., i, i], -e * c[..., i, j]
    cos_pitch = np.hypot(roll_cos, roll_sin)
    pitch = np.arctan2(e * c[..., i, k], cos_pitch)
    roll = np.where(cos_pitch <= _GIMBAL_LOCK_COS, 0.0, np.arctan2(roll_sin, roll_cos))
    m = c @ elementary_dcm(k, -roll) @ elementary_dcm(j, -pitch)
    p, q = (i + 1) % 3, (i + 2) % 3
    yaw = np.arctan2(m[..., q, p] - m[..., p, q], m[..., p, p] + m[..., q, q])
    return np.stack([_wrap(yaw), pitch, _wrap(roll)], axis=-1)


def yaw_from_elements(c: np.ndarray, convention: str = "enu-rfu") -> np.ndarray:
    """Yaw (rad) from DCM elements, also for a DCM that is not orthonormal.

    For the sequence (i, j, k) the yaw axis is e_i and C e_k is, at zero yaw, in the plane
    of e_j and e_k with no e_j… component out of it; yaw is the angle of C e_k's
    projection on the plane ⊥ e_i, from e_k, right-handed about e_i:
    ψ = atan2(e_i·(e_k × C e_k), e_k·C e_k). For enu-rfu (z→x→y) this is the classic
    ψ = atan2(−C₀₁, C₁₁). Poisson methods' DCMs lose orthonormality; reading their yaw
    from elements (as an on-board program would) keeps that error visible.
    """
    conv = get_convention(convention)
    i, _, k = conv.sequence
    c = np.asarray(c)
    # e_i·(e_k × C e_k) = ±C[j, k] with j the third axis, the sign that of the
    # permutation (k, j, i) (read off the cross product of the basis vectors)
    j = 3 - i - k
    sign = np.cross(np.eye(3)[k], np.eye(3)[j])[i]
    return np.arctan2(sign * c[..., j, k], c[..., k, k])

"""Leveling and gyrocompassing on a static window (analytic coarse alignment).

On a fixed base the mean specific force in body axes is ``f_b = C^T f_r`` with
``f_r = g u`` (``u`` the local up, pointing away from the Earth), and the mean gyro rate
``w_b = C^T W_r`` with ``W_r = Omega (cos L n + sin L u)`` (``n`` north). Two
non-parallel vectors known in both frames fix ``C`` (the TRIAD construction; Titterton &
Weston, *Strapdown Inertial Navigation Technology*, 2nd ed., §10.2.1 "alignment on a
stationary platform"; Savage, *Strapdown Analytics*, §6.1)::

    r1 = u,          r2 = (u x W_r) / |u x W_r| = east,      r3 = r1 x r2 = north
    b1 = f_b / |f_b|, b2 = (f_b x w_b) / |f_b x w_b|,          b3 = b1 x b2
    C  = [r1 r2 r3] [b1 b2 b3]^T

The accelerometers alone fix ``b1`` (leveling: pitch and roll); the gyros' component
perpendicular to it fixes the rotation about the vertical (gyrocompassing: heading). With
``u x W_r = Omega cos L e``, the heading rests on the horizontal Earth rate alone, which is
why it degrades as ``1 / cos L`` and fails at a pole.

For the ``enu-rfu`` convention (``C = R_z(psi) R_x(theta) R_y(gamma)``) leveling is the
closed form ``theta = atan2(f_y, hypot(f_x, f_z))``, ``gamma = atan2(-f_x, f_z)`` (from
``f_b = g (-sin gamma cos theta, sin theta, cos gamma cos theta)``); :func:`level` is
generic over the conventions, whose yaw axis is the vertical.
"""

from __future__ import annotations

import numpy as np

from sinscli.attitude import dcm_from_euler, euler_from_dcm, get_convention


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def local_axes(convention: str = "enu-rfu") -> np.ndarray:
    """Rows: the unit vectors east, north, up in the convention's reference axes, (3, 3);
    ``P @ v_ref`` is ``v`` in ENU components."""
    conv = get_convention(convention)
    north = np.eye(3)[conv.north_axis]
    up = conv.up_sign * np.eye(3)[conv.up_axis]
    return np.stack([np.cross(north, up), north, up])


def _check_yaw_vertical(convention: str) -> None:
    conv = get_convention(convention)
    if conv.sequence[0] != conv.up_axis:
        raise ValueError(f"convention {conv.name!r}: yaw is not about the vertical")


def _triad(r1, r2, b1, b2) -> np.ndarray:
    r = np.stack([r1, r2, np.cross(r1, r2)], axis=1)
    b = np.stack([b1, b2, np.cross(b1, b2)], axis=1)
    return r @ b.T


def level(f_body: np.ndarray, convention: str = "enu-rfu", yaw: float = 0.0) -> np.ndarray:
    """DCM body -> reference with pitch and roll from the mean specific force and the given
    yaw (rad) of the convention.

    Parameters
    ----------
    f_body : (3,) mean specific force, body axes (m/s^2; only its direction is used).
    convention : name of the frame convention.
    yaw : yaw angle (rad) about the vertical.

    Returns
    -------
    ndarray, (3, 3)
    """
    _check_yaw_vertical(convention)
    axes = local_axes(convention)
    b1 = _unit(np.asarray(f_body, float))
    aux = np.eye(3)[int(np.argmin(np.abs(b1)))]
    b2 = _unit(np.cross(b1, aux))
    c = _triad(axes[2], _unit(np.cross(axes[2], axes[1])), b1, b2)
    angles = euler_from_dcm(c, convention)
    angles[0] = yaw
    return dcm_from_euler(angles, convention)


def gyrocompass(f_body: np.ndarray, w_body: np.ndarray, latitude: float,
                convention: str = "enu-rfu") -> np.ndarray:
    """DCM body -> reference by leveling and gyrocompassing (TRIAD, the specific force
    exact, the gyros' horizontal part giving north).

    Parameters
    ----------
    f_body : (3,) mean specific force, body axes (m/s^2).
    w_body : (3,) mean gyro rate, body axes (rad/s), Earth rate (and bias) included.
    latitude : rad; |latitude| < pi/2 (the caller checks the conditioning).

    Returns
    -------
    ndarray, (3, 3)
    """
    _check_yaw_vertical(convention)
    from sinscli.earth import earth_rate_reference

    axes = local_axes(convention)
    w_ref = earth_rate_reference(latitude, convention)
    b1 = _unit(np.asarray(f_body, float))
    return _triad(axes[2], _unit(np.cross(axes[2], w_ref)), b1,
                  _unit(np.cross(b1, np.asarray(w_body, float))))


def yaw_from_heading(heading: float, convention: str = "enu-rfu") -> float:
    """The convention's yaw (rad) for a compass heading (rad, clockwise from north seen
    from above, the direction of the body's forward axis at zero pitch): yaw is
    right-handed about the reference's vertical axis, so ``yaw = -up_sign * heading``
    (``enu-rfu``: ``psi = -H``; ``ned-frd``: ``psi = H``)."""
    conv = get_convention(convention)
    return float(np.angle(np.exp(-1j * conv.up_sign * heading)))


def heading_from_yaw(yaw: float, convention: str = "enu-rfu") -> float:
    """Compass heading (rad, in [0, 2 pi)) of the convention's yaw."""
    conv = get_convention(convention)
    return float(np.mod(-conv.up_sign * yaw, 2 * np.pi))

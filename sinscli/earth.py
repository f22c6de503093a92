"""WGS-84 Earth model: rotation rate and normal gravity in the local reference frame.

Source: NIMA TR8350.2, "Department of Defense World Geodetic System 1984", 3rd ed.
(2000), Tables 3.1-3.4 and eqs. 4-1 and 4-3. Latitudes are geodetic, in rad;
heights are above the ellipsoid, in m. "Gravity" here is normal gravity
(gravitation plus centrifugal), pointing down along the ellipsoid normal; the
deflection of the vertical is neglected. Frame axes come from the convention
data (:mod:`sinscli.attitude.conventions`), never from the convention's name.
"""

from __future__ import annotations

import numpy as np

from .attitude.conventions import Convention, get_convention
from .units import STANDARD_GRAVITY_M_S2  # standard gravity g_n: a unit, defined there

__all__ = [
    "STANDARD_GRAVITY_M_S2",
    "EARTH_RATE_RAD_S",
    "WGS84_A_M",
    "WGS84_F",
    "WGS84_B_M",
    "WGS84_E2",
    "WGS84_GM_M3_S2",
    "WGS84_M",
    "WGS84_GAMMA_E_M_S2",
    "WGS84_GAMMA_P_M_S2",
    "WGS84_K",
    "normal_gravity",
    "earth_rate_reference",
    "gravity_reference",
    "specific_force_at_rest_reference",
]

EARTH_RATE_RAD_S = 7.292115e-5
"""Earth rotation rate, rad/s (WGS-84, IERS conventional value)."""
WGS84_A_M = 6378137.0
"""Semi-major axis, m."""
WGS84_F = 1.0 / 298.257223563
"""Flattening, dimensionless."""
WGS84_B_M = WGS84_A_M * (1.0 - WGS84_F)
"""Semi-minor axis, m (6356752.3142)."""
WGS84_E2 = WGS84_F * (2.0 - WGS84_F)
"""First eccentricity squared, dimensionless (6.69437999014e-3)."""
WGS84_GM_M3_S2 = 3.986004418e14
"""Geocentric gravitational constant, m^3/s^2."""
WGS84_M = EARTH_RATE_RAD_S**2 * WGS84_A_M**2 * WGS84_B_M / WGS84_GM_M3_S2
"""m = omega^2 a^2 b / GM, dimensionless (0.00344978650684)."""
WGS84_GAMMA_E_M_S2 = 9.7803253359
"""Normal gravity at the equator, m/s^2."""
WGS84_GAMMA_P_M_S2 = 9.8321849378
"""Normal gravity at the poles, m/s^2."""
WGS84_K = WGS84_B_M * WGS84_GAMMA_P_M_S2 / (WGS84_A_M * WGS84_GAMMA_E_M_S2) - 1.0
"""Somigliana's constant k = b gamma_p / (a gamma_e) - 1, dimensionless (0.00193185265241)."""


def _latitude(lat_rad) -> np.ndarray:
    lat = np.asarray(lat_rad, dtype=float)
    ok = np.abs(lat) <= 0.5 * np.pi  # False for NaN too
    if not np.all(ok):
        bad = float(np.ravel(lat)[~np.ravel(ok)][0])
        raise ValueError(f"lat_rad must be a latitude in [-pi/2, pi/2] rad, got {bad!r}")
    return lat


def normal_gravity(lat_rad, height_m=0.0) -> np.ndarray:
    """WGS-84 normal gravity magnitude, m/s^2.

    Somigliana's closed formula on the ellipsoid (TR8350.2 eq. 4-1),
    ``g0 = g_e (1 + k sin^2 lat) / sqrt(1 - e^2 sin^2 lat)``, times the
    second-order height correction (eq. 4-3),
    ``1 - 2/a (1 + f + m - 2 f sin^2 lat) h + 3 h^2 / a^2``, meant for heights
    near the surface (up to a few tens of km).

    Parameters
    ----------
    lat_rad : array_like, shape (...)
        Geodetic latitude, rad, in ``[-pi/2, pi/2]``.
    height_m : array_like, shape (...), optional
        Height above the ellipsoid, m. Broadcast against ``lat_rad``.

    Returns
    -------
    ndarray, shape (...)
        Normal gravity, m/s^2.

    Raises
    ------
    ValueError
        If a latitude is outside ``[-pi/2, pi/2]`` or NaN.
    """
    s2 = np.sin(_latitude(lat_rad)) ** 2
    h = np.asarray(height_m, dtype=float)
    g0 = WGS84_GAMMA_E_M_S2 * (1.0 + WGS84_K * s2) / np.sqrt(1.0 - WGS84_E2 * s2)
    linear = 2.0 / WGS84_A_M * (1.0 + WGS84_F + WGS84_M - 2.0 * WGS84_F * s2)
    return g0 * (1.0 - linear * h + 3.0 * h**2 / WGS84_A_M**2)


def _axis_vector(values: np.ndarray, axis: int) -> np.ndarray:
    out = np.zeros(values.shape + (3,))
    out[..., axis] = values
    return out


def earth_rate_reference(lat_rad, convention: str | Convention = "enu-rfu") -> np.ndarray:
    """Earth rotation rate vector in the local reference frame, rad/s.

    ``Omega (cos(lat) north + sin(lat) up)``: ENU gives
    ``[0, Omega cos lat, Omega sin lat]``, NED ``[Omega cos lat, 0, -Omega sin lat]``.

    Parameters
    ----------
    lat_rad : array_like, shape (...)
        Geodetic latitude, rad, in ``[-pi/2, pi/2]``.
    convention : str or Convention
        Supplies the north axis, up axis and up sign.

    Returns
    -------
    ndarray, shape (..., 3)
        Earth rate, rad/s, reference axes.

    Raises
    ------
    ValueError
        For a latitude outside ``[-pi/2, pi/2]`` or an unknown convention.
    """
    conv = get_convention(convention)
    lat = _latitude(lat_rad)
    north = _axis_vector(EARTH_RATE_RAD_S * np.cos(lat), conv.north_axis)
    up = _axis_vector(conv.up_sign * EARTH_RATE_RAD_S * np.sin(lat), conv.up_axis)
    return north + up


def gravity_reference(lat_rad, height_m=0.0, convention: str | Convention = "enu-rfu") -> np.ndarray:
    """Normal gravity vector (pointing down) in the local reference frame, m/s^2.

    Parameters
    ----------
    lat_rad : array_like, shape (...)
        Geodetic latitude, rad, in ``[-pi/2, pi/2]``.
    height_m : array_like, shape (...), optional
        Height above the ellipsoid, m.
    convention : str or Convention

    Returns
    -------
    ndarray, shape (..., 3)
        ``[0, 0, -g]`` in ENU, ``[0, 0, +g]`` in NED, m/s^2.
    """
    conv = get_convention(convention)
    return _axis_vector(-conv.up_sign * normal_gravity(lat_rad, height_m), conv.up_axis)


def specific_force_at_rest_reference(
    lat_rad, height_m=0.0, convention: str | Convention = "enu-rfu"
) -> np.ndarray:
    """Specific force sensed by a static accelerometer triad, reference frame, m/s^2.

    Equal to ``-gravity_reference(...)``: magnitude ``normal_gravity``, pointing up.

    Parameters
    ----------
    lat_rad : array_like, shape (...)
        Geodetic latitude, rad, in ``[-pi/2, pi/2]``.
    height_m : array_like, shape (...), optional
        Height above the ellipsoid, m.
    convention : str or Convention

    Returns
    -------
    ndarray, shape (..., 3)
        m/s^2, reference axes.
    """
    return -gravity_reference(lat_rad, height_m, convention)

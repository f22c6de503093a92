"""Tests for sinscli.earth against published WGS-84 / GRS80 values."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sinscli import earth
from sinscli.attitude import CONVENTIONS, get_convention
from sinscli.earth import (
    EARTH_RATE_RAD_S,
    earth_rate_reference,
    gravity_reference,
    normal_gravity,
    specific_force_at_rest_reference,
)

# Local settings, not a global profile: other test modules keep their own.
thorough = settings(deadline=None, max_examples=200)

latitudes = st.one_of(
    st.floats(-np.pi / 2, np.pi / 2, allow_nan=False), st.sampled_from([0.0, np.pi / 2, -np.pi / 2, 1e-9])
)


# ---------------------------------------------------------------- constants
def test_constants_match_tr8350_2():
    assert EARTH_RATE_RAD_S == 7.292115e-5
    assert earth.WGS84_A_M == 6378137.0
    assert 1.0 / earth.WGS84_F == pytest.approx(298.257223563, rel=1e-15)
    assert earth.WGS84_B_M == pytest.approx(6356752.3142, abs=1e-4)
    assert earth.WGS84_E2 == pytest.approx(6.69437999014e-3, abs=1e-14)
    assert earth.WGS84_M == pytest.approx(0.00344978650684, abs=1e-14)
    assert earth.WGS84_K == pytest.approx(0.00193185265241, abs=1e-11)  # published k is rounded


# ---------------------------------------------------------------- normal gravity
def somigliana_published(lat):
    """Independent Somigliana evaluation from the TR8350.2 published derived constants."""
    s2 = np.sin(lat) ** 2
    return 9.7803253359 * (1 + 0.00193185265241 * s2) / np.sqrt(1 - 6.69437999014e-3 * s2)


def test_normal_gravity_equator_and_poles():
    assert normal_gravity(0.0) == pytest.approx(9.7803253359, abs=1e-12)
    np.testing.assert_allclose(normal_gravity([np.pi / 2, -np.pi / 2]), 9.8321849378, atol=1e-9)


def test_normal_gravity_at_45_deg():
    g45 = normal_gravity(np.deg2rad(45.0))
    assert g45 == pytest.approx(somigliana_published(np.deg2rad(45.0)), abs=1e-9)
    assert g45 == pytest.approx(9.8061977, abs=1e-7)


@thorough
@given(latitudes)
def test_normal_gravity_is_somigliana(lat):
    assert normal_gravity(lat) == pytest.approx(somigliana_published(lat), abs=1e-9)


@pytest.mark.parametrize("lat_deg", [0.0, 30.0, 45.0, 60.0, 90.0])
def test_normal_gravity_agrees_with_international_gravity_formula_1980(lat_deg):
    lat = np.deg2rad(lat_deg)
    # GRS80 series; it differs from WGS-84 Somigliana by ~1.5e-6 m/s^2 (gamma_e differs).
    igf = 9.780327 * (1 + 0.0053024 * np.sin(lat) ** 2 - 0.0000058 * np.sin(2 * lat) ** 2)
    assert normal_gravity(lat) == pytest.approx(igf, abs=1e-5)


@pytest.mark.parametrize("lat_deg", [0.0, 45.0, 90.0])
def test_free_air_gradient(lat_deg):
    lat = np.deg2rad(lat_deg)
    gradient = (normal_gravity(lat, 10.0) - normal_gravity(lat, 0.0)) / 10.0
    assert gradient == pytest.approx(-3.086e-6, abs=3e-9)


def test_height_correction_second_order_term():
    lat, h = 0.3, 8000.0
    s2 = np.sin(lat) ** 2
    a, f, m = 6378137.0, 1 / 298.257223563, 0.00344978650684
    expected = somigliana_published(lat) * (1 - 2 / a * (1 + f + m - 2 * f * s2) * h + 3 * h**2 / a**2)
    assert normal_gravity(lat, h) == pytest.approx(expected, abs=1e-9)


def test_normal_gravity_broadcasts_and_is_symmetric():
    lat = np.linspace(-np.pi / 2, np.pi / 2, 7)[:, None]
    h = np.array([0.0, 100.0, 1000.0])
    g = normal_gravity(lat, h)
    assert g.shape == (7, 3)
    np.testing.assert_allclose(g, g[::-1], rtol=1e-15)
    assert np.all(np.diff(g, axis=1) < 0)


# ---------------------------------------------------------------- Earth rate and gravity vectors
@pytest.mark.parametrize("name", sorted(CONVENTIONS))
@thorough
@given(lat=latitudes)
def test_earth_rate_projections(name, lat):
    conv = get_convention(name)
    w = earth_rate_reference(lat, name)
    assert np.linalg.norm(w) == pytest.approx(EARTH_RATE_RAD_S, rel=1e-15)
    assert w[conv.north_axis] == pytest.approx(EARTH_RATE_RAD_S * np.cos(lat), abs=1e-20)
    assert np.hypot(*np.delete(w, conv.up_axis)) == pytest.approx(EARTH_RATE_RAD_S * np.cos(lat), abs=1e-20)


def test_earth_rate_explicit_components():
    lat = np.deg2rad(55.75)
    c, s = EARTH_RATE_RAD_S * np.cos(lat), EARTH_RATE_RAD_S * np.sin(lat)
    np.testing.assert_allclose(earth_rate_reference(lat), [0.0, c, s], atol=1e-20)
    np.testing.assert_allclose(earth_rate_reference(lat, "ned-frd"), [c, 0.0, -s], atol=1e-20)
    assert earth_rate_reference(np.zeros((4, 2))).shape == (4, 2, 3)


def test_gravity_points_down_and_specific_force_up():
    lat, h = np.array([0.2, -1.0]), 250.0
    g = normal_gravity(lat, h)
    enu = gravity_reference(lat, h)
    ned = gravity_reference(lat, h, convention="ned-frd")
    np.testing.assert_allclose(enu, np.stack([0 * g, 0 * g, -g], axis=-1))
    np.testing.assert_allclose(ned, np.stack([0 * g, 0 * g, g], axis=-1))
    np.testing.assert_array_equal(specific_force_at_rest_reference(lat, h), -enu)
    np.testing.assert_array_equal(specific_force_at_rest_reference(lat, h, "ned-frd"), -ned)


def test_enu_and_ned_vectors_are_the_same_physical_vectors():
    enu_to_ned = np.array([[0, 1, 0], [1, 0, 0], [0, 0, -1]])
    lat = np.linspace(-1.5, 1.5, 5)
    np.testing.assert_allclose(earth_rate_reference(lat) @ enu_to_ned.T, earth_rate_reference(lat, "ned-frd"))
    np.testing.assert_allclose(gravity_reference(lat) @ enu_to_ned.T, gravity_reference(lat, 0.0, "ned-frd"))


# ---------------------------------------------------------------- errors
@pytest.mark.parametrize(
    "func", [normal_gravity, earth_rate_reference, gravity_reference, specific_force_at_rest_reference]
)
@pytest.mark.parametrize("bad", [1.6, -np.pi / 2 - 1e-12, [0.0, 2.0], np.nan])
def test_bad_latitude_raises_naming_argument(func, bad):
    with pytest.raises(ValueError, match="lat_rad"):
        func(bad)


def test_unknown_convention_raises():
    with pytest.raises(ValueError, match="known conventions"):
        earth_rate_reference(0.1, "enu-flu")


def test_standard_gravity_is_the_defined_constant():
    """g_n = 9.80665 m/s^2 exactly (3rd CGPM, 1901): the unit "g" of sensor data, and the
    one the CSV import converts g and mg with."""
    from sinscli.units import CSV_ACCEL_UNITS

    assert earth.STANDARD_GRAVITY_M_S2 == 9.80665
    assert CSV_ACCEL_UNITS["g"] == ("specific_force", earth.STANDARD_GRAVITY_M_S2)

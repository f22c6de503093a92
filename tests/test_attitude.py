"""Tests for sinscli.attitude: round trips, singular angles and scipy as the independent reference."""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from sinscli.attitude import (
    CONVENTIONS,
    Convention,
    dcm_from_euler,
    dcm_from_quat,
    dcm_from_rotvec,
    elementary_dcm,
    euler_from_dcm,
    get_convention,
    orthonormality_error,
    orthonormalize,
    quat_canonical,
    quat_conjugate,
    quat_from_dcm,
    quat_from_rotvec,
    quat_multiply,
    quat_normalize,
    rotvec_from_dcm,
    rotvec_from_quat,
    skew,
    unskew,
)

PI = np.pi
HALF_PI = 0.5 * np.pi
SCIPY_SEQ = {"enu-rfu": "ZXY", "ned-frd": "ZYX"}
DCM_ATOL = 1e-13

# Local settings, not a global profile: other test modules keep their own.
thorough = settings(deadline=None, max_examples=200)

# ---------------------------------------------------------------- strategies
finite = dict(allow_nan=False, allow_infinity=False)

unit_vectors = st.one_of(
    st.tuples(*[st.floats(-1.0, 1.0, **finite)] * 3)
    .map(np.array)
    .filter(lambda v: np.linalg.norm(v) > 1e-3)
    .map(lambda v: v / np.linalg.norm(v)),
    st.sampled_from([np.eye(3)[i] * s for i in range(3) for s in (1.0, -1.0)]),
)
SPECIAL_ANGLES = [0.0, 1e-12, 1e-9, 1e-6, HALF_PI, PI - 1e-6, PI - 1e-9, PI]
angles_0_pi = st.one_of(
    st.floats(0.0, PI, **finite),
    st.sampled_from(SPECIAL_ANGLES),
    st.floats(0.0, 1e-6, **finite),
    st.floats(PI - 1e-6, PI, **finite),
)
rotvecs = st.builds(lambda n, t: t * n, unit_vectors, angles_0_pi)
signs = st.sampled_from([1.0, -1.0])
quats = st.builds(lambda rv, s: s * quat_from_rotvec(rv), rotvecs, signs)

free_angle = st.one_of(st.floats(-PI, PI, **finite), st.sampled_from([0.0, 1e-9, -1e-9, PI, -PI, PI - 1e-9]))
LOCK_PITCHES = [s * (HALF_PI + d) for s in (1.0, -1.0) for d in (0.0, 1e-9, -1e-9, 1e-12, -1e-12)]
pitch = st.one_of(st.floats(-HALF_PI, HALF_PI, **finite), st.sampled_from(LOCK_PITCHES + [0.0, 1e-9]))
euler_angles = st.builds(lambda a, b, c: np.array([a, b, c]), free_angle, pitch, free_angle)
conventions = st.sampled_from(sorted(CONVENTIONS))


def random_rotations(n: int, seed: int = 0) -> np.ndarray:
    return Rotation.random(n, random_state=seed).as_matrix()


def assert_same_quat(p, q, atol=1e-14):
    """Quaternions represent the same rotation: equal up to sign."""
    p, q = np.asarray(p), np.asarray(q)
    err = min(np.max(np.abs(p - q)), np.max(np.abs(p + q)))
    assert err <= atol, (p, q)


def angle_diff(a, b):
    return np.abs(np.angle(np.exp(1j * (np.asarray(a) - np.asarray(b)))))


# ---------------------------------------------------------------- skew, elementary rotations
@thorough
@given(unit_vectors, unit_vectors)
def test_skew_is_cross_product_and_unskew_inverts(a, b):
    np.testing.assert_allclose(skew(a) @ b, np.cross(a, b), atol=1e-15)
    np.testing.assert_array_equal(unskew(skew(a)), a)


def test_unskew_takes_antisymmetric_part():
    v = np.array([0.1, -0.2, 0.3])
    sym = np.array([[1.0, 2.0, 3.0], [2.0, 4.0, 5.0], [3.0, 5.0, 6.0]])
    np.testing.assert_allclose(unskew(skew(v) + sym), v, atol=1e-15)


def test_elementary_dcm_is_active_right_handed():
    a = 0.3
    c, s = np.cos(a), np.sin(a)
    np.testing.assert_allclose(elementary_dcm(2, a), [[c, -s, 0], [s, c, 0], [0, 0, 1]])
    np.testing.assert_allclose(elementary_dcm(0, a), [[1, 0, 0], [0, c, -s], [0, s, c]])
    np.testing.assert_allclose(elementary_dcm(1, a), [[c, 0, s], [0, 1, 0], [-s, 0, c]])
    for axis in range(3):
        np.testing.assert_allclose(elementary_dcm(axis, a), dcm_from_rotvec(a * np.eye(3)[axis]), atol=1e-15)
    assert elementary_dcm(1, np.zeros((4, 2))).shape == (4, 2, 3, 3)
    with pytest.raises(ValueError, match="axis"):
        elementary_dcm(3, a)


# ---------------------------------------------------------------- rotation vector <-> DCM
@thorough
@given(rotvecs)
def test_rotvec_dcm_round_trip(rv):
    c = dcm_from_rotvec(rv)
    assert orthonormality_error(c) < 1e-14
    rv2 = rotvec_from_dcm(c)
    np.testing.assert_allclose(dcm_from_rotvec(rv2), c, atol=DCM_ATOL)
    assert np.linalg.norm(rv2) <= PI * (1 + 1e-15)  # norm() itself rounds
    t = np.linalg.norm(rv)
    if t < PI - 1e-10:  # the vector is unique below pi
        assert np.linalg.norm(rv2 - rv) <= 1e-12 * t + 1e-300


@pytest.mark.parametrize("t", [1e-9, 1e-12, 1e-6, PI - 1e-9, PI - 1e-6])
def test_rotvec_dcm_accurate_near_0_and_pi(t):
    n = np.array([2.0, -3.0, 6.0]) / 7.0
    rv2 = rotvec_from_dcm(dcm_from_rotvec(t * n))
    np.testing.assert_allclose(rv2, t * n, rtol=1e-12)
    # first-order form is exact to rounding at tiny angles
    if t <= 1e-9:
        np.testing.assert_allclose(dcm_from_rotvec(t * n) - np.eye(3), skew(t * n), rtol=1e-8, atol=1e-30)


def test_rotvec_from_dcm_at_exactly_pi():
    for axis in range(3):
        c = elementary_dcm(axis, PI)
        rv = rotvec_from_dcm(c)
        np.testing.assert_allclose(np.abs(rv), PI * np.eye(3)[axis], atol=1e-15)
        np.testing.assert_allclose(dcm_from_rotvec(rv), c, atol=1e-15)


# ---------------------------------------------------------------- rotation vector <-> quaternion
@thorough
@given(rotvecs)
def test_rotvec_quat_round_trip(rv):
    q = quat_from_rotvec(rv)
    assert abs(np.linalg.norm(q) - 1.0) < 1e-15
    rv2 = rotvec_from_quat(q)
    assert_same_quat(quat_from_rotvec(rv2), q)
    t = np.linalg.norm(rv)
    if t < PI - 1e-10:
        assert np.linalg.norm(rv2 - rv) <= 1e-12 * t + 1e-300


@thorough
@given(quats, st.floats(0.1, 10.0))
def test_rotvec_from_quat_ignores_sign_and_scale(q, scale):
    np.testing.assert_allclose(
        dcm_from_rotvec(rotvec_from_quat(-scale * q)), dcm_from_rotvec(rotvec_from_quat(q)), atol=DCM_ATOL
    )


# ---------------------------------------------------------------- quaternion <-> DCM
@thorough
@given(quats)
def test_quat_dcm_round_trip(q):
    c = dcm_from_quat(q)
    assert orthonormality_error(c) < 1e-14
    q2 = quat_from_dcm(c)
    assert q2[0] >= 0.0
    assert_same_quat(q2, q)
    np.testing.assert_allclose(dcm_from_quat(q2), c, atol=DCM_ATOL)


@thorough
@given(rotvecs)
def test_quat_and_rotvec_give_same_dcm(rv):
    np.testing.assert_allclose(dcm_from_quat(quat_from_rotvec(rv)), dcm_from_rotvec(rv), atol=DCM_ATOL)


@thorough
@given(quats, quats)
def test_quat_multiply_is_dcm_product(p, q):
    product = dcm_from_quat(quat_multiply(p, q))
    np.testing.assert_allclose(product, dcm_from_quat(p) @ dcm_from_quat(q), atol=DCM_ATOL)
    np.testing.assert_allclose(dcm_from_quat(quat_conjugate(q)), dcm_from_quat(q).T, atol=DCM_ATOL)


@thorough
@given(quats, unit_vectors)
def test_quat_sandwich_matches_dcm(q, v):
    rotated = quat_multiply(quat_multiply(q, np.concatenate([[0.0], v])), quat_conjugate(q))
    np.testing.assert_allclose(rotated[1:], dcm_from_quat(q) @ v, atol=1e-14)
    assert abs(rotated[0]) < 1e-14


def test_quat_normalize_and_canonical():
    q = np.array([-2.0, 0.0, 0.0, 0.0])
    np.testing.assert_array_equal(quat_normalize(q), [-1.0, 0, 0, 0])  # normalize keeps the sign
    np.testing.assert_array_equal(quat_canonical(q), [2.0, 0, 0, 0])  # canonical keeps the norm
    with pytest.raises(ValueError, match="zero norm"):
        quat_normalize(np.zeros((2, 4)))


def test_hamilton_product_convention():
    i, j, k = np.eye(4)[1], np.eye(4)[2], np.eye(4)[3]
    np.testing.assert_array_equal(quat_multiply(i, j), k)  # Hamilton: ij = k
    np.testing.assert_array_equal(quat_multiply(j, i), -k)


# ---------------------------------------------------------------- Euler angles <-> DCM
@thorough
@given(euler_angles, conventions)
def test_euler_dcm_round_trip(angles, name):
    c = dcm_from_euler(angles, name)
    out = euler_from_dcm(c, name)
    np.testing.assert_allclose(dcm_from_euler(out, name), c, atol=DCM_ATOL)
    assert -HALF_PI <= out[1] <= HALF_PI
    assert -PI < out[0] <= PI and -PI < out[2] <= PI
    if np.cos(angles[1]) > 1e-6:  # away from lock the angles themselves come back
        assert np.all(angle_diff(out, angles) < 1e-9)


@pytest.mark.parametrize("name", sorted(CONVENTIONS))
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_gimbal_lock_puts_rotation_in_yaw(name, sign):
    seq = get_convention(name).sequence
    e = 1.0 if seq[1] == (seq[0] + 1) % 3 else -1.0
    yaw, roll = 0.4, 0.25
    c = dcm_from_euler([yaw, sign * HALF_PI, roll], name)
    out = euler_from_dcm(c, name)
    assert out[2] == 0.0
    assert out[1] == pytest.approx(sign * HALF_PI, abs=1e-15)
    assert out[0] == pytest.approx(yaw + sign * e * roll, abs=1e-14)
    np.testing.assert_allclose(dcm_from_euler(out, name), c, atol=1e-15)


def test_enu_rfu_angle_meanings():
    forward, right = np.array([0.0, 1.0, 0.0]), np.array([1.0, 0.0, 0.0])
    # yaw +90 deg (left turn): nose points West, compass heading 270 deg = -yaw mod 2pi
    np.testing.assert_allclose(dcm_from_euler([HALF_PI, 0, 0]) @ forward, [-1, 0, 0], atol=1e-15)
    # positive pitch: nose up; positive roll: right wing down
    assert (dcm_from_euler([0, 0.1, 0]) @ forward)[2] > 0
    assert (dcm_from_euler([0, 0, 0.1]) @ right)[2] < 0


def test_ned_frd_angle_meanings():
    forward, right = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
    np.testing.assert_allclose(dcm_from_euler([HALF_PI, 0, 0], "ned-frd") @ forward, [0, 1, 0], atol=1e-15)
    assert (dcm_from_euler([0, 0.1, 0], "ned-frd") @ forward)[2] < 0  # nose up = negative Down
    assert (dcm_from_euler([0, 0, 0.1], "ned-frd") @ right)[2] > 0  # right wing down


# ---------------------------------------------------------------- scipy as independent reference
def to_scipy(q):
    return np.asarray(q)[..., [1, 2, 3, 0]]  # scipy is scalar-last


@thorough
@given(rotvecs)
def test_rotvec_matches_scipy(rv):
    r = Rotation.from_rotvec(rv)
    np.testing.assert_allclose(dcm_from_rotvec(rv), r.as_matrix(), atol=1e-14)
    assert_same_quat(to_scipy(quat_from_rotvec(rv)), r.as_quat(), atol=1e-14)
    if np.linalg.norm(rv) < PI - 1e-6:
        np.testing.assert_allclose(rotvec_from_dcm(r.as_matrix()), r.as_rotvec(), atol=1e-12)


@thorough
@given(quats)
def test_quat_matches_scipy(q):
    r = Rotation.from_quat(to_scipy(q))
    np.testing.assert_allclose(dcm_from_quat(q), r.as_matrix(), atol=1e-14)
    assert_same_quat(to_scipy(quat_from_dcm(r.as_matrix())), r.as_quat(), atol=1e-14)


@thorough
@given(euler_angles, conventions)
def test_euler_matches_scipy_intrinsic(angles, name):
    seq = SCIPY_SEQ[name]
    c = dcm_from_euler(angles, name)
    np.testing.assert_allclose(c, Rotation.from_euler(seq, angles).as_matrix(), atol=1e-14)
    # near lock the angles may differ from scipy's, but both must rebuild the same DCM
    rebuilt = Rotation.from_euler(seq, euler_from_dcm(c, name)).as_matrix()
    np.testing.assert_allclose(rebuilt, c, atol=DCM_ATOL)


@pytest.mark.parametrize("name", sorted(CONVENTIONS))
def test_euler_from_dcm_matches_scipy_away_from_lock(name):
    c = random_rotations(500, seed=1)
    out = euler_from_dcm(c, name)
    ref = Rotation.from_matrix(c).as_euler(SCIPY_SEQ[name])
    keep = np.abs(ref[:, 1]) < HALF_PI - 1e-3
    assert np.all(angle_diff(out[keep], ref[keep]) < 1e-10)


@pytest.mark.parametrize("seq", list(itertools.permutations(range(3))))
def test_euler_code_is_generic_over_sequences(seq):
    conv = Convention(
        name="test", reference_axes=("east", "north", "up"), body_axes=("a", "b", "c"), sequence=seq
    )
    letters = "".join("XYZ"[i] for i in seq)
    angles = np.array([[0.3, -0.7, 2.9], [-3.0, 1.2, 0.1], [1.0, HALF_PI, 0.5], [2.0, -HALF_PI + 1e-9, -1.0]])
    c = dcm_from_euler(angles, conv)
    np.testing.assert_allclose(c, Rotation.from_euler(letters, angles).as_matrix(), atol=1e-14)
    np.testing.assert_allclose(dcm_from_euler(euler_from_dcm(c, conv), conv), c, atol=DCM_ATOL)


# ---------------------------------------------------------------- orthonormalization
matrix_noise = st.floats(0.0, 0.1)


@thorough
@given(st.integers(0, 2**31 - 1), matrix_noise)
def test_orthonormalize_matches_scipy_polar(seed, noise):
    rng = np.random.default_rng(seed)
    c = random_rotations(1, seed=seed)[0] + noise * rng.standard_normal((3, 3))
    r = orthonormalize(c)
    assert orthonormality_error(r) < 1e-14
    assert np.linalg.det(r) == pytest.approx(1.0, abs=1e-14)
    if np.linalg.det(c) > 0:
        np.testing.assert_allclose(r, scipy.linalg.polar(c)[0], atol=1e-13)


def test_orthonormalize_is_identity_on_rotations():
    c = random_rotations(50, seed=2)
    np.testing.assert_allclose(orthonormalize(c), c, atol=1e-15)
    np.testing.assert_allclose(orthonormalize(np.eye(3)), np.eye(3), atol=2 * np.spacing(1.0))


def test_orthonormalize_stacks_and_reflections():
    rng = np.random.default_rng(3)
    c = random_rotations(20, seed=3).reshape(4, 5, 3, 3) + 1e-3 * rng.standard_normal((4, 5, 3, 3))
    r = orthonormalize(c)
    assert r.shape == (4, 5, 3, 3)
    assert np.all(orthonormality_error(r) < 1e-14)
    flipped = orthonormalize(np.diag([1.0, 1.0, -0.5]))  # det < 0 input still gives a rotation
    assert np.linalg.det(flipped) == pytest.approx(1.0)


def test_orthonormality_error_is_frobenius():
    assert orthonormality_error(np.eye(3)) == 0.0
    assert orthonormality_error(2 * np.eye(3)) == pytest.approx(3 * np.sqrt(3))
    assert orthonormality_error(np.zeros((7, 2, 3, 3))).shape == (7, 2)


# ---------------------------------------------------------------- vectorization, conventions, errors
def test_all_functions_vectorize_over_leading_dims():
    rng = np.random.default_rng(4)
    rv = rng.uniform(-2, 2, (2, 5, 3))
    c, q = dcm_from_rotvec(rv), quat_from_rotvec(rv)
    assert c.shape == (2, 5, 3, 3) and q.shape == (2, 5, 4)
    assert rotvec_from_dcm(c).shape == rotvec_from_quat(q).shape == (2, 5, 3)
    assert quat_from_dcm(c).shape == quat_multiply(q, q[0]).shape == (2, 5, 4)
    for name in CONVENTIONS:
        ang = euler_from_dcm(c, name)
        assert ang.shape == (2, 5, 3)
        np.testing.assert_allclose(dcm_from_euler(ang, name), c, atol=DCM_ATOL)
    np.testing.assert_allclose(rotvec_from_quat(q), rotvec_from_dcm(c), atol=1e-12)


@pytest.mark.parametrize(
    "func, arg",
    [(skew, np.zeros(4)), (dcm_from_rotvec, np.zeros((2, 2))), (rotvec_from_dcm, np.zeros(3)),
     (quat_from_dcm, np.zeros((3, 4))), (dcm_from_quat, np.zeros(3)), (euler_from_dcm, np.zeros((3, 2)))],
)
def test_wrong_shape_raises(func, arg):
    with pytest.raises(ValueError, match="shape"):
        func(arg)


def test_conventions_are_data():
    enu, ned = get_convention("enu-rfu"), get_convention("ned-frd")
    assert enu.sequence == (2, 0, 1) and ned.sequence == (2, 1, 0)
    assert enu.angle_names == ned.angle_names == ("yaw", "pitch", "roll")
    assert (enu.up_axis, enu.up_sign, enu.north_axis) == (2, 1, 1)
    assert (ned.up_axis, ned.up_sign, ned.north_axis) == (2, -1, 0)
    assert get_convention(enu) is enu
    with pytest.raises(dataclasses.FrozenInstanceError):
        enu.name = "x"  # type: ignore[misc]


def test_unknown_convention_lists_known_ones():
    with pytest.raises(ValueError, match=r"'nwu-flu'.*enu-rfu, ned-frd"):
        get_convention("nwu-flu")
    with pytest.raises(ValueError, match="unknown convention"):
        dcm_from_euler([0, 0, 0], "bogus")


def test_inconsistent_convention_rejected():
    with pytest.raises(ValueError, match="sequence"):
        Convention("bad", ("east", "north", "up"), ("r", "f", "u"), (2, 2, 0))
    with pytest.raises(ValueError, match="up_axis"):
        Convention("bad", ("north", "east", "down"), ("f", "r", "d"), (2, 1, 0), north_axis=0)

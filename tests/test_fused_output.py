"""sinscli.stream.fused: the one-pass attitude outputs against the library's numpy functions.

Tolerances. The fused kernel's polar factor is within ~1 ulp of the exact one (checked against
an 80-bit Björck–Bowie reference, to 4 ulps of 1 for another CPU's rounding); numpy's SVD path (``orthonormalize``) is itself off by up to
~25 ulp (5e-15), so comparisons with it allow 2e-14. Angles are atan2 of the same (or of
rounding-close) elements: the kernel's atan2 is within 2 ulp of libm's, pitch/roll's sines and
cosines are normalised pairs instead of sin/cos of the angle, and an error is atan2 of the
pair difference instead of wrap(a − b), so angles agree to a few ulp of π (≤ 4e-15 absolute)
when both sides use the same polar factor (the numpy path is then given the exact one). Angles
are compared modulo 2π (a yaw at ±π may come out as +π on one side and −π + 1 ulp on the other),
quaternions up to sign only where q0 is within rounding of 0 (a 180° turn, e.g. yaw ±π).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import sinscli.attitude as att
from sinscli.attitude import dcm_from_euler, dcm_from_quat, orthonormalize, quat_from_dcm
from sinscli.integrators.attitude_table import attitude_columns, error_columns
from sinscli.stream.fused import COLUMNS, attitude_outputs
from sinscli.stream.fused_kernel import _polar

EXTENDED = np.finfo(np.longdouble).eps < 1e-18          # x86 80-bit long double
#: one ulp of 1, the scale of a rotation matrix's and a unit quaternion's elements (each is a
#: sum of products of elements ≤ 1, so its rounding is in ulps of 1, not of itself). Bounds
#: of "to rounding" are a few of these, so that another CPU's or libm's (FMA, other BLAS
#: kernels) 2-ulp difference passes: 4.44e-16 is seen on AMD EPYC where 4e-16 was allowed.
ULP = np.spacing(1.0)
ANGLES = ("yaw", "pitch", "roll", "err_yaw", "err_pitch", "err_roll", "ref_err_yaw",
          "ref_err_pitch", "ref_err_roll")
DEFAULT = ("q0", "q1", "q2", "q3", "yaw", "pitch", "roll", "err_yaw", "err_pitch",
           "err_roll", "err_angle")


def polar(c: np.ndarray) -> np.ndarray:
    """The fused kernel's polar factor of each (3, 3) of c."""
    return np.array([_polar(*m.ravel()) for m in c]).reshape(c.shape)


def exact_polar(c: np.ndarray) -> np.ndarray:
    """Polar factor by Björck–Bowie in long double, rounded to float64 (for c within
    ‖CᵀC − I‖ ≲ 0.05 of a rotation: 8 quadratic steps reach the 64-bit mantissa)."""
    x = c.astype(np.longdouble)
    for _ in range(8):
        x = x - 0.5 * x @ (np.swapaxes(x, 1, 2) @ x - np.eye(3, dtype=np.longdouble))
    return x.astype(float)


def perturbed(n: int, scale: float, kind: str, seed: int) -> np.ndarray:
    """Rotations times I + scale·P, P random / symmetric / skew."""
    rng = np.random.default_rng(seed)
    r = Rotation.random(n, random_state=seed).as_matrix()
    p = rng.standard_normal((n, 3, 3))
    if kind == "symmetric":
        p = p + np.swapaxes(p, 1, 2)
    elif kind == "skew":
        p = p - np.swapaxes(p, 1, 2)
    return r @ (np.eye(3) + scale * p)


def angdiff(a, b):
    d = np.abs(np.asarray(a) - np.asarray(b))
    return np.minimum(d, np.abs(d - 2 * np.pi))


# --- orthonormalisation -------------------------------------------------------------------

@pytest.mark.parametrize("kind", ["random", "symmetric", "skew"])
@pytest.mark.parametrize("scale", [1e-12, 1e-9, 1e-6, 1e-3])
def test_polar_factor_to_rounding(kind, scale):
    c = perturbed(400, scale, kind, seed=int(-np.log10(scale)))
    x = polar(c)
    assert np.max(np.abs(x - orthonormalize(c))) <= 2e-14          # the SVD's own error
    if EXTENDED:
        assert np.max(np.abs(x - exact_polar(c))) <= 4 * ULP
    assert np.max(np.abs(np.swapaxes(x, 1, 2) @ x - np.eye(3))) <= 8 * ULP


def test_polar_far_from_rotation():
    rng = np.random.default_rng(7)
    c = rng.standard_normal((400, 3, 3))
    c[np.linalg.det(c) < 0] *= -1                                   # det > 0
    c = np.concatenate([c, 5.0 * perturbed(20, 0.3, "random", 1),
                        1e-3 * perturbed(20, 0.3, "random", 2)])
    cond = np.linalg.cond(c)
    x = polar(c)
    ok = np.linalg.det(c) > 1e-14 * (np.linalg.norm(c, axis=(1, 2)) / np.sqrt(3)) ** 3
    dev = np.max(np.abs(x - orthonormalize(c)), axis=(1, 2))
    assert np.all(dev[ok] <= 1e-14 * cond[ok])
    assert np.all(np.isnan(x[~ok]))
    bad = np.array([np.diag([1.0, 1.0, -1.0]), np.zeros((3, 3)), np.outer([1, 2, 3], [1, 0, 1]),
                    np.full((3, 3), np.nan), -np.eye(3)])
    assert np.all(np.isnan(polar(bad)))                             # reflection / singular / NaN


# --- columns against the numpy path -------------------------------------------------------

def attitudes(conv: str, seed: int) -> np.ndarray:
    """Random attitudes, pitch at and near ±90°, yaw at and near ±π, as Euler angles."""
    rng = np.random.default_rng(seed)
    e = [rng.uniform([-np.pi, -np.pi / 2, -np.pi], [np.pi, np.pi / 2, np.pi], (300, 3))]
    for pitch in (np.pi / 2, -np.pi / 2):
        for d in (0.0, 1e-13, 1e-9, 1e-7, 2e-6, 1e-3):
            a = rng.uniform(-np.pi, np.pi, (6, 3))
            a[:, 1] = pitch - np.sign(pitch) * d
            e.append(a)
    for yaw in (np.pi, -np.pi, np.pi - 1e-15, -np.pi + 1e-15, np.pi - 1e-9):
        a = rng.uniform(-0.3, 0.3, (6, 3))
        a[:, 0] = yaw
        a[0, 1:] = 0.0
        e.append(a)
    return dcm_from_euler(np.concatenate(e), conv)


def numpy_path(c, conv, quat=None, mount=None, tq=None, rq=None):
    body = c if mount is None else c @ mount
    cols = attitude_columns(np.zeros(len(c)), body, conv, quat)
    if tq is not None:
        tc = dcm_from_quat(tq)
        cols.update(error_columns(cols, tc if mount is None else tc @ mount, conv))
    if rq is not None:
        cols.update(error_columns(cols, dcm_from_quat(rq), conv, ("ref_err_yaw", "ref_err_pitch",
                                                                  "ref_err_roll"),
                                  "ref_err_angle"))
    return cols


def compare(got, ref, conv, tol_angle, tol_q):
    """Every column of got against ref. Yaw and roll (and their errors) are each determined
    only to ~ulp/cos(pitch) near gimbal lock; where both come from the orthonormal DCM
    (cos pitch ≤ 1e-6) their sum (pitch +90°) or difference (−90°) is what the attitude
    fixes and is compared to tol_angle; the single angles to tol_angle + 1e-15/cos(pitch)."""
    i, j, _ = att.get_convention(conv).sequence
    s = (1.0 if j == (i + 1) % 3 else -1.0) * np.sign(ref["pitch"])
    ill = {"yaw", "roll", "err_yaw", "err_roll", "ref_err_yaw", "ref_err_roll"}
    slack = 1e-15 / np.maximum(np.cos(ref["pitch"]), 1e-300)
    for a, b in (("yaw", "roll"), ("err_yaw", "err_roll"), ("ref_err_yaw", "ref_err_roll")):
        dev = angdiff(got[a] + s * got[b], ref[a] + s * ref[b])[np.cos(ref["pitch"]) <= 1e-6]
        assert np.nanmax(dev, initial=0) <= tol_angle, (a, b, np.nanmax(dev))
    for name in COLUMNS:
        a, b = got[name], ref[name]
        assert np.array_equal(np.isnan(a), np.isnan(b)), name
        ok = ~np.isnan(a)
        if name[0] == "q":
            continue
        if name[0] == "c":                  # C M: products summed in another order
            assert np.max(np.abs(a[ok] - b[ok]), initial=0) <= 4 * ULP, name
            continue
        dev = angdiff(a[ok], b[ok]) if name in ANGLES else np.abs(a[ok] - b[ok])
        tol = tol_angle + (slack[ok] if name in ill else 0.0)
        assert np.all(dev <= tol), (name, np.max(dev / tol))
    q = np.stack([got[f"q{i}"] for i in range(4)], 1)
    qr = np.stack([ref[f"q{i}"] for i in range(4)], 1)
    dev = np.abs(q - qr).max(1)
    flip = np.abs(qr[:, 0]) < 1e-12                                  # 180° turn: sign free
    dev[flip] = np.minimum(dev[flip], np.abs(q + qr).max(1)[flip])
    assert dev.max() <= tol_q, dev.max()


def inputs(conv, seed, mount=False):
    rng = np.random.default_rng(seed)
    r = attitudes(conv, seed)
    k = len(r)
    c = r @ (np.eye(3) + 1e-9 * rng.standard_normal((k, 3, 3)))     # a Poisson method's drift
    c[::5] = r[::5]
    small = Rotation.from_rotvec(1e-4 * rng.standard_normal((k, 3))).as_matrix()
    m = Rotation.random(random_state=seed).as_matrix() if mount else None
    body = r if m is None else r @ m
    tq = quat_from_dcm((body @ small) if m is None else body @ small @ m.T)
    tq[::7] = np.nan                                                  # no truth there
    tq[1::3] *= 1.7                                                   # not unit
    rq = quat_from_dcm(body @ np.swapaxes(small, 1, 2))
    rq[2::4] = np.nan                                                 # no fix
    rq[3::9] = quat_from_dcm(Rotation.random(len(rq[3::9]), random_state=2).as_matrix())
    return c, m, tq, rq


@pytest.mark.parametrize("mount", [False, True])
@pytest.mark.parametrize("conv", ["enu-rfu", "ned-frd"])
def test_columns_match_numpy_with_exact_polar(conv, mount, monkeypatch):
    c, m, tq, rq = inputs(conv, 3 + mount, mount)
    got = attitude_outputs(c, conv, COLUMNS, mount=m, truth_q=tq, ref_q=rq)
    monkeypatch.setattr(att, "orthonormalize", exact_polar if EXTENDED else polar)
    compare(got, numpy_path(c, conv, mount=m, tq=tq, rq=rq), conv, 4e-15, 2e-15)


@pytest.mark.parametrize("conv", ["enu-rfu", "ned-frd"])
def test_columns_match_numpy_svd_path(conv):
    """Against the library as it is (SVD): equal to its rounding, away from gimbal lock
    (near lock roll and yaw amplify the SVD's ~5e-15 by 1/cos(pitch))."""
    c, m, tq, rq = inputs(conv, 11, True)
    got = attitude_outputs(c, conv, COLUMNS, mount=m, truth_q=tq, ref_q=rq)
    ref = numpy_path(c, conv, mount=m, tq=tq, rq=rq)
    far = np.cos(ref["pitch"]) > 1e-2
    compare({k: v[far] for k, v in got.items()}, {k: v[far] for k, v in ref.items()},
            conv, 2e-12, 2e-14)


@pytest.mark.parametrize("conv", ["enu-rfu", "ned-frd"])
def test_method_quaternion(conv, monkeypatch):
    c, _, tq, rq = inputs(conv, 5)
    rng = np.random.default_rng(1)
    quat = quat_from_dcm(orthonormalize(c)) * rng.choice([-2.0, 0.5], (len(c), 1))
    got = attitude_outputs(c, conv, COLUMNS, quat=quat, truth_q=tq, ref_q=rq)
    monkeypatch.setattr(att, "orthonormalize", exact_polar if EXTENDED else polar)
    ref = numpy_path(c, conv, quat=quat, tq=tq, rq=rq)
    for i in range(4):                                   # normalised, sign kept: no flip test
        assert np.max(np.abs(got[f"q{i}"] - ref[f"q{i}"])) <= 4 * ULP
    compare(got, ref, conv, 4e-15, 4 * ULP)
    m = Rotation.random(random_state=3).as_matrix()      # with a mount: q ⊗ q_M
    got = attitude_outputs(c, conv, ["q0", "q1", "q2", "q3"], quat=quat, mount=m)
    want = att.quat_multiply(att.quat_normalize(quat), quat_from_dcm(m))
    assert np.max(np.abs(np.stack(list(got.values()), 1) - want)) <= 4 * ULP


# --- buffers, subsets, validation ---------------------------------------------------------

@settings(max_examples=30, deadline=None)
@given(st.permutations(COLUMNS), st.integers(0, len(COLUMNS)), st.booleans())
def test_any_subset_any_order(order, n, own_quat):
    c, m, tq, rq = inputs("ned-frd", 9, True)
    quat = quat_from_dcm(c) if own_quat else None
    full = attitude_outputs(c, "ned-frd", COLUMNS, quat=quat, mount=m, truth_q=tq, ref_q=rq)
    want = list(order[:n])
    out = np.full((n, len(c)), 7.0)
    got = attitude_outputs(c, "ned-frd", want, quat=quat, mount=m, truth_q=tq, ref_q=rq,
                           out=out)
    assert list(got) == want
    for row, name in enumerate(want):
        assert got[name].flags.c_contiguous and np.shares_memory(got[name], out[row])
        np.testing.assert_array_equal(got[name], full[name])


def test_out_reused():
    c1, _, tq1, _ = inputs("enu-rfu", 1)
    c2, _, tq2, _ = inputs("enu-rfu", 2)
    k = min(len(c1), len(c2))
    out = np.empty((len(DEFAULT), k))
    a = {n: v.copy() for n, v in attitude_outputs(c1[:k], "enu-rfu", DEFAULT, truth_q=tq1[:k],
                                                  out=out).items()}
    b = attitude_outputs(c2[:k], "enu-rfu", DEFAULT, truth_q=tq2[:k], out=out)
    again = attitude_outputs(c2[:k], "enu-rfu", DEFAULT, truth_q=tq2[:k])
    for name in DEFAULT:
        np.testing.assert_array_equal(b[name], again[name])
        assert not np.array_equal(a[name], b[name], equal_nan=True)


def test_validation():
    c = np.repeat(np.eye(3)[None], 4, 0)
    q = np.tile([1.0, 0, 0, 0], (4, 1))
    with pytest.raises(ValueError, match="'yawn'"):
        attitude_outputs(c, "enu-rfu", ["yaw", "yawn"])
    with pytest.raises(ValueError, match="'roll'.*twice"):
        attitude_outputs(c, "enu-rfu", ["roll", "roll"])
    with pytest.raises(ValueError, match="'err_angle'.*truth_q"):
        attitude_outputs(c, "enu-rfu", ["err_angle"])
    with pytest.raises(ValueError, match="'ref_err_yaw'.*ref_q"):
        attitude_outputs(c, "enu-rfu", ["ref_err_yaw"], truth_q=q)
    with pytest.raises(ValueError, match="convention"):
        attitude_outputs(c, "xyz", ["yaw"])
    with pytest.raises(ValueError, match="truth_q"):
        attitude_outputs(c, "enu-rfu", ["err_yaw"], truth_q=q[:3])
    with pytest.raises(ValueError, match="c must"):
        attitude_outputs(c[:, :2], "enu-rfu", ["yaw"])
    with pytest.raises(ValueError, match="out must"):
        attitude_outputs(c, "enu-rfu", ["yaw"], out=np.empty((1, 8))[:, ::2])
    assert attitude_outputs(c[:0], "enu-rfu", ["yaw"])["yaw"].shape == (0,)
    got = attitude_outputs(c, "enu-rfu", DEFAULT, truth_q=q)
    assert all(np.all(got[n] == (1.0 if n == "q0" else 0.0)) for n in DEFAULT)

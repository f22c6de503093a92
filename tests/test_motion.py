"""Reference motions against independent truths: finite differences of the exact
attitude, and the Jacobi–Anger closed form of the coning increments."""

import numpy as np
import pytest
from scipy.special import jv

from sinscli.attitude import orthonormality_error, unskew
from sinscli.motion import ClassicalCone, ConstantRotation, FixedBase, ThesisConing
from sinscli.motion.base import Motion

MOTIONS = [ThesisConing(0.3, 0.2, 1.7, 0.4), ClassicalCone(0.25, 2.0),
           ConstantRotation((0.1, -0.5, 1.2))]


@pytest.mark.parametrize("motion", MOTIONS, ids=lambda m: type(m).__name__)
def test_rate_is_ct_dcdt(motion):
    t = np.linspace(0.1, 3.0, 7)
    d = 1e-5
    c = motion.dcm(t)
    dc = (motion.dcm(t + d) - motion.dcm(t - d)) / (2 * d)
    w = unskew(np.einsum("kji,kjl->kil", c, dc))
    assert np.allclose(w, motion.rate(t), atol=1e-9)
    assert orthonormality_error(c).max() < 1e-14


def test_fixed_base_senses_earth_rate():
    from sinscli.earth import EARTH_RATE_RAD_S

    m = FixedBase((0.3, 0.1, -0.2), 0.9)
    w = m.rate(np.array([0.0, 5.0]))
    assert np.allclose(np.linalg.norm(w, axis=1), EARTH_RATE_RAD_S, rtol=1e-14)
    # vertical component (reference z = up) is Ω sin φ
    assert np.allclose((m.dcm(0.0) @ w[0])[2], EARTH_RATE_RAD_S * np.sin(0.9), rtol=1e-13)


def _coning_increments_bessel(m: ThesisConing, t0, t1):
    """∫ θ' cos γ and ∫ θ' sin γ by the Jacobi–Anger series (independent of quadrature):
    cos(φ sin u) = J0 + 2Σ J_2k cos 2ku, sin(φ sin u) = 2Σ J_(2k+1) sin (2k+1)u."""
    w, e, a, p = m.omega, m.epsilon, m.theta_m, m.phi_m

    def prim_cos(n, t):  # ∫ a w cos(wt+e) cos(n w t) dt
        out = 0.5 * a * np.sin((1 + n) * w * t + e) / (1 + n)
        if n != 1:
            out += 0.5 * a * np.sin((1 - n) * w * t + e) / (1 - n)
        else:
            out += 0.5 * a * w * t * np.cos(e)
        return out

    def prim_sin(n, t):  # ∫ a w cos(wt+e) sin(n w t) dt
        out = -0.5 * a * np.cos((n + 1) * w * t + e) / (n + 1)
        if n != 1:
            out += -0.5 * a * np.cos((n - 1) * w * t - e) / (n - 1)
        else:
            out += 0.5 * a * w * t * np.sin(-e)
        return out

    x = jv(0, p) * (prim_cos(0, t1) - prim_cos(0, t0))
    z = 0.0
    for k in range(1, 15):
        x = x + 2 * jv(2 * k, p) * (prim_cos(2 * k, t1) - prim_cos(2 * k, t0))
    for k in range(0, 15):
        n = 2 * k + 1
        z = z + 2 * jv(n, p) * (prim_sin(n, t1) - prim_sin(n, t0))
    return x, z


@pytest.mark.parametrize("h", [0.001, 0.05, 0.5])
def test_coning_increments_match_bessel_closed_form(h):
    m = ThesisConing(0.5, 0.4, 1.3, 0.7)
    t0 = np.linspace(0.0, 9.0, 40)
    inc = m.increments(t0, t0 + h)
    x, z = _coning_increments_bessel(m, t0, t0 + h)
    # both sides sum O(1) terms (Bessel values, primitives of cos/sin) from different libm
    # and scipy code: they agree to a few ulps of 1 (3.1 seen), whatever the increment's size
    tol = 8 * np.spacing(1.0)
    assert np.abs(inc[:, 0] - x).max() < tol
    assert np.abs(inc[:, 2] - z).max() < tol


def test_cone_closed_form_increments_match_quadrature():
    m = ClassicalCone(0.3, 2.5)
    t0 = np.linspace(0, 5, 30)
    assert np.abs(m.increments(t0, t0 + 0.2) - Motion.increments(m, t0, t0 + 0.2)).max() < 1e-15

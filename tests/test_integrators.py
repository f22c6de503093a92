"""Integration methods against independent truths."""

from fractions import Fraction as F
from math import factorial

import numpy as np
import pytest

from sinscli.attitude import dcm_from_rotvec, orthonormality_error, skew
from sinscli.errors import SinsError
from sinscli.integrators import REGISTRY, get_method, integrate
from sinscli.integrators import polynomial as poly
from sinscli.motion import ConstantRotation, FixedBase, gyro_samples

RATE = np.array([0.3, -0.7, 0.5])  # rad/s


def _data(m, motion, h, n):
    from sinscli.drift.measure import gyro_for
    return gyro_for(m, motion, h, n)


def test_published_coning_coefficients():
    # rate-polynomial (Miller 1983) two-, three- and four-sample coefficients as published
    # (e.g. Ignagni 1990, J. Guidance 13(2)): 2/3; 33/80, 57/80; 736, 334, 526, 654 /945
    assert poly.coning_coefficients(poly.increment_fit(2)) == {(0, 1): F(2, 3)}
    c3 = poly.coning_coefficients(poly.increment_fit(3))
    assert c3 == {(0, 1): F(57, 80), (1, 2): F(57, 80), (0, 2): F(33, 80)}
    c4 = poly.coning_coefficients(poly.increment_fit(4))
    assert c4[(0, 3)] == F(526, 945) and c4[(0, 1)] == F(736, 945) == c4[(2, 3)]
    assert c4[(1, 2)] == F(654, 945) and c4[(0, 2)] == F(334, 945) == c4[(1, 3)]
    # Ignagni's optimised three- and four-sample separation sums: 27/20, 9/20;
    # 214/105, 92/105, 54/105
    assert poly.optimized_separation_sums(3) == (F(27, 20), F(9, 20))
    assert poly.optimized_separation_sums(4) == (F(214, 105), F(92, 105), F(54, 105))


@pytest.mark.parametrize("name", [n for n, m in REGISTRY.items()
                                  if m.equation in ("bortz",) and n != "bortz-1sample-prev"])
def test_rotation_vector_methods_exact_for_constant_rate(name):
    m = get_method(name)
    motion = ConstantRotation(tuple(RATE))
    h = 0.01
    hist = integrate(_data(m, motion, h, 500), h, m, m.input)
    assert np.abs(hist.dcm - motion.dcm(hist.t)).max() < 1e-12


def _expm_series(phi_skew, n):
    out = np.eye(3)
    term = np.eye(3)
    for j in range(1, n + 1):
        term = term @ phi_skew / j
        out = out + term
    return out


@pytest.mark.parametrize("name", [n for n, m in REGISTRY.items()
                                  if m.equation in ("poisson", "quaternion")])
def test_series_methods_under_constant_rate(name):
    """For a constant rate the exact transition is exp([Φ×]); a method of n terms
    (Picard n, Taylor order of RK4 = 4, Heun 2, rectangles 1) must give the exponential
    series truncated after n terms; implicit trapezoids give the Cayley transform."""
    from sinscli.attitude import dcm_from_quat

    m = get_method(name)
    h = 0.02
    motion = ConstantRotation(tuple(RATE))
    from sinscli.integrators import windows

    data = _data(m, motion, h, 4)
    v = data if m.input == "analytic" else windows(data, m)
    trans = m.transition(v * (1.0 if m.input == "increment" else h), h)
    phi = skew(RATE * m.span * h)
    if m.output == "quat":
        got = dcm_from_quat(trans[0])
        exact = dcm_from_rotvec(RATE * m.span * h)
        # quaternion series error is O(Φ^(n+1)); after normalisation it stays a rotation
        assert np.abs(got - exact).max() < (np.linalg.norm(RATE) * m.span * h) ** (m.order + 1)
        return
    if name == "poisson-trap":
        expected = (np.eye(3) + phi / 2) @ np.linalg.inv(np.eye(3) - phi / 2)
    else:
        expected = _expm_series(phi, m.order)
    assert np.abs(trans[0] - expected).max() < 1e-15


def test_picard_n4_orthonormality_loss_is_its_series_remainder():
    """SAKS3h4 drops Φ⁵/5! per update (|Φ| = |w|·3h): over K updates the DCM may leave
    orthonormality by at most about K·|Φ|⁵/5! — and must stay that close to the truth."""
    m = get_method("SAKS3h4")
    motion = ConstantRotation(tuple(RATE))
    h = 0.005
    hist = integrate(_data(m, motion, h, 20000), h, m, m.input)  # 300 s
    bound = 20000 * (np.linalg.norm(RATE) * 3 * h) ** 5 / factorial(5) * 3
    assert orthonormality_error(hist.dcm).max() < bound
    assert np.abs(hist.dcm - motion.dcm(hist.t)).max() < bound
    # and it is a real loss, not rounding: the bound is not slack by orders of magnitude
    assert orthonormality_error(hist.dcm).max() > bound / 100


@pytest.mark.parametrize("name", list(REGISTRY))
def test_rotating_reference_frame_keeps_fixed_base_attitude(name):
    """A body fixed on the Earth sees w = Cᵀ Ω_ie; integrating relative to the rotating
    geographic frame must keep its attitude (here for one hour at 100 Hz)."""
    m = get_method(name)
    motion = FixedBase((0.4, 0.05, -0.03), np.radians(50.45))
    h = 0.01
    hist = integrate(_data(m, motion, h, 360000 // m.span), h, m, m.input,
                     initial_dcm=motion.dcm(0.0), frame_rate=motion.frame_rate())
    # rounding accumulates ~ K·eps over K = 360000/span updates; a method of order p also
    # leaves its series remainder ~ |Φ|^(p+1)/(p+1)! per update (first order: the DCM
    # grows by |Φ|²/2 per update)
    K = 360000 // m.span
    phi = 7.292115e-5 * m.span * h
    bound = 1e-10 + 2 * K * phi ** (m.order + 1) / factorial(m.order + 1)
    assert np.abs(hist.dcm[-1] - motion.dcm(0.0)).max() < bound
    # without the frame rate the attitude drifts by the Earth's turn (≈ 0.26 rad in 1 h)
    free = integrate(_data(m, motion, h, 1000), h, m, m.input, initial_dcm=motion.dcm(0.0))
    assert np.abs(free.dcm[-1] - motion.dcm(0.0)).max() > 1e-4


def test_kind_mismatch_and_short_record():
    with pytest.raises(SinsError, match="takes gyro increments, the data are rates"):
        integrate(np.zeros((10, 3)), 0.01, "SAKS3h4", "rate")
    with pytest.raises(SinsError, match="record too short"):
        integrate(np.zeros((2, 3)), 0.01, "SAKS3h4", "increment")
    with pytest.raises(SinsError, match="unknown method 'nope'"):
        get_method("nope")


def test_aliases():
    assert get_method("SAKS3h4").name == "poisson-picard-s3n4"
    assert get_method("saks4h4").name == "poisson-picard-s4n4"
    assert get_method("panov-standin").name == "bortz-2sample"


def test_fused_picard_runner_equals_transition_chain():
    from sinscli.integrators import kernels, windows
    from sinscli.motion import ThesisConing

    m = get_method("SAKS3h4")
    motion = ThesisConing(0.2, 0.1, 3.0)
    g = gyro_samples(motion, 0.01, 3000, "increment")
    left = dcm_from_rotvec(np.array([1e-5, 2e-5, 3e-5]))
    fused = m.run(windows(g, m), motion.dcm(0.0), left)
    plain = kernels.chain_dcm(motion.dcm(0.0), m.transition(windows(g, m), 0.01), left)
    assert np.abs(fused - plain).max() < 1e-14


@pytest.mark.parametrize("typo,near", [("saks3h4x", "'SAKS3h4'"), ("SAKS3H5", "'SAKS3h4'"),
                                       ("bortz-opt", "'bortz-opt-s4'"),
                                       ("poisson-picard-s3n5", "'poisson-picard-s3n4'")])
def test_an_unknown_method_names_the_nearest(typo, near):
    with pytest.raises(SinsError, match=f"unknown method '{typo}' \\(did you mean {near}"):
        get_method(typo)

"""Coning estimation and drift compensation against exact truth (sinscli.motion)."""

from __future__ import annotations

import numpy as np
import pytest

from sinscli.attitude import yaw_from_elements
from sinscli.attitude.rotations import elementary_dcm, skew, unskew
from sinscli.drift.coning_estimate import estimate_sliding, estimate_window
from sinscli.drift.compensation import (_rotation, compensate, load_model13, predict_delta,
                                        resolve_model)
from sinscli.drift.laws import small_amplitude_delta
from sinscli.drift.measure import drift_slope
from sinscli.errors import ConfigError
from sinscli.integrators import get_method, integrate
from sinscli.motion import ConstantRotation, FixedBase, ThesisConing, gyro_samples
from sinscli.motion.base import Motion

H = 0.005
A = np.radians(1.0)


def _record(motion, seconds, method="SAKS3h4", noise=0.0, seed=0):
    m = get_method(method)
    n = int(round(seconds / H))
    g = gyro_samples(motion, H, n, m.input)
    if noise:
        g = g + np.random.default_rng(seed).normal(0.0, noise, g.shape) * \
            (H if m.input == "increment" else 1.0)
    t = np.arange(1, n + 1) * H if m.input == "increment" else np.arange(n) * H
    rate = g / H if m.input == "increment" else g
    return m, g, t, rate


@pytest.mark.parametrize("eps_deg", [0.0, 30.0, 90.0, 150.0, -60.0])
@pytest.mark.parametrize("f_hz", [2.0, 20.0])
def test_estimate_recovers_thesis_coning(eps_deg, f_hz):
    eps = np.radians(eps_deg)
    motion = ThesisConing(A, 0.5 * A, 2 * np.pi * f_hz, eps)
    _, _, t, rate = _record(motion, 3.0)
    e = estimate_window(t, rate, "increment", H)
    assert e.coning
    assert e.omega == pytest.approx(motion.omega, rel=1e-6)
    # first order: w_x = θ' cos γ, so θ_m is seen to O(φ_m²)
    assert e.theta_m == pytest.approx(A, rel=1e-4)
    assert e.phi_m == pytest.approx(0.5 * A, rel=1e-6)
    assert abs(np.angle(np.exp(1j * (e.epsilon - eps)))) < 1e-4
    assert abs(e.axis[2]) > 0.9999


def test_cone_axis_estimated_not_assumed():
    """The same coning seen by a body rotated by a fixed mounting: the cone axis follows
    the mounting, and ε and the amplitudes are unchanged."""
    motion = ThesisConing(A, A, 2 * np.pi * 10, np.radians(70))
    _, _, t, rate = _record(motion, 2.0)
    mount = elementary_dcm(0, 0.0) @ elementary_dcm(1, np.radians(90)) @ \
        elementary_dcm(0, np.radians(25))
    e = estimate_window(t, rate @ mount, "increment", H)   # w' = Mᵀ w
    n_true = mount.T @ np.array([0.0, 0.0, 1.0])
    assert abs(abs(np.dot(e.axis, n_true)) - 1) < 1e-8
    # the signed ellipse area θφ sin ε is taken about the estimated n (±)
    assert np.sign(np.dot(e.axis, n_true)) * e.theta_m * e.phi_m * np.sin(e.epsilon) == pytest.approx(
        A * A * np.sin(np.radians(70)), rel=1e-3)


def test_phase_stderr_is_honest():
    """Under white gyro noise the ε error is within a few of its stated standard error."""
    motion = ThesisConing(A, A, 2 * np.pi * 5, np.pi / 2)
    z = []
    for seed in range(30):
        _, _, t, rate = _record(motion, 2.0, noise=0.05, seed=seed)
        e = estimate_window(t, rate, "increment", H)
        z.append((e.epsilon - np.pi / 2) / e.epsilon_stderr)
    z = np.asarray(z)
    assert 0.6 < np.std(z) < 1.5 and abs(np.mean(z)) < 0.6


def test_no_coning_fixed_base_and_constant_rotation():
    rng = np.random.default_rng(3)
    t = np.arange(400) * H
    e = estimate_window(t, rng.normal(0, 1e-4, (400, 3)), "rate", H)
    assert not e.coning and "not harmonic" in e.reason
    e = estimate_window(t, np.tile([0.1, -0.2, 0.3], (400, 1)), "rate", H)
    assert not e.coning and "constant" in e.reason
    # a single-axis oscillation is not coning: one amplitude vanishes
    w = 2 * np.pi * 4
    rate = np.stack([0.01 * np.cos(w * t), 0 * t, 0 * t], axis=1)
    assert not estimate_window(t, rate, "rate", H).coning


def test_fig9_case_reduced_more_than_tenfold():
    """θ_m = φ_m = 1°, 20 Hz, ε = 90°, h = 5 ms, SAKS3h4: the yaw drift measured against
    exact truth (yaw 0) before and after compensation with 1 s sliding windows."""
    motion = ThesisConing(A, A, 2 * np.pi * 20, np.pi / 2)
    m, g, t, rate = _record(motion, 10.0)
    hist = integrate(g, H, m, m.input, initial_dcm=motion.dcm(0.0))
    before = drift_slope(hist.t, yaw_from_elements(hist.dcm), motion.period_s)[0]
    dc, info, phi = compensate(hist.t, hist.dcm, t, rate, "increment", H, m, window_s=1.0)
    after = drift_slope(hist.t, yaw_from_elements(dc), motion.period_s)[0]
    law = small_amplitude_delta(m, motion.omega * H, np.pi / 2, A, A) * A * A * motion.omega
    assert before == pytest.approx(law, rel=1e-2)
    assert abs(before / after) > 10
    assert info["windows_compensated"] == info["windows"]


def test_correction_is_a_yaw_rotation():
    """R(up, −Φ) lowers the yaw read from the elements by Φ (the sign of the subtraction)."""
    c = _rotation(np.array([0.0, 0.0, 1.0]), np.array([0.3])) @ np.eye(3)
    assert yaw_from_elements(c)[0] == pytest.approx(0.3)


class _Tumble(Motion):
    """Broadband non-harmonic motion: C = R_z(ψ) R_x(θ) R_y(γ) with each angle a sum of
    five sines of unrelated frequencies; the rate is Cᵀ dC/dt by central differences of
    the closed-form C (checked against the skew form below)."""

    def __init__(self, seed):
        rng = np.random.default_rng(seed)
        self.f = rng.uniform(0.5, 15.0, (3, 5)) * 2 * np.pi
        self.p = rng.uniform(0, 2 * np.pi, (3, 5))
        self.a = rng.uniform(0.002, 0.01, (3, 5))

    def angles(self, t):
        t = np.asarray(t, float)[..., None, None]
        return np.sum(self.a * np.sin(self.f * t + self.p), axis=-1)

    def dcm(self, t):
        a = self.angles(t)
        return elementary_dcm(2, a[..., 0]) @ elementary_dcm(0, a[..., 1]) @ \
            elementary_dcm(1, a[..., 2])

    def rate(self, t):
        d = 1e-5
        c, cp, cm = self.dcm(t), self.dcm(np.asarray(t) + d), self.dcm(np.asarray(t) - d)
        return unskew(np.swapaxes(c, -1, -2) @ (cp - cm) / (2 * d))


@pytest.mark.parametrize("case", ["fixed", "rotation", "tumble"])
def test_no_harm_without_coning(case):
    """Where there is no coning the compensated attitude is the uncompensated one to
    within the error the uncompensated one already has against exact truth."""
    motion = {"fixed": FixedBase((0.3, 0.01, -0.02), np.radians(50)),
              "rotation": ConstantRotation((0.0, 0.0, 0.5)),
              "tumble": _Tumble(7)}[case]
    if case == "tumble":
        w = motion.rate(np.array([0.3]))[0]
        assert np.allclose(skew(w), motion.dcm(0.3).T @ (motion.dcm(0.3 + 1e-6)
                                                          - motion.dcm(0.3)) / 1e-6, atol=1e-4)
    noise = 2e-5 if case == "fixed" else 0.0
    m, g, t, rate = _record(motion, 4.0, noise=noise, seed=1)
    hist = integrate(g, H, m, m.input, initial_dcm=motion.dcm(0.0))
    dc, info, phi = compensate(hist.t, hist.dcm, t, rate, "increment", H, m, window_s=1.0)
    truth = motion.dcm(hist.t)
    err = np.max(np.abs(hist.dcm - truth))
    change = np.max(np.abs(dc - hist.dcm))
    assert change <= max(err, 1e-12)
    assert abs(info["subtracted_rad"]) <= max(err, 1e-12)


def test_model13_prediction_and_file(tmp_path):
    from sinscli.io.yaml_io import write_yaml_artefact

    m = get_method("SAKS3h4")
    mu = 2 * np.pi * 20 * H
    model = {"N": 4, "k": 1e-3, "g": -5e-3, "epsilon": np.pi / 2, "amplitude": A,
             "source": "x"}
    d13 = 1e-3 * mu ** 4 - 5e-3 * mu ** 6
    assert predict_delta(m, mu, np.pi / 2, A, A, model) == pytest.approx(d13)
    ratio = small_amplitude_delta(m, mu, 0.5, A, A) / small_amplitude_delta(m, mu, np.pi / 2, A, A)
    assert predict_delta(m, mu, 0.5, A, A, model) == pytest.approx(d13 * ratio)
    fits = {"SAKS3h4": [{"method": "SAKS3h4", "amplitude": A, "epsilon": np.pi / 2,
                         "fit_range_mu": [0.0, 0.1], "points_used": 5,
                         "model13": {"N": 4, "k": 1e-3, "g": -5e-3}}]}
    p = write_yaml_artefact(tmp_path / "f.fits.yaml", "coning_fits", {"fits": fits},
                            meta={"config": {}, "source": "s"})
    got = load_model13(p, "SAKS3h4")
    assert got["g"] == -5e-3 and got["N"] == 4
    with pytest.raises(ConfigError, match="no fits for method 'Bortz'"):
        load_model13(p, "Bortz")
    with pytest.raises(ConfigError, match="--coning-compensation: .*no such file"):
        resolve_model(str(tmp_path / "missing.yaml"), "SAKS3h4")
    assert resolve_model("law", "SAKS3h4") is None


def test_sliding_windows_cover_record():
    motion = ThesisConing(A, A, 2 * np.pi * 20, np.pi / 2)
    _, _, t, rate = _record(motion, 3.0)
    ests = estimate_sliding(t, rate, 1.0, 0.5, "increment", H)
    assert len(ests) == 5 and all(e.coning for e in ests)


@pytest.mark.parametrize("window_s,piece", [(1.0, 1), (0.37, 333), (None, 97), (50.0, 500)])
def test_sliding_windows_over_pieces_are_the_windows_of_the_record(window_s, piece):
    """The streamed estimator (pieces of any size, as the integration's passes give it) has
    the windows of the record: the truth's frequency and amplitudes in every window, and
    the same estimates whatever the pieces (the window holding the whole record included)."""
    from sinscli.drift.coning_estimate import SlidingConing

    omega = 2 * np.pi * 20
    _, _, t, rate = _record(ThesisConing(A, A, omega, np.pi / 2), 3.0)
    one = SlidingConing(t[0], t[-1], window_s, None, "increment", H, H)
    one.push(t, rate)
    whole = one.finish()
    sliced = SlidingConing(t[0], t[-1], window_s, None, "increment", H, H)
    for a in range(0, len(t), piece):
        sliced.push(t[a:a + piece], rate[a:a + piece])
    assert [repr(e) for e in sliced.finish()] == [repr(e) for e in whole]
    expected = 1 if window_s is None or window_s >= t[-1] - t[0] else None
    assert expected is None or len(whole) == expected
    for e in whole:
        assert e.coning and e.omega == pytest.approx(omega, rel=1e-6)
        assert e.theta_m == pytest.approx(A, rel=1e-3) and e.phi_m == pytest.approx(A, rel=1e-3)


def test_phase_study_error_grows_with_noise_and_shrinks_with_window():
    from sinscli.drift.phase_study import phase_study

    df = phase_study(windows_s=(0.25, 1.0), frequencies_hz=(20.0,),
                     noise=((0.0, 0.0), (0.3, 0.0)), seeds=12)
    exact = df[df["arw_deg_rth"] == 0]
    noisy = df[df["arw_deg_rth"] > 0].set_index("window_s")["eps_rms_err_deg"]
    assert (exact["eps_rms_err_deg"] < 1e-3).all() and (df["detected"] == 1).all()
    assert (noisy > 10 * exact.set_index("window_s")["eps_rms_err_deg"]).all()
    assert noisy[1.0] < noisy[0.25]

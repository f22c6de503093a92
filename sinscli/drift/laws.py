"""Closed-form small-amplitude drift laws (second order in the amplitudes, exact in μ),
derived here for every registered method.

Setting. The thesis coning ψ = 0, θ = θ_m sin(ωt+ε), γ = φ_m sin ωt has, to first order
in amplitude, body rate w_x = a cos(ωt+ε), w_y = b cos ωt (a = θ_m ω, b = φ_m ω); w_z is
of second order. A method sees, per update of T = s·h (κ = ωT = sμ), data v_j: rate
samples v_j = h·w(t + τ_j h) or increments, which are f·w at the mid-interval
(τ_j = j + ½) with f = (2/ω) sin(μ/2). Write its transition to second order as

    A = I + Σ_j α_j V_j + Σ_ij γ_ij V_i V_j,   V_j = [v_j×]

(quaternion and rotation-vector methods likewise). Split A = exp([Ψ×])(I + S):
Ψ₁ = Σ α_j v_j, Ψ₂ = ½ Σ γ_ij v_i × v_j, S = sym(Σγ_ij V_iV_j) − ½(Σα_jV_j)².
Averaged over the phase of the motion (with f²ab written as F θ_m φ_m, F = f²ω²):

1. within an update:    mean Ψ₂,z = ½ F θφ sin ε Σ γ_ij sin((τ_j − τ_i)μ);
2. exact coning of one update: ½ θφ sin ε (κ − sin κ);
3. between updates (BCH of the chained updates): the first-order response of the
   method to a sinusoid is the exact increment times a complex gain
   ĝ = iμ Σ α_j e^{iμτ_j} / (e^{iκ} − 1) (ĝ = 1 for increments); the cross products of
   successive updates then add ½(|ĝ|² − 1) θφ sin ε sin κ per update — only |ĝ| matters;
4. a Poisson method's symmetric defect S accumulates in the DCM and, read through the
   element formula ψ ≈ e_z − E₀₁, adds −mean S₀₁ = −½ F θφ cos ε Σ (γ_ij − ½α_iα_j)
   cos((τ_j − τ_i)μ) per update (zero for Picard n ≥ 2: the ordered double integral's
   symmetric part is ½(∫W)²).

So   δ = [½F sin ε Σγ_ij sin Δ_ij − ½ sin ε (κ − sin κ) + ½(|ĝ|²−1) sin ε sin κ
          − ½F cos ε Σ(γ_ij − ½α_iα_j) cos Δ_ij] / κ,   Δ_ij = (τ_j − τ_i) μ.

For Poisson Picard with n = 3 the second-order defect vanishes and the leading cos ε
term is of fourth order (−¼(θ_m² + φ_m²) sin⁴(κ/2) cos ε / κ at small μ); it is why odd
orders peak at ε = 0. That term and every other of fourth order in the amplitudes are in
:mod:`sinscli.drift.laws_fourth`; :func:`delta_law` adds them to the law here. The law to
eighth order, which holds to 1 % at 0.1 rad, and its fast evaluator and range of validity
are :mod:`sinscli.drift.law_table` (``law_terms``, ``delta_law_full``, ``validity``).

Each method's α, γ and node times are given where it is registered
(:class:`sinscli.integrators.SecondOrderForm`, the modules of
:mod:`sinscli.integrators.methods`); this module only evaluates the law.
"""

from __future__ import annotations

import numpy as np

from sinscli.errors import SinsError


def second_order_form(method):
    """The method's :class:`~sinscli.integrators.SecondOrderForm`, given where it is
    registered; SinsError if it has none."""
    if method.law is None:
        raise SinsError(f"no second-order form is written out for method {method.name!r}")
    return method.law


def has_law(method) -> bool:
    return method.law is not None


def small_amplitude_delta(method, mu, epsilon, theta_m: float = 0.0, phi_m: float = 0.0):
    """δ(μ, ε) by the closed-form law of the module docstring: the term of second order
    in the amplitudes, which does not depend on them (``theta_m``, ``phi_m`` are accepted
    for the callers of the two-term :func:`delta_law` and ignored)."""
    form = second_order_form(method)
    mu = np.asarray(mu, dtype=float)[..., None, None]
    kappa = method.span * mu[..., 0, 0]
    F = 4.0 * np.sin(mu / 2) ** 2 if form.data == "increment" else mu ** 2
    d = (form.tau[None, :] - form.tau[:, None]) * mu           # Δ_ij = (τ_j − τ_i) μ
    rot = 0.5 * np.sum(F * form.gamma * np.sin(d), axis=(-2, -1))
    if form.data == "increment":
        gain2 = 1.0
    else:
        z = 1j * mu[..., 0, 0] * np.sum(form.alpha * np.exp(1j * mu[..., 0, :] * form.tau), axis=-1)
        gain2 = np.abs(z / (np.exp(1j * kappa) - 1.0)) ** 2
    delta = np.sin(epsilon) * (rot - 0.5 * (kappa - np.sin(kappa))
                               + 0.5 * (gain2 - 1.0) * np.sin(kappa))
    if form.symmetric_defect:
        sym = form.gamma - 0.5 * np.outer(form.alpha, form.alpha)
        delta = delta - 0.5 * np.cos(epsilon) * np.sum(F * sym * np.cos(d), axis=(-2, -1))
    return delta / kappa


def fourth_order_delta(method, mu, epsilon, theta_m: float, phi_m: float):
    """The term of δ of fourth order in the amplitudes θ_m, φ_m (rad), exact in μ
    (:mod:`sinscli.drift.laws_fourth`); shape of ``mu``."""
    from sinscli.drift.laws_fourth import thesis_terms

    second_order_form(method)
    shape = np.shape(mu)
    if theta_m * phi_m == 0:
        # no coning: every term of the yaw drift carries the factor θ_m φ_m
        return np.zeros(shape)
    _, d4 = thesis_terms(method, np.ravel(mu), epsilon, theta_m, phi_m)
    return d4.reshape(shape)


def delta_law(method, mu, epsilon, theta_m: float, phi_m: float):
    """The two-term law δ = δ₂ + δ₄: :func:`small_amplitude_delta` (second order in the
    amplitudes) plus :func:`fourth_order_delta`."""
    return small_amplitude_delta(method, mu, epsilon) \
        + fourth_order_delta(method, mu, epsilon, theta_m, phi_m)


def cone_drift_law(method, half_angle: float, coning_rate: float, h):
    """(second-order, two-term) drift (rad/s, the error's rotation about z) of ``method``
    on the classical cone of ``half_angle`` (rad) at ``coning_rate`` (rad/s, > 0), gyro
    sample interval ``h`` (s; array): :func:`sinscli.drift.laws_fourth.cone_terms`."""
    from sinscli.drift.laws_fourth import cone_terms

    second_order_form(method)
    d2, d4 = cone_terms(method, half_angle, coning_rate, h)
    return d2, d2 + d4


def leading_coefficient(method, epsilon: float = np.pi / 2, mu0: float = 2e-2):
    """(N, k) of δ ≈ k μ^N at small μ from the law, by its log–log slope over one octave
    below ``mu0`` (the law is a difference of O(μ³) terms: closer to 0 it cancels)."""
    d1 = small_amplitude_delta(method, mu0, epsilon)
    d2 = small_amplitude_delta(method, mu0 / 2, epsilon)
    n = np.log(abs(d1 / d2)) / np.log(2.0)
    N = int(round(float(n)))
    return N, float(d1 / mu0 ** N)

"""The thesis's empirical drift models and the rule for which simulated points count.

Model (11)/(12) of the thesis: δ = k μ^N; refined model (13): δ = k μ^N + g μ^(N+2), with
δ = (dΔψ/dt) / (θ_m φ_m ω) and μ = ω h (h the gyro sample interval). The sweep's fits
(:func:`sinscli.drift.sweep.fit_models`) and the report both evaluate them here, and both
decide with :func:`resolved` which simulated drifts are measured rather than noise.
"""

from __future__ import annotations

import numpy as np


def resolved(delta, drift, drift_stderr, floor: float) -> np.ndarray:
    """Points whose drift is measured: |δ| above the rounding ``floor`` and |drift| above
    three standard errors of its slope fit.

    Parameters
    ----------
    delta : (n,) dimensionless drift δ.
    drift, drift_stderr : (n,) rad/s, the yaw-error slope and its standard error.
    floor : smallest |δ| taken as a measurement (config key ``fit.floor``).
    """
    delta = np.asarray(delta, dtype=float)
    drift = np.asarray(drift, dtype=float)
    return (np.abs(delta) > floor) & (np.abs(drift) > 3.0 * np.asarray(drift_stderr, dtype=float))


#: a simulated drift tests a law to 1 % only where its slope fit's standard error is ≤ 1 %
LAW_SNR = 100.0
#: ... and where the record stays in the regime the law describes (first order in the
#: accumulated error): orthonormality error ‖CᵀC − I‖ and yaw error over the record below
LINEAR_ORTHONORMALITY = 0.1
LINEAR_YAW = 0.05          # rad


def law_resolved(delta, drift, drift_stderr, orthonormality, theta_m: float, phi_m: float,
                 periods: float, floor: float = 1e-12) -> np.ndarray:
    """Points whose simulated drift can judge a law to 1 % (tests/test_drift_sixth.py).

    Three conditions: (1) measured — |δ| above the rounding ``floor`` and the slope fit's
    standard error at most 1 % of the drift (|drift| ≥ :data:`LAW_SNR` · stderr; the
    :func:`resolved` rule's 3σ tells a drift from noise, not its value to 1 %; near a
    resonance nκ ≈ 2π the slowly beating n-th harmonic of the per-update error, which a
    short record does not average, inflates the stderr and fails this too); (2) linear —
    the law is first order in the accumulated error (the Floquet generator L enters
    linearly), so the record must keep the DCM's orthonormality error below
    :data:`LINEAR_ORTHONORMALITY` and the yaw error δ θ_m φ_m · 2π·``periods`` below
    :data:`LINEAR_YAW` rad (first-order Poisson methods at μ ≳ 0.1 do not: ‖CᵀC − I‖
    reaches 1–7 over 10–20 periods, and their slope then depends on the record length).

    Parameters
    ----------
    delta, drift, drift_stderr, orthonormality : (n,) as in
        :class:`sinscli.drift.measure.DriftResult` (δ dimensionless, drift in rad/s).
    theta_m, phi_m : rad. periods : oscillation periods simulated.
    """
    delta = np.asarray(delta, dtype=float)
    measured = (np.abs(delta) > floor) & \
        (np.abs(np.asarray(drift, float)) >= LAW_SNR * np.asarray(drift_stderr, float))
    yaw = np.abs(delta) * theta_m * phi_m * 2 * np.pi * periods
    linear = (np.asarray(orthonormality, float) <= LINEAR_ORTHONORMALITY) & (yaw <= LINEAR_YAW)
    return measured & linear


def model11(mu, k: float, N: float):
    """Thesis model (12), the dimensionless form of (11): δ = k μ^N (μ in rad)."""
    return k * np.asarray(mu, dtype=float) ** N


def model13(mu, k: float, N: float, g: float):
    """Thesis model (13), dimensionless: δ = k μ^N + g μ^(N+2) (μ in rad)."""
    mu = np.asarray(mu, dtype=float)
    return k * mu ** N + g * mu ** (N + 2)


def drift_rad_s(delta, theta_m: float, phi_m: float, omega: float):
    """Drift (rad/s) from δ: dΔψ/dt = δ θ_m φ_m ω (amplitudes in rad, ω in rad/s)."""
    return np.asarray(delta, dtype=float) * theta_m * phi_m * omega

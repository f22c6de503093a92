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

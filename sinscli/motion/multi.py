"""The thesis coning generalised to a sum of components, with exact truth.

ψ = 0, θ(t) = Σ_k θ_k sin(ω_k t + ε_k), γ(t) = Σ_k φ_k sin(ω_k t) (Euler–Krylov z→x→y,
C = R_x(θ) R_y(γ)). As for :class:`sinscli.motion.ThesisConing`, Cᵀ dC/dt = [w×] gives
the exact body rate w = (θ' cos γ, γ', θ' sin γ); the y increment is γ(t1) − γ(t0), x and
z are integrated by Gauss–Legendre quadrature. The true yaw is 0, so a computed yaw is
the algorithmic error.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sinscli.attitude import dcm_from_euler
from sinscli.motion.base import Motion


@dataclass(frozen=True)
class MultiConing(Motion):
    """Sum of thesis coning components.

    Parameters
    ----------
    theta_m, phi_m : tuple of float
        Pitch and roll amplitudes of each component (rad).
    omega : tuple of float
        Angular frequencies (rad/s, > 0).
    epsilon : tuple of float
        Phase shift of pitch ahead of roll of each component (rad).
    """

    theta_m: tuple
    phi_m: tuple
    omega: tuple
    epsilon: tuple

    def _arrays(self):
        return (np.asarray(self.theta_m, float), np.asarray(self.phi_m, float),
                np.asarray(self.omega, float), np.asarray(self.epsilon, float))

    @property
    def period_s(self) -> float:
        """The slowest component's period (s)."""
        return 2.0 * np.pi / float(np.min(self.omega))

    def quadrature_nodes(self, dt: float) -> int:
        # as ThesisConing: the rate's band reaches ~(3 + 3Σφ) ω_max
        x = max(self.omega) * dt * (3.0 + 3.0 * float(np.sum(self.phi_m)))
        for n in (3, 4, 6, 8, 12):
            if (x / 2) ** (2 * n) / math.factorial(2 * n) < 1e-19:
                return n
        return super().quadrature_nodes(dt)

    def _sums(self, t):
        th, ph, w, e = self._arrays()
        t = np.asarray(t, dtype=float)[..., None]
        theta = np.sum(th * np.sin(w * t + e), axis=-1)
        dtheta = np.sum(th * w * np.cos(w * t + e), axis=-1)
        gamma = np.sum(ph * np.sin(w * t), axis=-1)
        dgamma = np.sum(ph * w * np.cos(w * t), axis=-1)
        return theta, dtheta, gamma, dgamma

    def angles(self, t):
        theta, _, gamma, _ = self._sums(t)
        return np.stack([np.zeros_like(theta), theta, gamma], axis=-1)

    def dcm(self, t):
        return dcm_from_euler(self.angles(t), "enu-rfu")

    def rate(self, t):
        _, dtheta, gamma, dgamma = self._sums(t)
        return np.stack([dtheta * np.cos(gamma), dgamma, dtheta * np.sin(gamma)], axis=-1)

    def increments(self, t0, t1, span=None):
        out = super().increments(t0, t1, span)
        out[..., 1] = self._sums(t1)[2] - self._sums(t0)[2]
        return out

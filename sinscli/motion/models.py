"""The reference motions of the thesis and of the coning literature.

All attitudes are DCMs body -> reference in the ``enu-rfu`` convention
(C = R_z(ψ) R_x(θ) R_y(γ), see :mod:`sinscli.attitude.conventions`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sinscli.attitude import dcm_from_euler, dcm_from_rotvec, skew
from sinscli.motion.base import Motion


@dataclass(frozen=True)
class ThesisConing(Motion):
    """Thesis coning: ψ = 0, θ = θ_m sin(ωt + ε), γ = φ_m sin(ωt) (Euler–Krylov, z→x→y).

    With C = R_x(θ) R_y(γ), Cᵀ dC/dt = [w×] gives the exact body rate

        w = (θ' cos γ,  γ',  θ' sin γ),   θ' = θ_m ω cos(ωt + ε),  γ' = φ_m ω cos(ωt).

    The y increment is γ(t1) − γ(t0) in closed form; x and z are integrated by
    Gauss–Legendre quadrature (their closed form is a Jacobi–Anger Bessel series, used as
    the independent check in the tests). The true ψ is 0, so any computed ψ is the
    algorithmic error.

    Parameters
    ----------
    theta_m, phi_m : float
        Pitch and roll amplitudes (rad).
    omega : float
        Oscillation angular frequency (rad/s).
    epsilon : float
        Phase shift of pitch ahead of roll (rad).
    """

    theta_m: float
    phi_m: float
    omega: float
    epsilon: float = np.pi / 2

    @property
    def period_s(self) -> float:
        return 2.0 * np.pi / self.omega

    def quadrature_nodes(self, dt: float) -> int:
        # The rate's spectrum is negligible beyond ~(3 + φ_m·e) ω (Jacobi–Anger terms
        # J_n(φ_m) fall faster than (φ_m/2)^n/n!); an n-node Gauss rule is exact for
        # degree 2n−1, with error ~ (x/2)^{2n}/(2n)! for phase span x per interval.
        x = self.omega * dt * (3.0 + 3.0 * self.phi_m)
        for n in (3, 4, 6, 8, 12):
            if (x / 2) ** (2 * n) / math.factorial(2 * n) < 1e-19:
                return n
        return super().quadrature_nodes(dt)

    def angles(self, t):
        t = np.asarray(t, dtype=float)
        theta = self.theta_m * np.sin(self.omega * t + self.epsilon)
        gamma = self.phi_m * np.sin(self.omega * t)
        return np.stack([np.zeros_like(t), theta, gamma], axis=-1)

    def dcm(self, t):
        return dcm_from_euler(self.angles(t), "enu-rfu")

    def rate(self, t):
        t = np.asarray(t, dtype=float)
        dtheta = self.theta_m * self.omega * np.cos(self.omega * t + self.epsilon)
        gamma = self.phi_m * np.sin(self.omega * t)
        dgamma = self.phi_m * self.omega * np.cos(self.omega * t)
        return np.stack([dtheta * np.cos(gamma), dgamma, dtheta * np.sin(gamma)], axis=-1)

    def increments(self, t0, t1, span=None):
        out = super().increments(t0, t1, span)
        out[..., 1] = self.phi_m * (np.sin(self.omega * np.asarray(t1, float))
                                    - np.sin(self.omega * np.asarray(t0, float)))
        return out


@dataclass(frozen=True)
class ClassicalCone(Motion):
    """Classical coning: a rotation by the half-angle α about an axis that turns in the
    body x–y plane at the coning rate Ω.

    q(t) = [cos(α/2), sin(α/2) cos Ωt, sin(α/2) sin Ωt, 0]; from dq/dt = ½ q ⊗ w,

        w = (−Ω sin α sin Ωt,  Ω sin α cos Ωt,  −Ω (1 − cos α)),

    whose increments are closed form. The body z axis cones; the exact attitude has no
    secular drift, but a method's error shows as a drift about z.
    """

    half_angle: float
    coning_rate: float

    @property
    def period_s(self) -> float:
        return 2.0 * np.pi / abs(self.coning_rate)

    def dcm(self, t):
        t = np.asarray(t, dtype=float)
        a, w = self.half_angle, self.coning_rate
        axis = np.stack([np.cos(w * t), np.sin(w * t), np.zeros_like(t)], axis=-1)
        return dcm_from_rotvec(a * axis)

    def rate(self, t):
        t = np.asarray(t, dtype=float)
        a, w = self.half_angle, self.coning_rate
        return np.stack([-w * np.sin(a) * np.sin(w * t), w * np.sin(a) * np.cos(w * t),
                         np.full_like(t, -w * (1.0 - np.cos(a)))], axis=-1)

    def increments(self, t0, t1, span=None):  # closed form: no quadrature to choose
        t0 = np.asarray(t0, dtype=float)
        t1 = np.asarray(t1, dtype=float)
        a, w = self.half_angle, self.coning_rate
        return np.stack([np.sin(a) * (np.cos(w * t1) - np.cos(w * t0)),
                         np.sin(a) * (np.sin(w * t1) - np.sin(w * t0)),
                         -w * (1.0 - np.cos(a)) * (t1 - t0)], axis=-1)


@dataclass(frozen=True)
class ConstantRotation(Motion):
    """Rotation at a constant body rate ``rate_body`` (rad/s, shape (3,)) from ``c0``."""

    rate_body: tuple[float, float, float]
    c0: np.ndarray | None = None

    def _c0(self):
        return np.eye(3) if self.c0 is None else np.asarray(self.c0, dtype=float)

    def dcm(self, t):
        t = np.asarray(t, dtype=float)
        return self._c0() @ dcm_from_rotvec(t[..., None] * np.asarray(self.rate_body))

    def rate(self, t):
        t = np.asarray(t, dtype=float)
        return np.broadcast_to(np.asarray(self.rate_body, float), t.shape + (3,)).copy()

    def increments(self, t0, t1, span=None):  # closed form: no quadrature to choose
        dt = np.asarray(t1, dtype=float) - np.asarray(t0, dtype=float)
        return dt[..., None] * np.asarray(self.rate_body, float)


@dataclass(frozen=True)
class FixedBase(Motion):
    """A body fixed to the Earth: constant attitude relative to the local level frame,
    sensing only the Earth's rotation, w = Cᵀ Ω_ie (rad/s).

    Parameters
    ----------
    euler : (3,) yaw, pitch, roll (rad) in ``convention``.
    latitude : geodetic latitude (rad).
    """

    euler: tuple[float, float, float] = (0.0, 0.0, 0.0)
    latitude: float = 0.0
    convention: str = "enu-rfu"

    def _c(self):
        return dcm_from_euler(np.asarray(self.euler, float), self.convention)

    def frame_rate(self):
        """Reference-frame angular rate in reference axes (rad/s): the Earth rate."""
        from sinscli.earth import earth_rate_reference

        return earth_rate_reference(self.latitude, self.convention)

    def dcm(self, t):
        t = np.asarray(t, dtype=float)
        return np.broadcast_to(self._c(), t.shape + (3, 3)).copy()

    def rate(self, t):
        t = np.asarray(t, dtype=float)
        w = self._c().T @ self.frame_rate()
        return np.broadcast_to(w, t.shape + (3,)).copy()

    def increments(self, t0, t1, span=None):  # closed form: no quadrature to choose
        dt = np.asarray(t1, dtype=float) - np.asarray(t0, dtype=float)
        return dt[..., None] * (self._c().T @ self.frame_rate())


__all__ = ["ThesisConing", "ClassicalCone", "ConstantRotation", "FixedBase", "skew"]

"""Rotations for the multi-pose gyro fit (:mod:`sinscli.calibration.multipose`): the hand
motions between poses integrated sample by sample, vectorised over the motions, and the
covariance of the fit's residuals."""

from __future__ import annotations

import numpy as np


def _quat_mul(a, b):
    """Hamilton products of (..., 4) scalar-first quaternions."""
    w1, x1, y1, z1 = np.moveaxis(a, -1, 0)
    w2, x2, y2, z2 = np.moveaxis(b, -1, 0)
    return np.stack([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
                     w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                     w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2], axis=-1)


def _rotvec_quat(phi):
    angle = np.linalg.norm(phi, axis=-1, keepdims=True)
    half = 0.5 * angle
    with np.errstate(invalid="ignore", divide="ignore"):
        k = np.where(angle > 1e-12, np.sin(half) / np.where(angle > 0, angle, 1.0), 0.5)
    return np.concatenate([np.cos(half), k * phi], axis=-1)


def rotate_back(q, v):
    """``Rᵀ v`` for the rotation of quaternions q (M, 4) and vectors v (M, 3)."""
    w, u = q[:, :1], q[:, 1:]
    # R^T v = v - 2w (u x v) + 2 u x (u x v)
    t = np.cross(u, v)
    return v - 2.0 * w * t + 2.0 * np.cross(u, t)


class Moves:
    """The hand motions between consecutive poses, padded to one length for vectorised
    integration: ``u`` (M, L, 3) bias-free raw gyro outputs, zero past each motion's end."""

    def __init__(self, gyro, bias, poses):
        spans = [(int(poses[i][1]), int(poses[i + 1][0])) for i in range(len(poses) - 1)]
        length = max(1, max(b - a for a, b in spans))
        self.u = np.zeros((len(spans), length, 3))
        for i, (a, b) in enumerate(spans):
            self.u[i, :b - a] = gyro[a:b] - bias

    def rotations(self, m: np.ndarray, dt: float) -> np.ndarray:
        """(M, 4) rotation of each motion, body at its end relative to its start: the
        ordered product of the samples' rotations, taken pairwise (neighbours first, which
        keeps the order: the product is associative) in log₂ L vectorised steps instead
        of L."""
        q = _rotvec_quat((self.u @ m.T) * dt)                  # (M, L, 4)
        while q.shape[1] > 1:
            if q.shape[1] % 2:                                  # pad with the identity
                q = np.concatenate([q, np.broadcast_to([1.0, 0, 0, 0], (len(q), 1, 4))],
                                   axis=1)
            q = _quat_mul(q[:, 0::2], q[:, 1::2])
        return q[:, 0]


def _quat_matrix(q: np.ndarray) -> np.ndarray:
    """(M, 3, 3) rotation matrices of scalar-first unit quaternions (M, 4)."""
    w, x, y, z = q.T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)],
        axis=1)


def residual_covariance(q: np.ndarray, up: np.ndarray, up_cov: np.ndarray,
                        phi_cov: np.ndarray) -> np.ndarray:
    """Covariance (3M, 3M) of the direction residuals ``r_k = R_kᵀ û_k − û_{k+1}``.

    ``û_k`` (P = M + 1 poses, (P, 3)) carry the noise of their pose means, ``up_cov``
    (P, 3, 3); each motion's integrated rotation the gyro noise, ``phi_cov`` (M, 3, 3)
    (rad², body axes at the motion's end). A pose enters two residuals (as ``û_{k+1}`` of
    one, through ``R_{k+1}ᵀ`` of the next), so neighbouring residuals are correlated:
    ``cov(r_k, r_{k+1}) = −Σ_{k+1} R_{k+1}``.
    """
    m = len(q)
    rot = _quat_matrix(q)                                       # R_k (M, 3, 3)
    out = np.zeros((3 * m, 3 * m))
    for k in range(m):
        v = np.einsum("ji,j->i", rot[k], up[k])                 # R_kᵀ û_k
        cross = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
        block = rot[k].T @ up_cov[k] @ rot[k] + up_cov[k + 1] + cross @ phi_cov[k] @ cross.T
        out[3 * k:3 * k + 3, 3 * k:3 * k + 3] = block
        if k + 1 < m:
            c = -up_cov[k + 1] @ rot[k + 1]
            out[3 * k:3 * k + 3, 3 * k + 3:3 * k + 6] = c
            out[3 * k + 3:3 * k + 6, 3 * k:3 * k + 3] = c.T
    return out


def sandwich(jac: np.ndarray, resid: np.ndarray, cov_r: np.ndarray) -> np.ndarray:
    """Covariance of least-squares parameters with correlated residuals:
    ``(JᵀJ)⁻¹ Jᵀ Σ J (JᵀJ)⁻¹``, ``Σ`` the modelled residual covariance scaled up (never
    down) to the residuals' observed variance, for what the model leaves out (hand
    tremor in a pose, the gyro's own scale drift)."""
    dof = max(jac.shape[0] - jac.shape[1], 1)
    scale = max(1.0, float(resid @ resid) / dof / max(np.trace(cov_r) / len(resid), 1e-300))
    inv = np.linalg.pinv(jac.T @ jac)
    return scale * inv @ jac.T @ cov_r @ jac @ inv


def covariance(sol) -> np.ndarray:
    j = sol.jac
    dof = j.shape[0] - j.shape[1]
    s2 = float(sol.fun @ sol.fun) / dof if dof > 0 else np.nan
    return s2 * np.linalg.pinv(j.T @ j)


def inverse_se(m: np.ndarray, cov_m: np.ndarray, index) -> np.ndarray:
    """Standard errors of ``S = M⁻¹`` from the covariance of M's entries at ``index``
    (delta method: dS = −S dM S)."""
    s = np.linalg.inv(m)
    rows, cols = index
    jac = np.zeros((9, len(rows)))
    for k, (a, b) in enumerate(zip(rows, cols)):
        e = np.zeros((3, 3))
        e[a, b] = 1.0
        jac[:, k] = (-s @ e @ s).ravel()
    var = np.einsum("ik,kl,il->i", jac, cov_m, jac)
    return np.sqrt(np.maximum(var, 0.0)).reshape(3, 3)

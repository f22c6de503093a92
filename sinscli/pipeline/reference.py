"""The reference attitude beside an integration: the joint fit of the initial attitude and
the mounting, the mounting's figures, and the figures of the errors per update (the passes
that use them: :mod:`sinscli.pipeline.history`).

Notation of :mod:`sinscli.pipeline.mounting`: ``Δ_k`` the gyros' rotation from the start to
update ``k`` (integrated from the identity, no frame rate), ``E_k = exp(−[W×] k T)`` the
reference frame's turn (``W`` the Earth rate in reference axes with ``--earth-rate``, else
zero), ``R_k`` the reference attitude (other body → reference), ``M`` the mounting
(body → IMU), so that ``R_k = E_k C₀ Δ_k M``.
"""

from __future__ import annotations

import numpy as np



def joint_fit(e: np.ndarray, d: np.ndarray, ref: np.ndarray, m: np.ndarray, iterations: int = 8):
    """Least squares of ``Σ_k ‖E_k C₀ Δ_k M − R_k‖²`` over C₀ and M, alternating the two
    Procrustes solutions from the relative estimate of M:
    ``C₀ = ⌊Σ E_kᵀ R_k Mᵀ Δ_kᵀ⌋`` and ``M = ⌊Σ (E_k C₀ Δ_k)ᵀ R_k⌋`` (⌊·⌋ the nearest
    rotation). Each step lowers the sum, so it converges; the relative estimate starts it
    near the minimum. Returns (C₀, {iterations, residual_rms_rad, mounting_change_rad})."""
    from sinscli.pipeline.mounting import angle_between, nearest_rotation

    first = m
    for _ in range(iterations):
        c0, _ = nearest_rotation(np.einsum("kji,kjl,ml,knm->in", e, ref, m, d))
        c = e @ c0 @ d
        m, _ = nearest_rotation(np.einsum("kji,kjl->il", c, ref))
    res = angle_between(e @ c0 @ d @ m, ref)
    return c0, {"iterations": iterations, "residual_rms_rad": float(np.sqrt(np.mean(res ** 2))),
                "mounting_change_from_relative_rad": float(angle_between(first, m))}, m


def finish_mounting_info(info: dict, m: np.ndarray, conv: str) -> dict:
    """Add the mounting's angles and the summary line to the estimate's metadata."""
    from sinscli.pipeline.mounting import describe

    d = describe(m, conv)
    info.update(d)
    e = d["euler_deg"]
    info["summary"] = (f"mounting estimated over {info['window_s'][0]:g}–{info['window_s'][1]:g} s "
                       f"({info['samples']} instants, {info['method'].split(' ')[0]}): yaw "
                       f"{e[0]:.4f}, pitch {e[1]:.4f}, roll {e[2]:.4f} deg (rotation "
                       f"{d['angle_deg']:.4f}°), residual RMS "
                       f"{np.degrees(info.get('joint', info)['residual_rms_rad']):.3g}°")
    return info


class RefStats:
    """The figures of the rotation-angle errors against a reference, over updates given in
    consecutive pieces (``add``): fixes, RMS, largest and final angle, and when."""

    def __init__(self):
        self.fixes = 0
        self.updates = 0
        self.sum_sq = 0.0
        self.max = (-1.0, np.nan)
        self.final = (np.nan, np.nan)

    def add(self, t, cols: dict) -> None:
        from sinscli.integrators.attitude_table import REF_ERR_ANGLE

        ang = np.asarray(cols[REF_ERR_ANGLE])
        fix = np.isfinite(ang)
        self.updates += len(ang)
        if not fix.any():
            return
        deg = np.degrees(ang[fix])
        tt = np.asarray(t)[fix]
        self.fixes += int(fix.sum())
        # summed in order (cumsum), not pairwise: the same bits however the updates are cut
        self.sum_sq = float(np.cumsum(np.concatenate([[self.sum_sq], deg ** 2]))[-1])
        i = int(np.argmax(deg))
        if deg[i] > self.max[0]:
            self.max = (float(deg[i]), float(tt[i]))
        self.final = (float(deg[-1]), float(tt[-1]))

    def info(self) -> dict:
        info = {"fixes": self.fixes, "updates": self.updates}
        if self.fixes:
            info.update(rms_angle_deg=float(np.sqrt(self.sum_sq / self.fixes)),
                        max_angle_deg=self.max[0], max_at_s=self.max[1],
                        final_angle_deg=self.final[0], final_at_s=self.final[1])
            info["summary"] = (f"error against the reference ({info['fixes']} of "
                               f"{info['updates']} updates with a fix): RMS "
                               f"{info['rms_angle_deg']:.4g}°, max {info['max_angle_deg']:.4g}° "
                               f"at {info['max_at_s']:g} s, final {info['final_angle_deg']:.4g}°")
        else:
            info["summary"] = "error against the reference: no update has a reference fix"
        return info

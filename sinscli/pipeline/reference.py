"""Truth and reference attitudes beside an integration: the mounting estimated against the
reference, the reference's initial attitude carried to the start, and the errors per update.

Notation of :mod:`sinscli.pipeline.mounting`: ``Δ_k`` the gyros' rotation from the start to
update ``k`` (integrated from the identity, no frame rate), ``E_k = exp(−[W×] k T)`` the
reference frame's turn (``W`` the Earth rate in reference axes with ``--earth-rate``, else
zero), ``R_k`` the reference attitude (other body → reference), ``M`` the mounting
(body → IMU), so that ``R_k = E_k C₀ Δ_k M``.
"""

from __future__ import annotations

import numpy as np

from sinscli.errors import SinsError


def _frame_turn(hist, frame_rate) -> np.ndarray:
    """E_k (K, 3, 3) at the update instants of ``hist``."""
    from sinscli.attitude import dcm_from_rotvec

    if frame_rate is None:
        return np.broadcast_to(np.eye(3), (len(hist.t), 3, 3))
    tau = hist.t - hist.t[0]
    return dcm_from_rotvec(-tau[:, None] * np.asarray(frame_rate, float)[None, :])


def estimate_mounting(spec, hist, c_imu, t_upd, ref, frame_rate, reference: bool, conv: str,
                      where: str):
    """(M, metadata) by least squares over ``spec.estimate_mounting = (t0, t1)`` (s).

    With ``reference`` (the start comes from the reference itself) the relative estimator
    on the gyros' rotations, else the absolute one on the integrated attitude ``c_imu``.
    Refused: a window outside the span integrated, or one with under two reference fixes.
    """
    from sinscli.attitude import orthonormalize
    from sinscli.pipeline.mounting import estimate_absolute, estimate_relative

    t0, t1 = spec.estimate_mounting
    opt = f"--estimate-mounting {t0:g}:{t1:g} s"
    tol = 1e-9 * max(1.0, abs(t0), abs(t1))
    if t0 < t_upd[0] - tol or t1 > t_upd[-1] + tol:
        raise SinsError(f"{opt} lies outside the record's span integrated ({where}: updates "
                        f"from {t_upd[0]:g} to {t_upd[-1]:g} s)")
    fix = np.all(np.isfinite(ref), axis=(1, 2))
    sel = np.flatnonzero((t_upd >= t0 - tol) & (t_upd <= t1 + tol) & fix)
    if len(sel) < 2:
        raise SinsError(f"{opt} holds {len(sel)} update(s) with a reference fix in {where}; "
                        "the mounting needs at least 2")
    if reference:
        e = _frame_turn(hist, frame_rate)
        d = orthonormalize(hist.dcm)
        a = sel[0]
        delta = np.swapaxes(d[a], -1, -2)[None] @ d[sel]
        g = (ref[a].T @ e[a])[None] @ np.swapaxes(e[sel], -1, -2) @ ref[sel]
        est = estimate_relative(delta, g, f"{opt} in {where}")
        est["initial_dcm"], est["joint"], est["dcm"] = joint_fit(e[sel], d[sel], ref[sel],
                                                                est["dcm"])
        est["method"] += "; then C0 and M jointly by alternating Procrustes"
    else:
        est = estimate_absolute(c_imu[sel], ref[sel])
    m = est.pop("dcm")
    c0 = est.pop("initial_dcm", None)
    return m, c0, finish_mounting_info({"window_s": [float(t0), float(t1)], **est}, m, conv)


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


def carry_reference(hist, t_upd, ref, mount, frame_rate, where: str, c0=None):
    """The IMU's attitudes ``E_k C₀ Δ_k``: with ``c0`` None from the reference at its first
    fix ``a``, ``C₀ = E_aᵀ R_a Mᵀ Δ_aᵀ`` (else the fitted ``c0``). Returns
    (c_imu (K, 3, 3), C₀, t_a or None)."""
    from sinscli.attitude import orthonormalize

    e = _frame_turn(hist, frame_rate)
    if c0 is not None:
        return e @ c0 @ hist.dcm, c0, None
    fix = np.flatnonzero(np.all(np.isfinite(ref), axis=(1, 2)))
    if not len(fix):
        raise SinsError(f"--initial reference: {where} has no reference fix in the span "
                        "integrated (ref_q columns all NaN there)")
    a = int(fix[0])
    c0 = orthonormalize(e[a].T @ ref[a] @ mount.T @ orthonormalize(hist.dcm[a]).T)
    return e @ c0 @ hist.dcm, c0, float(t_upd[a])


def truth_errors(cols: dict, table, rows: np.ndarray, mount: np.ndarray, conv: str,
                 increments: bool):
    """Errors against a simulated record's truth (``truth_q`` columns) at the update rows
    (the body's truth is the IMU's turned by ``M``); the instant before the first row takes
    metadata ``truth_initial_q``, and is dropped without it, as is an instant past the last
    row (a rate method holding its last sample). Returns (cols, kept rows)."""
    from sinscli.attitude import dcm_from_quat
    from sinscli.integrators.record import error_columns, initial_from_truth
    from sinscli.io.schemas import TRUTH_Q

    data = table.data
    keep = np.ones(len(rows), dtype=bool)
    if not all(c in data.columns for c in TRUTH_Q):
        return cols, keep
    tq = data[list(TRUTH_Q)].to_numpy(dtype=float)
    true_c = np.full((len(rows), 3, 3), np.nan)
    ok = (rows >= 0) & (rows < len(tq))
    true_c[ok] = dcm_from_quat(tq[rows[ok]])
    before = rows < 0
    if before.any() and table.meta.get("truth_initial_q") is not None:
        true_c[before] = initial_from_truth(table)
        ok |= before
    keep &= ok                       # an instant past the last row has no truth: dropped
    cols = {k: v[keep] for k, v in cols.items()}
    cols.update(error_columns(cols, true_c[keep] @ mount, conv))
    return cols, keep


def reference_errors(cols: dict, ref: np.ndarray, conv: str):
    """(columns, metadata) of the errors against the reference attitude ``ref`` (K, 3, 3),
    NaN where it has no fix: RMS and largest rotation angle over the fixes, and when."""
    from sinscli.integrators.record import REF_ERR_ANGLE, REF_ERRORS, error_columns

    out = error_columns(cols, ref, conv, REF_ERRORS, REF_ERR_ANGLE)
    stats = RefStats()
    stats.add(cols["t"], out)
    return out, stats.info()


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
        from sinscli.integrators.record import REF_ERR_ANGLE

        ang = np.asarray(cols[REF_ERR_ANGLE])
        fix = np.isfinite(ang)
        self.updates += len(ang)
        if not fix.any():
            return
        deg = np.degrees(ang[fix])
        tt = np.asarray(t)[fix]
        self.fixes += int(fix.sum())
        self.sum_sq += float(np.sum(deg ** 2))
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

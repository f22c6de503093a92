"""Independent checks of a calibration on a continuous recording (the real session).

Neither check uses data the estimators fitted:

1. **Gravity norm on quiet windows outside the sections.** Windows where the gyro is as
   quiet as in the static holds, found automatically in the unlabelled stretches, are
   static poses the estimator never saw; there the norm of the calibrated specific force
   must equal g (within noise). Reported before (raw outputs) and after calibration.
2. **Tilt consistency across the transitions between holds.** Integrating the gyro from the
   middle of one static hold to the middle of the next (through the hand motion between
   them, which the estimator never saw) predicts where gravity must point in the second
   hold from where it pointed in the first: ``v_q = C_q^T v_p`` with ``C`` from
   ``C_{k+1} = C_k exp([w_k dt x])``, ``C(t_p) = I``. The angle between the predicted and the
   accelerometer-measured gravity directions tests the gyro bias *and* matrix on unseen
   motion; reported with the raw and the calibrated gyro (accelerometer calibrated in both).

A check that cannot apply says ``not_applicable`` with the reason instead of reporting a
meaningless figure: no quiet window outside the sections (check 1), or no transition
recorded between two holds (check 2: the holds are adjacent in the recording, or the raw
gyro turns under :data:`NO_MOTION_SHARE` of the tilt the accelerometer sees between them —
the motion was cut out, and "predicting" an unchanged gravity would give errors near 180°).
"""

from __future__ import annotations

import numpy as np

#: a transition whose raw gyro turns less than this share of the tilt between its holds
#: was not recorded
NO_MOTION_SHARE = 0.1
#: tilts below this between two holds, deg, do not reveal a missing transition
_MIN_TILT_DEG = 10.0


def _runs(mask: np.ndarray):
    edges = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(int), [0]])))
    return edges.reshape(-1, 2)


def quiet_windows(gyro: np.ndarray, dt: float, limit: float, exclude: list[tuple[int, int]],
                  min_duration_s: float = 2.0, window_s: float = 1.0, margin_s: float = 0.5):
    """Sample ranges [a, b) where a centred moving standard deviation of every gyro axis
    stays below ``limit``, shrunk by ``margin_s`` at each end, at least ``min_duration_s``
    long, and not overlapping any range of ``exclude``."""
    from numpy.lib.stride_tricks import sliding_window_view

    w = max(3, int(round(window_s / dt)))
    if gyro.shape[0] < w:
        return []
    sd = sliding_window_view(gyro, w, axis=0).std(axis=-1).max(axis=-1)     # (N - w + 1,)
    quiet = np.zeros(gyro.shape[0], bool)
    quiet[w // 2: w // 2 + sd.size] = sd < limit
    for a, b in exclude:
        quiet[a:b] = False
    m = int(round(margin_s / dt))
    out = []
    for a, b in _runs(quiet):
        a, b = a + m, b - m
        if (b - a) * dt >= min_duration_s:
            out.append((int(a), int(b)))
    return out


def _integrate(w: np.ndarray, dt: float) -> np.ndarray:
    """``C_N`` from ``C_{k+1} = C_k exp([w_k dt x])``, ``C_0 = I`` (rotation-vector steps)."""
    from sinscli.attitude import dcm_from_rotvec, orthonormalize

    steps = dcm_from_rotvec(w * dt)
    c = np.eye(3)
    for k in range(steps.shape[0]):
        c = c @ steps[k]
    return orthonormalize(c)


def _angle_deg(a: np.ndarray, b: np.ndarray) -> float:
    a = a / np.linalg.norm(a)
    b = b / np.linalg.norm(b)
    return float(np.degrees(np.arctan2(np.linalg.norm(np.cross(a, b)), a @ b)))


def _rms(rows: list[dict], key: str) -> float | None:
    """RMS of ``row[key]`` over ``rows`` (in the rows' unit); None when there are no rows."""
    v = [r[key] for r in rows]
    return float(np.sqrt(np.mean(np.square(v)))) if v else None


def crosscheck(gyro, accel, dt, sections, static_names, accel_est, gyro_est, gravity,
               static_gyro_std):
    """Run both checks; returns a plain dict for the calibration artefact.

    Parameters
    ----------
    gyro, accel : ndarray, shape (N, 3), raw outputs
    dt : float, s
    sections : dict name -> (start, end) row range
    static_names : names of the static holds, in schedule order
    accel_est, gyro_est : TriadEstimate (unbatched)
    gravity : float, m/s^2
    static_gyro_std : ndarray (S, 3), per-sample gyro std of the static holds
    """
    f_cal = accel_est.calibrated(accel)
    w_cal = gyro_est.calibrated(gyro)
    limit = 1.5 * float(np.max(static_gyro_std))
    windows = quiet_windows(gyro, dt, limit, list(sections.values()))
    norm_rows = []
    for a, b in windows:
        raw = float(np.linalg.norm(accel[a:b].mean(axis=0)) - gravity)
        cal = float(np.linalg.norm(f_cal[a:b].mean(axis=0)) - gravity)
        norm_rows.append({"rows": [a, b], "duration_s": (b - a) * dt,
                          "norm_minus_g_before": raw, "norm_minus_g_after": cal,
                          # the gyro bias from the holds, checked on unseen static windows
                          "gyro_mean_norm_before": float(np.linalg.norm(gyro[a:b].mean(axis=0))),
                          "gyro_mean_norm_after": float(np.linalg.norm(w_cal[a:b].mean(axis=0)))})

    holds = sorted((sections[n] for n in static_names), key=lambda r: r[0])
    names_by_start = {sections[n][0]: n for n in static_names}
    tilt_rows, skipped = [], []
    for (a1, b1), (a2, b2) in zip(holds[:-1], holds[1:]):
        pair = {"from": names_by_start[a1], "to": names_by_start[a2]}
        if a2 <= b1:
            skipped.append({**pair, "reason": "no samples between the holds"})
            continue
        m1, m2 = (a1 + b1) // 2, (a2 + b2) // 2
        v1 = f_cal[a1:b1].mean(axis=0)
        v2 = f_cal[a2:b2].mean(axis=0)
        c_raw = _integrate(gyro[m1:m2], dt)
        tilt = _angle_deg(v1, v2)
        turned = float(np.degrees(np.arccos(np.clip((np.trace(c_raw) - 1.0) / 2.0, -1.0, 1.0))))
        if tilt > _MIN_TILT_DEG and turned < NO_MOTION_SHARE * tilt:
            skipped.append({**pair, "reason": f"no rotation recorded between the holds (the "
                                              f"gyro turns {turned:.3g} deg while gravity "
                                              f"turns {tilt:.3g} deg)"})
            continue
        before = _angle_deg(c_raw.T @ v1, v2)
        after = _angle_deg(_integrate(w_cal[m1:m2], dt).T @ v1, v2)
        tilt_rows.append({**pair, "duration_s": (m2 - m1) * dt,
                          "tilt_error_deg_before": before, "tilt_error_deg_after": after})

    norm = {
        "what": "|mean calibrated specific force| - g on quiet windows outside all sections "
                "(not used by the estimator)",
        "gyro_quiet_limit": limit, "windows": norm_rows,
        "rms_before": _rms(norm_rows, "norm_minus_g_before"),
        "rms_after": _rms(norm_rows, "norm_minus_g_after"),
        "gyro_rms_before": _rms(norm_rows, "gyro_mean_norm_before"),
        "gyro_rms_after": _rms(norm_rows, "gyro_mean_norm_after")}
    if not norm_rows:
        norm["not_applicable"] = ("no quiet window of at least 2 s outside the sections (the "
                                  "recording holds still only where the estimator looked)")
    tilt = {
        "what": "angle between the gravity direction in a hold predicted by integrating "
                "the gyro from the previous hold and the one measured (accelerometer "
                "calibrated in both; transitions not used by the estimator)",
        "pairs": tilt_rows,
        "rms_deg_before": _rms(tilt_rows, "tilt_error_deg_before"),
        "rms_deg_after": _rms(tilt_rows, "tilt_error_deg_after")}
    if skipped:
        tilt["pairs_not_applicable"] = skipped
    if not tilt_rows:
        tilt["not_applicable"] = ("no transition between two static holds is in the recording"
                                  if skipped else "fewer than two static holds")
    return {"gravity_norm": norm, "tilt_consistency": tilt}

"""Stand-free multi-pose calibration (D. Tedaldi, A. Pretto, E. Menegatti, "A Robust and
Easy to Implement Method for IMU Calibration without External Equipments", ICRA 2014).

The session: an initial rest of known length, then N hand-placed static poses with
arbitrary hand rotations between them, one continuous recording.

**Accelerometers** (9 parameters). In every static pose the calibrated specific force has
the magnitude of gravity: with ``f = M (U − B)``, ``M`` upper triangular (6 parameters:
three scales, three non-orthogonalities) and ``B`` the bias (3), minimise
``Σ_p (|M (Ū_p − B)| − g)²`` over the pose means ``Ū_p`` (Levenberg–Marquardt). The model
is ``U = B + S f`` with ``S = M⁻¹``; ``M`` upper triangular fixes the three rotational
degrees of freedom the magnitudes cannot see: the calibrated frame has its z axis along the
accelerometer's z sensitive axis and its y axis in the plane of the y and z sensitive axes
(the paper's ``T^a``). The static intervals come from the variance detector
(:mod:`sinscli.statics`), its threshold ``k ς²`` with ``ς²`` the noise measured over the
initial rest and ``k`` chosen, as the paper does, among the multiples
:data:`THRESHOLD_FACTORS` as the one whose fit leaves the smallest residual.

**Gyros** (9 + 3 parameters). The bias is the mean over the initial rest. The 3 × 3 map
``ω = M_g (U_g − B_g)`` (scales and misalignments relative to the calibrated accelerometer
frame) is chosen so that the calibrated rates, integrated over each hand motion, carry the
measured gravity direction of one pose into that of the next: residual
``Rᵀ û_p − û_{p+1}`` with ``R`` the integrated rotation and ``û`` the calibrated, normalised
mean specific force of a pose (the paper integrates with Runge–Kutta 4 on the quaternion;
here each sample's rotation vector is composed exactly, ``exp(ω_n h)``, which is the same
to the integration's order for a rate held over a sample).

Standard errors: from the Jacobian at the solution. Accelerometers: ``cov = s² (JᵀJ)⁻¹``
with ``s²`` the residual variance (``RSS / (m − n)``). Gyros: the sandwich
``(JᵀJ)⁻¹ Jᵀ Σ J (JᵀJ)⁻¹`` with ``Σ`` the residuals' modelled covariance — the pose means'
noise, each pose entering two neighbouring residuals, and the gyro noise measured at rest
integrated over each motion (:func:`~.multipose_motion.residual_covariance`), scaled up
to the observed residual variance when that is larger — plus the share of the
accelerometer's parameter errors (delta method). Both are carried to ``S`` and ``B`` by
the delta method.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from sinscli.calibration.estimators.base import CalibrationError
from sinscli.calibration.multipose_motion import (Moves, covariance, inverse_se,
                                                  residual_covariance, rotate_back, sandwich)

#: multiples k of the rest's noise variance tried as the detector threshold (the paper's 1..10)
THRESHOLD_FACTORS = tuple(float(k) for k in range(1, 11))
#: poses needed besides the initial rest (9 accelerometer parameters)
MIN_POSES = 9
#: a direction counts as visited when some pose's gravity is within this angle of it
COVERAGE_DEG = 60.0
_DIRECTIONS = {"+x": (1, 0, 0), "-x": (-1, 0, 0), "+y": (0, 1, 0), "-y": (0, -1, 0),
               "+z": (0, 0, 1), "-z": (0, 0, -1)}
_UPPER = np.triu_indices(3)


@dataclass
class MultiposeFit:
    """What the multi-pose calibration found.

    Attributes
    ----------
    accel_bias : (3,) B in the accelerometer's output unit.
    accel_matrix : (3, 3) S (output unit per m/s²), upper triangular.
    accel_bias_se, accel_matrix_se : standard errors, same shapes.
    gyro_bias : (3,), gyro_matrix : (3, 3) (output unit per rad/s); ``*_se`` likewise.
    poses : (P, 2) int, rows [start, end) of each static pose, the initial rest first.
    pose_accel : (P, 3) mean raw accelerometer output per pose.
    norm_error : (P,) |calibrated f| − g per pose, m/s².
    direction_before, direction_after : (P−1,) angle (rad) between the gravity direction
        predicted by integrating the gyro over each motion and the one measured at the next
        pose: with the raw outputs taken as SI rates (or the nominal sensitivity), and
        calibrated.
    threshold_factor : the k chosen; threshold : k ς² (the detector's figure), ``scan``:
        per k tried, the poses found and the residual RMS.
    """

    accel_bias: np.ndarray
    accel_matrix: np.ndarray
    accel_bias_se: np.ndarray
    accel_matrix_se: np.ndarray
    gyro_bias: np.ndarray
    gyro_matrix: np.ndarray
    gyro_bias_se: np.ndarray
    gyro_matrix_se: np.ndarray
    poses: np.ndarray
    pose_accel: np.ndarray
    norm_error: np.ndarray
    direction_before: np.ndarray
    direction_after: np.ndarray
    threshold_factor: float
    scan: list = field(default_factory=list)
    notes: list = field(default_factory=list)
    accel_dof: int = 0
    gyro_dof: int = 0
    g_sensitivity: np.ndarray | None = None
    g_sensitivity_se: np.ndarray | None = None


def _upper(p: np.ndarray) -> np.ndarray:
    m = np.zeros((3, 3))
    m[_UPPER] = p
    return m


def _accel_residuals(p, means, g):
    m = _upper(p[3:])
    return np.linalg.norm((means - p[:3]) @ m.T, axis=1) - g


def fit_accel(means: np.ndarray, g: float, m0: np.ndarray, b0: np.ndarray):
    """Least squares ``|M (Ū_p − B)| = g`` over the pose means ``means`` (P, 3).

    Returns ``(B, M, cov, residuals)``: the bias (3,), the upper-triangular M (3, 3), the
    covariance of the 9 parameters ``[B, M[triu]]`` and the residuals (P,) m/s².
    """
    from scipy.optimize import least_squares

    x0 = np.concatenate([b0, m0[_UPPER]])
    sol = least_squares(_accel_residuals, x0, args=(means, g), method="lm", x_scale="jac")
    return sol.x[:3], _upper(sol.x[3:]), covariance(sol), sol.fun


def _direction_residuals(p, moves, up, dt):
    q = moves.rotations(p.reshape(3, 3), dt)
    return (rotate_back(q, up[:-1]) - up[1:]).ravel()


def fit_gyro(moves: Moves, up: np.ndarray, dt: float, m0: np.ndarray):
    """Least squares over the 9 entries of ``M_g``: the integrated motions carry each pose's
    gravity direction ``up`` (P, 3, unit) into the next's. Returns ``(M_g, solution)``
    (scipy's, with ``jac`` and ``fun`` at the optimum)."""
    from scipy.optimize import least_squares

    sol = least_squares(_direction_residuals, m0.ravel(), args=(moves, up, dt), method="lm",
                        x_scale="jac")
    return sol.x.reshape(3, 3), sol


def direction_errors(moves: Moves, up: np.ndarray, dt: float, m: np.ndarray) -> np.ndarray:
    """(M,) angles (rad) between the predicted and the measured gravity direction."""
    r = _direction_residuals(m.ravel(), moves, up, dt).reshape(-1, 3)
    return 2.0 * np.arcsin(np.clip(np.linalg.norm(r, axis=1) / 2.0, 0.0, 1.0))


def _gravity_directions(means, b, m):
    up = (means - b) @ m.T
    return up / np.linalg.norm(up, axis=1, keepdims=True)


def _accel_share(moves, means, b_a, m_a, cov_a, m_g, dt) -> np.ndarray:
    """Covariance the accelerometer's parameter errors add to the gyro's (delta method):
    the gravity directions the gyro is fitted to are calibrated with them, so
    ``dθ_g = −(JᵀJ)⁻¹ Jᵀ (∂r/∂θ_a) dθ_a``."""
    theta = np.concatenate([b_a, m_a[_UPPER]])

    def resid(th, mg):
        up = _gravity_directions(means, th[:3], _upper(th[3:]))
        return _direction_residuals(mg.ravel(), moves, up, dt)

    r0 = resid(theta, m_g)
    j_a = np.empty((r0.size, theta.size))
    for i in range(theta.size):
        h = 1e-6 * max(abs(theta[i]), 1e-3 * np.abs(theta).max())
        t = theta.copy()
        t[i] += h
        j_a[:, i] = (resid(t, m_g) - r0) / h
    j_g = np.empty((r0.size, 9))
    x = m_g.ravel()
    for i in range(9):
        h = 1e-6 * max(abs(x[i]), 1e-3 * np.abs(x).max())
        xx = x.copy()
        xx[i] += h
        j_g[:, i] = (resid(theta, xx.reshape(3, 3)) - r0) / h
    gain = -np.linalg.pinv(j_g.T @ j_g) @ j_g.T @ j_a                  # (9, 9)
    return gain @ cov_a @ gain.T


#: two poses whose raw gravity directions are closer than this count as one direction
DISTINCT_DEG = 10.0


def distinct_directions(means: np.ndarray) -> int:
    """How many distinct directions the pose means (P, 3) point, :data:`DISTINCT_DEG` apart
    (the raw outputs' directions: a bias of a few per cent of g moves them a few degrees)."""
    u = means / np.linalg.norm(means, axis=1, keepdims=True)
    c = np.cos(np.radians(DISTINCT_DEG))
    centres: list[np.ndarray] = []
    for v in u:
        if all(v @ w < c for w in centres):
            centres.append(v)
    return len(centres)


def coverage(up: np.ndarray) -> list[str]:
    """The directions of ±x, ±y, ±z that no pose's gravity comes within
    :data:`COVERAGE_DEG` of (``up``: (P, 3) unit vectors, specific force = up; the raw
    outputs' directions do: the test is coarse)."""
    c = np.cos(np.radians(COVERAGE_DEG))
    return [name for name, d in _DIRECTIONS.items() if not np.any(up @ np.asarray(d) >= c)]


def check_rest(intervals, rest_rows: int, min_rows: int, where: str) -> None:
    """Refuse a session whose first ``rest_rows`` samples the detector does not find static
    (at its most tolerant threshold)."""
    first = intervals[0] if intervals else None
    if first is None or first[0] > min_rows or first[1] < 0.8 * rest_rows:
        found = ("no static stretch at all" if first is None else
                 f"the first static stretch is rows {first[0]}-{first[1]}")
        raise CalibrationError(
            f"{where}: no initial rest: the first {rest_rows} samples (<<initial_rest_s>>) "
            f"are not static ({found}); the multipose method measures the noise and the gyro "
            "bias over an initial rest")


def _rest_is_still(gyro, accel, fs: float, rest_rows: int, detector, where: str) -> None:
    r"""Refuse an initial rest with motion in it: the noise floor measured over it would be
    the motion's, and every threshold would pass. The rest is judged by the detector
    against the record's own floor (its quietest stretches) at the most tolerant
    threshold, :data:`THRESHOLD_FACTORS`\ [-1]."""
    from dataclasses import replace

    from sinscli.static_intervals import is_static
    from sinscli.statics import noise_floor

    det = replace(detector, factor=THRESHOLD_FACTORS[-1])
    ok, figs = is_static(gyro, accel, fs, slice(0, rest_rows), det,
                         noise_floor(gyro, accel, fs, detector=det, where=where))
    if not ok:
        name, f = next((n, f) for n, f in figs.items()
                       if isinstance(f, dict) and f.get("ok") is False)
        raise CalibrationError(
            f"{where}: no initial rest: the first {rest_rows} samples (<<initial_rest_s>>) "
            f"move: {name.replace('_', ' ')} {f['value']:.3g} at {f['row'] / fs:.3g} s, above "
            f"{f['limit']:g} (the record's quietest stretches as the noise); the multipose "
            "method measures the noise and the gyro bias over an initial rest")


def _poses(intervals, rest_rows: int, min_rows: int, trim: int) -> list[tuple[int, int]]:
    """The initial rest, then the static stretches after it at least ``min_rows`` long,
    each less ``trim`` rows at both ends (the detector's half window: a motion that starts
    smoothly is below the threshold for its first samples)."""
    after = [(max(a + trim, rest_rows), b - trim) for a, b in intervals if b - trim > rest_rows]
    return [(0, rest_rows)] + [(a, b) for a, b in after if b - a >= min_rows and a > rest_rows]


def calibrate_multipose(gyro: np.ndarray, accel: np.ndarray, fs: float, rest_s: float,
                        g: float, where: str = "session", accel_scale0: float | None = None,
                        gyro_scale0: float | None = None, pose_min_s: float = 1.0,
                        detector=None, g_sensitivity: bool = False) -> MultiposeFit:
    """Calibrate both triads from a stand-free multi-pose session.

    Parameters
    ----------
    gyro, accel : (N, 3) outputs (rates in rad/s and specific force in m/s², or raw counts).
    fs : sample rate, Hz. rest_s : length of the initial rest, s. g : gravity, m/s².
    accel_scale0, gyro_scale0 : nominal output per SI unit (counts per m/s², per rad/s) for
        the starting point; None: the accelerometer's from the rest's |U| / g, the gyro's
        from a scan of scales (1e-3 … 1e5).
    pose_min_s : a static stretch shorter than this is not a pose.
    detector : :class:`sinscli.statics.StaticDetector` [default: its defaults].
    g_sensitivity : fit the gyro's bias and g-sensitivity together over the rest and the
        poses (:mod:`sinscli.calibration.g_sensitivity`) and remove ``G f`` from the
        motions' rates before the matrix is fitted.

    Raises
    ------
    CalibrationError
        No initial rest (or one that moves), fewer than :data:`MIN_POSES` poses at every
        threshold, poses that leave a direction of ±x, ±y, ±z unvisited (named), or poses
        along fewer than :data:`MIN_POSES` distinct directions (a six-position session).
    """
    from sinscli.static_intervals import static_intervals
    from sinscli.statics import StaticDetector, noise_floor

    # Tedaldi's detector: the accelerometer's variance against the rest's, no mean-rate test
    # (the initial rest fixes the bias the rate test would compare with)
    detector = detector or StaticDetector(window_s=1.0, rate_factor=None)
    dt = 1.0 / fs
    rest_rows = int(round(rest_s * fs))
    min_rows = max(2, int(round(pose_min_s * fs)))
    if rest_rows < 2 or rest_rows >= len(accel):
        raise CalibrationError(f"{where}: <<initial_rest_s>> {rest_s:g} s is not inside the "
                               f"recording ({len(accel) / fs:.4g} s)")
    _rest_is_still(gyro, accel, fs, rest_rows, detector, where)
    floor = noise_floor(gyro, accel, fs, rest=slice(0, rest_rows), detector=detector,
                        where=where)
    trim = int(round(0.5 * detector.window_s * fs))
    rest_mean = accel[:rest_rows].mean(axis=0)
    a0 = accel_scale0 or float(np.linalg.norm(rest_mean)) / g
    check_rest(static_intervals(gyro, accel, fs, detector, floor,
                                factor=THRESHOLD_FACTORS[-1]), rest_rows, min_rows, where)
    scan, best = [], None
    for k in THRESHOLD_FACTORS:
        poses = _poses(static_intervals(gyro, accel, fs, detector, floor, factor=k),
                       rest_rows, min_rows, trim)
        if len(poses) - 1 < MIN_POSES:
            scan.append({"factor": k, "poses": len(poses) - 1, "residual_rms_m_s2": None})
            continue
        means = np.array([accel[a:b].mean(axis=0) for a, b in poses])
        distinct = distinct_directions(means)
        missing = coverage(means / np.linalg.norm(means, axis=1, keepdims=True))
        if distinct < MIN_POSES or missing:
            scan.append({"factor": k, "poses": len(poses) - 1, "directions": distinct,
                         "missing": missing, "residual_rms_m_s2": None})
            continue
        b, m, cov, res = fit_accel(means, g, np.eye(3) / a0, np.zeros(3))
        rms = float(np.sqrt(np.mean(res ** 2)))
        scan.append({"factor": k, "poses": len(poses) - 1, "directions": distinct,
                     "residual_rms_m_s2": rms})
        if best is None or rms < best[0]:
            best = (rms, k, poses, means, b, m, cov, res)
    many = [s for s in scan if s["poses"] >= MIN_POSES]
    if best is None and many:
        top = max(many, key=lambda s: (s["poses"], s["directions"]))
        if top["missing"]:
            raise CalibrationError(
                f"{where}: the {top['poses']} poses do not span the directions: none with "
                f"{', '.join(top['missing'])} within {COVERAGE_DEG:g} deg of up; add poses "
                "with those axes up")
        most = top["directions"]
        raise CalibrationError(
            f"{where}: the static poses point gravity along only {most} distinct directions "
            f"({DISTINCT_DEG:g} deg apart), the multipose method needs at least {MIN_POSES}: "
            "with poses along the axes only (a six-position session) |f| = g cannot tell one "
            "axis from another; add poses between the axes, or calibrate with ferraris or "
            "six_position")
    if best is None:
        most = max(s["poses"] for s in scan)
        raise CalibrationError(
            f"{where}: {most} static pose(s) found after the initial rest (at best, over "
            f"thresholds {THRESHOLD_FACTORS[0]:g}-{THRESHOLD_FACTORS[-1]:g} x the rest's "
            f"noise), the multipose method needs at least {MIN_POSES}")
    _, k, poses, means, b_a, m_a, cov_a, res_a = best
    up = _gravity_directions(means, b_a, m_a)
    b_g = gyro[:rest_rows].mean(axis=0)
    var_bg = gyro[:rest_rows].var(axis=0, ddof=1) / rest_rows
    g_fit = None
    if g_sensitivity:
        from sinscli.calibration.g_sensitivity import fit_g_sensitivity

        f_p = (means - b_a) @ m_a.T
        g_means = np.array([gyro[a:b].mean(axis=0) for a, b in poses])
        b_g, gs, bg_se, gs_se, _ = fit_g_sensitivity(g_means, f_p, where)
        var_bg = bg_se ** 2 if bg_se is not None else var_bg
        g_fit = (gs, gs_se)
        # the motions' rates less G f, f the calibrated specific force of each sample
        gyro = gyro - ((accel - b_a) @ m_a.T) @ gs.T
    moves = Moves(gyro, b_g, poses)
    if gyro_scale0 is None:
        trial = np.geomspace(1e-3, 1e5, 33)
        cost = [np.sum(_direction_residuals((np.eye(3) / s).ravel(), moves, up, dt) ** 2)
                for s in trial]
        gyro_scale0 = float(trial[int(np.argmin(cost))])
    m_g0 = np.eye(3) / gyro_scale0
    before = direction_errors(moves, up, dt, m_g0)
    m_g, sol = fit_gyro(moves, up, dt, m_g0)
    # the pose means' noise (each pose in two residuals) and the gyro noise over each motion
    up_cov = np.empty((len(poses), 3, 3))
    for i, (a, b) in enumerate(poses):
        f = (accel[a:b] - b_a) @ m_a.T
        proj = np.eye(3) - np.outer(up[i], up[i])
        up_cov[i] = proj @ np.cov(f.T) @ proj / ((b - a) * float(f.mean(axis=0) @ up[i]) ** 2)
    w_cov = m_g @ np.diag(gyro[:rest_rows].var(axis=0, ddof=1)) @ m_g.T * dt ** 2
    lengths = np.array([b0 - a1 for (_, a1), (b0, _) in zip(poses[:-1], poses[1:])])
    cov_r = residual_covariance(moves.rotations(m_g, dt), up, up_cov,
                                lengths[:, None, None] * w_cov)
    cov_g = sandwich(sol.jac, sol.fun, cov_r) \
        + _accel_share(moves, means, b_a, m_a, cov_a, m_g, dt)
    after = direction_errors(moves, up, dt, m_g)
    s_a, s_g = np.linalg.inv(m_a), np.linalg.inv(m_g)
    fit = MultiposeFit(
        accel_bias=b_a, accel_matrix=s_a, accel_bias_se=np.sqrt(np.diag(cov_a)[:3]),
        accel_matrix_se=inverse_se(m_a, cov_a[3:, 3:], _UPPER),
        gyro_bias=b_g, gyro_matrix=s_g, gyro_bias_se=np.sqrt(var_bg),
        gyro_matrix_se=inverse_se(m_g, cov_g, np.indices((3, 3)).reshape(2, -1)),
        poses=np.asarray(poses, dtype=int), pose_accel=means, norm_error=res_a,
        direction_before=before, direction_after=after, threshold_factor=k, scan=scan,
        accel_dof=len(poses) - 9, gyro_dof=3 * (len(poses) - 1) - 9)
    if g_fit is not None:
        fit.g_sensitivity, fit.g_sensitivity_se = g_fit
    fit.notes.append(f"threshold {k:g} x the initial rest's noise variance, chosen among "
                     f"{THRESHOLD_FACTORS[0]:g}-{THRESHOLD_FACTORS[-1]:g} as the one with the "
                     "smallest accelerometer residual (Tedaldi et al. 2014)")
    return fit

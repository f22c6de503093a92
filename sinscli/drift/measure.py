"""Measure a method's coning drift by long simulation against exact truth.

The drift is the least-squares slope of the third-angle (yaw) error over a whole number
of oscillation periods (so the periodic part of the error averages out); thesis eq. (12)
makes it dimensionless: δ = (dΔψ/dt) / (θ_m φ_m ω), μ = ω h.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sinscli.errors import SinsError


#: records of more gyro samples than this are integrated in batches (memory bounded by
#: :data:`CHUNK_SAMPLES`, results bit for bit those of one pass)
LONG_SAMPLES = 1 << 21
CHUNK_SAMPLES = 1 << 18


def slope_rows(n_points: int, T: float | None, period: float | None, max_points: int = 4000,
               t: np.ndarray | None = None):
    """The indices :func:`drift_slope` keeps of ``n_points`` instants (``t``, or ``k·T``):
    those within whole periods from the first, decimated to at most about ``max_points``
    (all of them without a period)."""
    if period is None:
        return np.arange(n_points)
    t = T * np.arange(n_points) if t is None else t
    span = t[-1] - t[0]
    whole = np.floor(span / period + 1e-9) * period
    n = int(np.count_nonzero(t <= t[0] + whole + 1e-9 * period)) if whole > 0 else n_points
    return np.arange(0, n, max(1, n // max_points))


def drift_slope(t: np.ndarray, err: np.ndarray, period: float | None,
                harmonics: int = 3, max_points: int = 4000) -> tuple[float, float]:
    """LS slope (rad/s) of ``err`` over whole periods from t[0], and its standard error.

    With a ``period`` the fit also takes out the first ``harmonics`` harmonics of the
    motion: a plain line through a periodic error is biased by ≈ 12·A/(ωL)² even over
    whole periods, far above the drifts of the best methods. Long records are decimated
    to at most ``max_points`` (still ≥ 2·harmonics points per period for the grids used
    here), which changes the slope by far less than its standard error.
    """
    t = np.asarray(t, float)
    err = np.asarray(err, float)
    if period is not None:
        span = t[-1] - t[0]
        if np.floor(span / period + 1e-9) <= 0:
            raise SinsError("record shorter than one oscillation period: no drift to measure")
        keep = slope_rows(len(t), None, period, max_points, t=t)
        t, err = t[keep], err[keep]
    return fit_slope(t, err, period, harmonics)


def fit_slope(t: np.ndarray, err: np.ndarray, period: float | None, harmonics: int = 3):
    """:func:`drift_slope` on instants already chosen (:func:`slope_rows`)."""
    design, gram, gram_pinv = _design(t, period, harmonics)
    try:
        coef = np.linalg.solve(gram, design.T @ err)
    except np.linalg.LinAlgError:
        coef = np.linalg.lstsq(design, err, rcond=None)[0]
    resid = err - design @ coef
    dof = max(len(t) - design.shape[1], 1)
    cov = gram_pinv * (resid @ resid) / dof
    return float(coef[1]), float(np.sqrt(max(cov[1, 1], 0.0)))


#: :func:`_design` of the last instants fitted: the methods of a sweep point that share
#: an update interval fit on the very same instants (a third of a point's time otherwise)
_DESIGNS: dict = {}
_DESIGNS_MAX = 16


def _design(t: np.ndarray, period: float | None, harmonics: int):
    """(design (n, 2 + 2·harmonics kept), its Gram matrix, the Gram's pseudo-inverse) of
    the slope fit on instants ``t`` (read-only; computed as the fit always did, so the
    fit's numbers are the same whether they were kept or not)."""
    t = np.asarray(t, float)
    key = (t.tobytes(), period, harmonics)
    hit = _DESIGNS.get(key)
    if hit is not None:
        return hit
    cols = []
    if period is not None:
        w = 2.0 * np.pi / period
        dt = float(np.median(np.diff(t))) if len(t) > 1 else period
        for k in range(1, harmonics + 1):
            if k * w * dt < 0.9 * np.pi:  # a harmonic above the Nyquist rate aliases
                cols += [np.sin(k * w * t), np.cos(k * w * t)]
    if len(t) < 3 + len(cols):
        raise SinsError("too few attitude updates to fit a drift slope")
    x = t - t.mean()
    design = np.stack([np.ones_like(x), x, *cols], axis=1)
    # normal equations: the columns (1, centred t, harmonics over whole periods) are
    # nearly orthogonal, so this is as accurate as an SVD and ~10x cheaper
    gram = design.T @ design
    hit = (design, gram, np.linalg.pinv(gram))
    for a in hit:
        a.setflags(write=False)
    while len(_DESIGNS) >= _DESIGNS_MAX:
        _DESIGNS.pop(next(iter(_DESIGNS)), None)
    _DESIGNS[key] = hit
    return hit


@dataclass(frozen=True)
class DriftResult:
    method: str
    mu: float              # ω h, rad
    h: float               # s, gyro sample interval
    omega: float           # rad/s
    theta_m: float         # rad
    phi_m: float           # rad
    epsilon: float         # rad
    drift: float           # rad/s, yaw-error slope
    drift_stderr: float    # rad/s
    delta: float           # drift / (θ_m φ_m ω)
    orthonormality: float  # max ‖CᵀC − I‖_F over the run
    updates: int


def samples_needed(method, n_updates: int) -> int:
    """Gyro samples a method consumes for ``n_updates`` updates."""
    if method.input == "increment":
        return n_updates * method.span
    return (n_updates - 1) * method.span + int(max(method.nodes)) + 1


def updates_for(method, period_s: float, h: float, periods: int) -> int:
    """Updates of ``method`` (update interval span·h, h in s) that cover ``periods``
    oscillation periods of ``period_s`` s; at least 3, the fewest a slope fit takes."""
    return max(int(np.ceil(periods * period_s / (method.span * h) - 1e-9)), 3)


def gyro_rows(motion, h: float, i: int, j: int, kind: str) -> np.ndarray:
    """Rows ``i`` … ``j`` − 1 of ``gyro_samples(motion, h, n, kind)``, bit for bit."""
    k = np.arange(i, j, dtype=float)
    if kind == "increment":
        return motion.increments(k * h, (k + 1.0) * h)
    return motion.rate(k * h)


def gyro_for(method, motion, h: float, n_updates: int, cache: dict | None = None):
    """The gyro data a method needs for ``n_updates`` updates of an analytic motion, or
    None when they are more than :data:`LONG_SAMPLES` samples (:func:`coning_drift` then
    makes and integrates them in batches).

    With a ``cache`` dict, one record per gyro kind is made (long enough for every
    method that asks) and sliced, so a sweep computes each motion's increments once.
    """
    from sinscli.motion import gyro_samples

    if method.input in ("increment", "rate"):
        n = samples_needed(method, n_updates)
        if n > LONG_SAMPLES:
            return None
        if cache is None:
            return gyro_samples(motion, h, n, method.input)
        have = cache.get(method.input)
        if have is None or len(have) < n:
            have = gyro_samples(motion, h, n + 8, method.input)
            cache[method.input] = have
        return have[:n]
    t = (np.arange(n_updates)[:, None] + np.asarray(method.nodes)[None, :]) * (method.span * h)
    return motion.rate(t)


def coning_drift(method, theta_m: float, phi_m: float, omega: float, epsilon: float,
                 h: float, periods: int = 10, gyro=None, long_samples: int | None = None
                 ) -> DriftResult:
    """Simulate the thesis coning motion for ``periods`` periods and measure the drift.

    The initial attitude is the exact one; the true yaw is 0, so the computed yaw is the
    error. ``gyro`` may pass precomputed data (as :func:`gyro_for` makes them). A record
    of more than ``long_samples`` (default :data:`LONG_SAMPLES`) gyro samples is made and
    integrated in batches (:class:`sinscli.stream.engine.AttitudeStream`), keeping only the
    updates the slope fit and the orthonormality figure read: the same result, bit for bit,
    in bounded memory.
    """
    from sinscli.attitude import orthonormality_error, yaw_from_elements
    from sinscli.integrators import get_method
    from sinscli.motion import ThesisConing

    m = get_method(method) if isinstance(method, str) else method
    motion = ThesisConing(theta_m, phi_m, omega, epsilon)
    n_updates = updates_for(m, motion.period_s, h, periods)
    limit = LONG_SAMPLES if long_samples is None else long_samples
    T = m.span * h
    if gyro is None and m.input != "analytic" and samples_needed(m, n_updates) > limit:
        t, dcm, sample = _streamed_history(m, motion, h, n_updates)
    else:
        data = gyro_for(m, motion, h, n_updates) if gyro is None else gyro
        t_all, dcm_all, quat = _history(m, data, h, motion.dcm(0.0))
        keep = slope_rows(len(t_all), T, motion.period_s)
        t = t_all[keep]
        if dcm_all is None:       # a quaternion method: only the rows read are converted
            from sinscli.attitude import dcm_from_quat

            dcm = dcm_from_quat(quat[keep])
            sample = dcm_from_quat(np.concatenate([quat[::64], quat[-1:]]))
        else:
            dcm = dcm_all[keep]
            # orthonormality is lost steadily: a sparse sample and the last DCM show its max
            sample = np.concatenate([dcm_all[::64], dcm_all[-1:]])
    slope, se = fit_slope(t, yaw_from_elements(dcm), motion.period_s)
    scale = theta_m * phi_m * omega
    return DriftResult(m.name, omega * h, h, omega, theta_m, phi_m, epsilon, slope, se,
                       slope / scale, float(orthonormality_error(sample).max()), n_updates)


def _history(m, data, h: float, c0: np.ndarray):
    """(t, DCMs or None, quaternions or None) of :func:`sinscli.integrators.integrate` on
    ``data``, a quaternion method's DCMs left unformed."""
    from sinscli.attitude import quat_from_dcm
    from sinscli.integrators.integrate import advance, check_input, frame_step, windows

    check_input(m, m.input)
    v = np.asarray(data, dtype=float) * h if m.input == "analytic" else windows(data, m)
    if m.input == "rate":
        v = v * h
    if len(v) == 0:
        raise SinsError(f"record too short for method {m.name!r} ({len(data)} samples)")
    T = m.span * h
    q0 = None if m.output == "dcm" else quat_from_dcm(c0)
    dcm, quat = advance(m, v, h, c0, q0, frame_step(None, T, "dcm"), frame_step(None, T, "quat"),
                        dcm=False)
    return 0.0 + T * np.arange(len(v) + 1), dcm, quat


def _streamed_history(m, motion, h: float, n_updates: int):
    """(t, DCMs) at the updates the slope fit keeps and the DCMs at every 64th update and
    the last, integrating the gyro record in batches of :data:`CHUNK_SAMPLES` samples."""
    from sinscli.stream.engine import AttitudeStream

    T = m.span * h
    keep = slope_rows(n_updates + 1, T, motion.period_s)
    engine = AttitudeStream(m, h, m.input, motion.dcm(0.0), None)
    n = samples_needed(m, n_updates)
    parts, sparse = [motion.dcm(0.0)[None]], [motion.dcm(0.0)[None]]
    last = None
    for i in range(0, n, CHUNK_SAMPLES):
        j = min(i + CHUNK_SAMPLES, n)
        step = engine.push(gyro_rows(motion, h, i, j, m.input), final=j == n)
        if not len(step.dcm):
            continue
        idx = np.arange(step.first, step.first + len(step.dcm))
        parts.append(step.dcm[np.isin(idx, keep[keep > 0])])
        sparse.append(step.dcm[idx % 64 == 0])
        last = step.dcm[-1:]
    dcm = np.concatenate(parts)
    return T * keep, dcm, np.concatenate(sparse + [last])

"""Simulate a method on an environment's exact motion (:class:`sinscli.motion.MultiConing`)
and measure its drift, for ``sinscli advise --verify`` and the tests.

The drift is the least-squares slope of the yaw error (the true yaw is 0) with sinusoids
taken out at every frequency the motion's second-order error carries: each component's
first three harmonics and the sums and differences of every pair (one period of a single
component would not cover the others; :func:`sinscli.drift.measure.fit_slope` handles one
frequency).
"""

from __future__ import annotations

import numpy as np

from sinscli.errors import SinsError

#: the gyro samples one verification may simulate
MAX_SAMPLES = 1 << 21
#: points of the slope fit (the error history is decimated beyond)
FIT_POINTS = 200_000


def motion_of(components):
    from sinscli.motion import MultiConing

    return MultiConing(tuple(c.theta for c in components), tuple(c.phi for c in components),
                       tuple(c.frequency for c in components),
                       tuple(c.epsilon for c in components))


def fit_frequencies(omegas, span_s: float, dt: float) -> list[float]:
    """Angular frequencies (rad/s) of the periodic yaw error to fit out: harmonics 1–3 of
    each ω and ω_i ± ω_j, those under half a cycle over the record or above 0.9 Nyquist
    of the update interval ``dt`` dropped."""
    w = [float(x) for x in omegas]
    f = {k * x for x in w for k in (1, 2, 3)}
    f |= {a + b for i, a in enumerate(w) for b in w[i + 1:]}
    f |= {abs(a - b) for i, a in enumerate(w) for b in w[i + 1:]}
    lo, hi = np.pi / span_s, 0.9 * np.pi / dt
    return sorted(x for x in f if lo < x < hi)


def multi_slope(t, err, omegas) -> tuple[float, float]:
    """Slope (rad/s) of ``err`` with the sinusoids of :func:`fit_frequencies` removed, and
    its standard error."""
    t = np.asarray(t, float)
    err = np.asarray(err, float)
    step = max(1, len(t) // FIT_POINTS)
    dt = float(t[1] - t[0])
    t, err = t[::step], err[::step]
    x = t - t.mean()
    cols = [np.ones_like(x), x]
    for w in fit_frequencies(omegas, float(t[-1] - t[0]), dt):
        cols += [np.sin(w * t), np.cos(w * t)]
    design = np.stack(cols, axis=1)
    coef, *_ = np.linalg.lstsq(design, err, rcond=None)
    resid = err - design @ coef
    dof = max(len(t) - design.shape[1], 1)
    cov = np.linalg.pinv(design.T @ design) * (resid @ resid) / dof
    return float(coef[1]), float(np.sqrt(max(cov[1, 1], 0.0)))


def simulate(method, components, rate_hz: float, compensated: bool = False,
             periods: int = 20) -> dict:
    """Drift (°/h) of ``method`` at gyro rate ``rate_hz`` on the components' exact motion
    over ``periods`` periods of the slowest one; with ``compensated`` after the thesis's
    compensation (law predictor, one estimate over the record). Keys ``drift_deg_h``,
    ``stderr_deg_h``, ``samples``."""
    from sinscli.advise.environment import DEG_H_PER_RAD_S
    from sinscli.attitude import yaw_from_elements
    from sinscli.drift.measure import samples_needed, updates_for
    from sinscli.integrators import get_method, integrate
    from sinscli.motion import gyro_samples

    m = get_method(method) if isinstance(method, str) else method
    motion = motion_of(components)
    h = 1.0 / float(rate_hz)
    n_upd = max(updates_for(m, motion.period_s, h, periods), 64)
    n = samples_needed(m, n_upd)
    if n > MAX_SAMPLES:
        raise SinsError(f"verification of {m.name} at {rate_hz:g} Hz needs {n} gyro samples "
                        f"({periods} periods of {1 / motion.period_s:g} Hz); at most "
                        f"{MAX_SAMPLES}")
    data = gyro_samples(motion, h, n, m.input)
    hist = integrate(data, h, m, m.input, initial_dcm=motion.dcm(0.0))
    dcm = hist.dcm
    if compensated:
        from sinscli.drift.compensation import compensate

        if m.input == "increment":
            t, rate = np.arange(1, n + 1) * h, data / h
        else:
            t, rate = np.arange(n) * h, data
        dcm, _, _ = compensate(hist.t, dcm, t, rate, m.input, h, m, None, window_s=None)
    slope, se = multi_slope(hist.t, yaw_from_elements(dcm), motion.omega)
    return {"drift_deg_h": slope * DEG_H_PER_RAD_S, "stderr_deg_h": se * DEG_H_PER_RAD_S,
            "samples": n}

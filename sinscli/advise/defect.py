"""How far a DCM method's attitude leaves the rotations over the record: the limit of the
drift laws that reading the yaw from a non-orthogonal matrix sets.

The laws (:mod:`sinscli.drift.laws_multi`) give the yaw's growth per update from the
Floquet exponent of the transition; they are first order in the accumulated error. A
Poisson method that does not orthonormalise multiplies C by a factor A_k with
A_kᵀA_k = I + E_k, E_k = O(|Φ_k|^{n+1}) for n Picard approximations (first order:
E = |Φ|² I − ΦΦᵀ, Φ the update's rotation vector). The defect accumulates, C_kᵀC_k − I ≈
Σ E_j (the body frame turns by the coning amplitude only), and its traceless part is an
unequal scaling of the axes that the yaw read from C's elements sees directly: with
‖dev Σ E‖ ~ 0.4 after 20 periods (poisson-picard-s3n1 at 100 Hz on a 2.4 Hz, 0.12 rad
cone) the simulated drift is 11 % above the law. An isotropic part (a quaternion's norm,
the trace of E) changes no angle.

:func:`defect_growth` evaluates the transitions on the environment's exact gyro data
(:class:`sinscli.motion.MultiConing`) over up to :data:`MAX_UPDATES` updates and scales the
sum to the record. It is an independent, direct measurement, not a law.
"""

from __future__ import annotations

import numpy as np

#: updates whose transitions are evaluated per rate (the sum is scaled to the record)
MAX_UPDATES = 256


def defect_growth(method, components, rate_hz: float, record_s: float) -> float:
    """Spectral norm of the traceless part of Σ_k (A_kᵀA_k − I) over a record of
    ``record_s`` seconds at the gyro rate ``rate_hz`` (Hz); zero for a method whose
    output is a quaternion or rotation vector (normalised or isotropic: no angle
    changes)."""
    from sinscli.advise.verify import motion_of
    from sinscli.integrators import windows
    from sinscli.motion import gyro_samples

    if method.output != "dcm":
        return 0.0
    h = 1.0 / float(rate_hz)
    n_upd = max(int(record_s / (method.span * h)), 1)
    used = min(n_upd, MAX_UPDATES)
    n = used * method.span + int(max(method.nodes)) + 1
    v = windows(gyro_samples(motion_of(components), h, n, method.input), method)[:used]
    if method.input == "rate":                # the transitions take rad (rate × h)
        v = v * h
    a = method.transition(v, h)
    e = np.einsum("kji,kjl->il", a, a) - used * np.eye(3)
    dev = e - np.trace(e) / 3 * np.eye(3)
    return float(np.linalg.norm(dev, 2) * n_upd / used)


def within_rotations(method, components, rates_hz, record_s: float, limit: float
                     ) -> np.ndarray:
    """(n_rates,) bool: :func:`defect_growth` at most ``limit`` at each rate. The defect
    falls as the rate rises (Σ E over the record ∝ h^n for n approximations), so the
    rates are taken from the slowest up and the rest pass once one does."""
    rates = np.asarray(rates_hz, float)
    ok = np.ones(len(rates), bool)
    if method.output != "dcm":
        return ok
    for j in np.argsort(rates):
        if defect_growth(method, components, rates[j], record_s) <= limit:
            break
        ok[j] = False
    return ok

"""Predicted drift of every method at every candidate rate for an environment.

Several components. A method's yaw drift is, at second order in the amplitudes, a
bilinear form in the gyro data averaged over updates (:mod:`sinscli.drift.laws`): products
of a component k with one l ≠ k carry e^{i(ω_k ∓ ω_l) t} and average out, so at second
order D = Σ_k D_k. At fourth order products a_k² a_l² are stationary (e^{i(ω_k − ω_k +
ω_l − ω_l)t}): component l changes component k's fourth-order term. The environment's
drift is therefore the law of the whole motion, :func:`sinscli.drift.laws_multi.multi_drift`
(the normal form on the torus of the components' phases), written as the components' own
laws D_k plus a cross row X = D − Σ_k D_k (:func:`drifts`). Commensurate frequencies
(n·ω = 0 for some |n|₁ ≤ 4: beats, a periodic motion whose drift depends on the initial
phases) have no phase-averaged law: :func:`sinscli.advise.checks.check_commensurate` refuses them; an option
near a resonance n·κ ≈ 2πm (:func:`law_valid`) is not advised.

The budget is judged on the bound (1 + tol) Σ_k |D_k|: the sum's sign depends on the
phases ε_k, which a designer seldom knows, and tol is the relative accuracy assumed of
the laws (``law_tolerance``).

Compensation (:mod:`sinscli.drift.compensation`): the estimator locks to the dominant
component (the largest peak of the in-plane rate periodogram, power ∝ (θ_k² + φ_k²) ω_k²),
predicts that component's drift by the law and subtracts it. What it leaves is the other
components' drifts plus the law's error on the dominant one:
D_comp = Σ_{k≠k*} D_k, bounded by (1 + tol) Σ_{k≠k*} |D_k| + tol |D_k*|.
"""

from __future__ import annotations

import numpy as np

from sinscli.advise.environment import DEG_H_PER_RAD_S


def component_delta(method, mu, comp):
    """δ of ``method`` at μ (array, rad) for one component: the one place the law is
    called, so that a faster or more accurate evaluator can replace it."""
    from sinscli.drift.laws import delta_law

    return np.asarray(delta_law(method, mu, comp.epsilon, comp.theta, comp.phi), float)


def component_drift_deg_h(method, comp, rates_hz) -> np.ndarray:
    """Drift (°/h, signed, yaw error growing > 0) of one component at gyro rates (Hz):
    D = δ(μ = ω/rate) θ_m φ_m ω (:mod:`sinscli.advise.environment`)."""
    rates = np.asarray(rates_hz, float)
    delta = component_delta(method, comp.frequency / rates, comp)
    return delta * comp.theta * comp.phi * comp.frequency * DEG_H_PER_RAD_S


def dominant(components) -> int:
    """Index of the component the coning estimator locks to."""
    power = [(c.theta ** 2 + c.phi ** 2) * c.frequency ** 2 for c in components]
    return int(np.argmax(power))


def drifts(method, components, rates_hz) -> np.ndarray:
    """Drifts (°/h) of ``method``: (n_components, n_rates) for one component, and for
    several (n_components + 1, n_rates), the last row the cross term X = D − Σ_k D_k of
    :func:`sinscli.drift.laws_multi.multi_drift` (so that the rows sum to D)."""
    alone = np.stack([component_drift_deg_h(method, c, rates_hz) for c in components])
    if len(components) == 1:
        return alone
    from sinscli.drift.laws_multi import multi_drift

    rates = np.asarray(rates_hz, float)
    total = multi_drift(method, components, 1.0 / rates).drift_deg_h
    return np.concatenate([alone, (total - alone.sum(axis=0))[None]])


#: methods whose declared words stop at degree 4 although their transition does not: their
#: sixth-order term is incomplete (:mod:`sinscli.drift.laws_fourth`)
NO_SIXTH = ("poisson-trap",)


def drifts_sixth(method, components, rate_hz: float):
    """(rows, valid): the rows of :func:`drifts` at one rate with the sixth-order term of
    every law (:func:`sinscli.drift.laws_multi.multi_drift` with ``order=6``), (n_rows, 1)
    — None for :data:`NO_SIXTH` and for frequencies commensurate at |n|₁ = 5, 6 (the
    fourth-order law stands) — and False at a resonance of the harmonics |n|₁ ≤ 5 that
    the sixth-order mean holds (rows None: the sixth-order term, which matters at
    0.1–0.2 rad, has no average)."""
    from sinscli.drift.laws_multi import multi_drift

    if method.name in NO_SIXTH:
        return None, True
    h = [1.0 / float(rate_hz)]
    whole = multi_drift(method, components, h, order=6, resonance_order=5)
    if whole.commensurate is not None:
        # n·ω = 0 at |n|₁ = 5 or 6 (10 and 40 Hz): a periodic motion whose sixth-order
        # term depends on the initial phases; the fourth-order law (|n|₁ ≤ 4) stands
        return None, True
    if not whole.valid[0]:
        return None, False
    if len(components) == 1:
        return whole.drift_deg_h[None], True
    alone = np.stack([multi_drift(method, [c], h, order=6).drift_deg_h for c in components])
    return np.concatenate([alone, (whole.drift_deg_h - alone.sum(axis=0))[None]]), True


def law_valid(method, components, rates_hz) -> np.ndarray:
    """(n_rates,) bool: no resonance n·κ ≈ 2πm of the law at these rates
    (:func:`sinscli.drift.laws_multi.resonance_free`)."""
    from sinscli.drift.laws_multi import resonance_free

    return resonance_free(method.span, [c.frequency for c in components],
                          1.0 / np.asarray(rates_hz, float))


def summarise(d: np.ndarray, k_dom: int, tol: float) -> dict:
    """Signed sums and bounds (°/h) over the rows of ``d`` (:func:`drifts`; the cross row
    stays in the compensated sums: the estimator subtracts the dominant component's own
    law)."""
    others = np.delete(d, k_dom, axis=0)
    return {"drift_deg_h": d.sum(axis=0),
            "bound_deg_h": (1 + tol) * np.abs(d).sum(axis=0),
            "drift_comp_deg_h": others.sum(axis=0),
            "bound_comp_deg_h": (1 + tol) * np.abs(others).sum(axis=0)
            + tol * np.abs(d[k_dom])}

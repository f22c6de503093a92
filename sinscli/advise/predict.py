"""Predicted drift of every method at every candidate rate for an environment.

Several components. A method's yaw drift is, at second order in the amplitudes, a
bilinear form in the gyro data averaged over updates (:mod:`sinscli.drift.laws`: the
within-update term Σγ_ij v_i × v_j, the chained updates' cross products, the symmetric
defect). With the data a sum of components at ω_k, every product of a component k with
one l ≠ k carries the factor e^{i(ω_k ∓ ω_l) t}, which averages to zero over the record
unless ω_k ∓ ω_l is a multiple of 2π/T (T the update interval: the sampled data alias)
or under 1/L for a record of length L. So at second order the drift is the sum of the
components' drifts, D = Σ_k D_k — for distinct frequencies, commensurate or not. At
fourth order products of four components can be stationary (ω₁ − ω₁ + ω₂ − ω₂ = 0:
component 2's amplitude changes component 1's fourth-order term; ω₁ = 3ω₂ gives another),
so the sum is exact only to second order; ``tests/test_advise.py`` measures what is
left by simulating :class:`sinscli.motion.MultiConing`.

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


def method_list(names):
    from sinscli.errors import ConfigError
    from sinscli.integrators import REGISTRY, get_method

    if tuple(names) == ("all",):
        # an analytic-rate method needs the rate at arbitrary nodes: no gyro gives it
        return [m for m in REGISTRY.values() if m.input != "analytic"]
    out = []
    for n in names:
        try:
            m = get_method(n)
        except Exception:
            raise ConfigError(f"key 'methods': unknown method {n!r} (`sinscli methods` "
                              "lists them)") from None
        if m.input == "analytic":
            raise ConfigError(f"key 'methods': {n!r} needs the analytic rate, not a gyro")
        out.append(m)
    return out


def drifts(method, components, rates_hz) -> np.ndarray:
    """(n_components, n_rates) drifts (°/h) of ``method``."""
    return np.stack([component_drift_deg_h(method, c, rates_hz) for c in components])


def summarise(d: np.ndarray, k_dom: int, tol: float) -> dict:
    """Signed sums and bounds (°/h) over the components of ``d`` (n_components, n)."""
    others = np.delete(d, k_dom, axis=0)
    return {"drift_deg_h": d.sum(axis=0),
            "bound_deg_h": (1 + tol) * np.abs(d).sum(axis=0),
            "drift_comp_deg_h": others.sum(axis=0),
            "bound_comp_deg_h": (1 + tol) * np.abs(others).sum(axis=0)
            + tol * np.abs(d[k_dom])}

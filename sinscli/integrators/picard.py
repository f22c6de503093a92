"""Building blocks shared by the method families: Picard transitions on a rate
polynomial, and the second-order forms (for the drift law) that follow from a fit.

A Picard method fits the rate over one update by a polynomial c = L v
(:mod:`sinscli.integrators.polynomial`) and keeps ``n`` successive approximations of the
kinematic equation; the compiled kernels do the work (:mod:`sinscli.integrators.kernels`).
"""

from __future__ import annotations

import numpy as np

from sinscli.integrators import polynomial as poly
from sinscli.integrators.method import SecondOrderForm


def picard_transition(kernel: str, fit, n: int):
    """Transition f(v, h) running the kernel ``kernel`` of :mod:`kernels` on fit ``fit``."""
    L = poly.as_array(fit)

    def transition(v, h):
        from sinscli.integrators import kernels
        return getattr(kernels, kernel)(np.ascontiguousarray(v), L, n)
    return transition


def poisson_picard_run(fit, n: int):
    """Fused Poisson Picard runner f(v, c0, left) -> (M + 1, 3, 3): transitions and
    their chain in one compiled pass."""
    L = poly.as_array(fit)

    def run(v, c0, left):
        from sinscli.integrators import kernels
        return kernels.poisson_picard_chain(np.ascontiguousarray(v), L, n, c0, left)
    return run


def fit_form(fit, n: int, tau, data: str, symmetric_defect: bool) -> SecondOrderForm:
    """Second-order form of a Picard method on fit ``fit`` with ``n`` approximations.

    α_j = ∫₀¹ ω̃ dx per datum (Σ_m L[m, j]/(m + 1)); γ from the ordered double integral
    (:func:`poly.second_order_weights`), absent for n = 1. With three approximations a
    Poisson method's second-order symmetric defect vanishes and its fourth-order cos ε
    term (coefficient ¼, derived in :mod:`sinscli.drift.laws`) leads.
    """
    L = poly.as_array(fit)
    alpha = np.array([sum(L[m, j] / (m + 1) for m in range(L.shape[0])) for j in range(L.shape[1])])
    gamma = poly.as_array(poly.second_order_weights(fit)) if n >= 2 else np.zeros((L.shape[1],) * 2)
    quartic = 0.25 if (symmetric_defect and n == 3) else 0.0
    return SecondOrderForm(tau=tau, alpha=alpha, gamma=gamma, data=data,
                           symmetric_defect=symmetric_defect, quartic_cos=quartic)


def increment_nodes(s: int) -> np.ndarray:
    """Node times (units of h) of s increments: the middle of each sample interval."""
    return np.arange(s) + 0.5

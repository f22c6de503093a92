"""Methods for the Bortz equation (thesis eq. (9)): a rotation vector φ per update,
chained as quaternions, q_{k+1} = q_k ⊗ q(φ_k).

Coning algorithms φ = Σ Δθ_i + Σ_{i<j} k_ij Δθ_i × Δθ_j — from a rate polynomial (Miller
1983), optimised for classical coning (Ignagni 1990; Lee et al. 1990), and the two-sample
stand-in for Panov's method — and Picard's method of 4th order on the Bortz equation.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from sinscli.integrators import polynomial as poly
from sinscli.integrators.method import Method, SecondOrderForm
from sinscli.integrators.picard import fit_form, increment_nodes, picard_transition
from sinscli.integrators.registry import register

CONING_ORDER = "coning order"
PICARD_ORDER = "approximations"

#: the optimal four-sample set for classical coning as published by Lee et al. (1990) and
#: Ignagni (1990): (232/315)(θ1×θ2 + θ3×θ4) + (46/105)(θ1×θ3 + θ2×θ4) + (18/35) θ1×θ4
#: + (178/315) θ2×θ3 (indices from 0 here)
PUBLISHED_OPTIMAL_S4 = {(0, 1): Fraction(232, 315), (2, 3): Fraction(232, 315),
                        (0, 2): Fraction(46, 105), (1, 3): Fraction(46, 105),
                        (0, 3): Fraction(18, 35), (1, 2): Fraction(178, 315)}


def coning_matrix(s: int, coeffs) -> np.ndarray:
    """K (s×s), K[i, j] = k_ij for i < j, from a {(i, j): k_ij} mapping."""
    K = np.zeros((s, s))
    for (i, j), value in coeffs.items():
        K[i, j] = float(value)
    return K


def _coning_transition(K):
    def transition(v, h):
        from sinscli.integrators import kernels
        return kernels.coning_rotvec(np.ascontiguousarray(v), K)
    return transition


def _one_plus_previous(v, h):
    # φ_k = Δθ_k + (1/12) Δθ_{k−1} × Δθ_k (the classic single-sample-plus-previous
    # algorithm); the first update has no previous increment
    cur = v[:, 0]
    prev = np.concatenate([np.zeros((1, 3)), cur[:-1]], axis=0)
    return cur + np.cross(prev, cur) / 12.0


def _coning(name, s, coeffs, order, description, aliases=()):
    """Register the coning algorithm φ = Σv + Σ_{i<j} k_ij v_i×v_j. Its second-order form:
    Ψ₂ = ½Σγ v_i×v_j, so γ_ij = 2 k_ij; α = 1 for every increment."""
    K = coning_matrix(s, coeffs)
    register(Method(name=name, equation="bortz", input="increment", span=s,
                    nodes=tuple(range(s)), order=order, order_means=CONING_ORDER,
                    output="rotvec", description=description,
                    transition=_coning_transition(K),
                    law=SecondOrderForm(tau=increment_nodes(s), alpha=np.ones(s), gamma=2.0 * K,
                                        data="increment", symmetric_defect=False),
                    aliases=aliases, family="bortz-coning"))


_coning("bortz-1sample", 1, {}, 2, "Rotation vector φ = Δθ (no coning correction).")
register(Method(
    name="bortz-1sample-prev", equation="bortz", input="increment", span=1, nodes=(0,),
    order=2, order_means=CONING_ORDER, output="rotvec",
    description="φ = Δθ_k + (1/12) Δθ_{k−1}×Δθ_k (one sample plus the previous one).",
    transition=_one_plus_previous,
    # the previous increment sits at τ = −½: γ_{prev,cur} = 2/12
    law=SecondOrderForm(tau=(-0.5, 0.5), alpha=(0.0, 1.0), gamma=[[0.0, 2.0 / 12.0], [0.0, 0.0]],
                        data="increment", symmetric_defect=False),
    family="bortz-coning"))
_coning("bortz-2sample", 2, poly.coning_coefficients(poly.increment_fit(2)), 4,
        "Two-sample 4th-order rotation vector, φ = Δθ₁+Δθ₂ + ⅔ Δθ₁×Δθ₂ (Miller 1983); "
        "stand-in for Panov's two-step method (not his formula).", aliases=("panov-standin",))
_coning("bortz-poly-s3", 3, poly.coning_coefficients(poly.increment_fit(3)), 6,
        "3-sample coning algorithm from a degree-2 rate polynomial (Miller 1983; Ignagni "
        "1990 coefficients).")
_coning("bortz-opt-s3", 3, poly.evenly_spread_coning_coefficients(3), 6,
        "3-sample coning algorithm optimised for classical coning (separation sums matched "
        "to O(μ⁶)): (27/40)(Δθ₁×Δθ₂ + Δθ₂×Δθ₃) + (9/20) Δθ₁×Δθ₃.")
_coning("bortz-poly-s4", 4, poly.coning_coefficients(poly.increment_fit(4)), 8,
        "4-sample coning algorithm from a degree-3 rate polynomial (Miller 1983; Ignagni "
        "1990 coefficients).")
_coning("bortz-opt-s4", 4, PUBLISHED_OPTIMAL_S4, 8,
        "4-sample coning algorithm optimised for classical coning, the published set (Lee "
        "et al. 1990; Ignagni 1990): (232/315)(Δθ₁×Δθ₂+Δθ₃×Δθ₄) + (46/105)(Δθ₁×Δθ₃+Δθ₂×Δθ₄) "
        "+ (18/35)Δθ₁×Δθ₄ + (178/315)Δθ₂×Δθ₃.")
_coning("bortz-opt-s4-even", 4, poly.evenly_spread_coning_coefficients(4), 8,
        "4-sample coning algorithm with bortz-opt-s4's separation sums (214/105, 92/105, "
        "54/105) spread evenly over the pairs of each separation: the same small-amplitude "
        "law, other fourth-order amplitude terms.")

for s in range(1, 5):
    fit = poly.increment_fit(s)
    register(Method(
        name=f"bortz-picard-s{s}n4", equation="bortz", input="increment", span=s,
        nodes=tuple(range(s)), order=4, order_means=PICARD_ORDER, output="rotvec",
        description=f"Picard, Bortz equation, 4th order: {s} increment(s)/update, "
                    f"degree-{s - 1} rate polynomial.",
        transition=picard_transition("bortz_picard", fit, 4),
        law=fit_form(fit, 4, increment_nodes(s), "increment", False, rotvec=True),
        family="bortz-picard"))

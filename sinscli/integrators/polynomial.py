"""Exact (rational) rate-polynomial fits over one update, and coning coefficients.

Time inside an update is normalised, x = τ/T ∈ [0, 1]. A method's gyro data for one
update are s vectors v_i (rad): increments, or rate samples multiplied by the sample
interval h. The rate per unit x is approximated by ω̃(x) = Σ_m c_m x^m with
c = L v, where L is built here in exact fractions:

- ``increment`` layout: the polynomial of degree s−1 whose integrals over the s equal
  sub-intervals [(i−1)/s, i/s] equal the s increments;
- ``rate`` layout: the polynomial through rate samples at given nodes (in units of h),
  for an update spanning ``span`` sample intervals (T = span·h).
"""

from __future__ import annotations

from fractions import Fraction
from functools import lru_cache
from math import factorial

import numpy as np


def _solve(a: list[list[Fraction]], b: list[list[Fraction]]) -> list[list[Fraction]]:
    """Exact Gauss–Jordan solve of a X = b (small square systems)."""
    n = len(a)
    m = [row[:] + brow[:] for row, brow in zip(a, b)]
    for col in range(n):
        piv = next(r for r in range(col, n) if m[r][col] != 0)
        m[col], m[piv] = m[piv], m[col]
        p = m[col][col]
        m[col] = [x / p for x in m[col]]
        for r in range(n):
            if r != col and m[r][col] != 0:
                f = m[r][col]
                m[r] = [x - f * y for x, y in zip(m[r], m[col])]
    return [row[n:] for row in m]


@lru_cache(maxsize=None)
def increment_fit(s: int) -> tuple[tuple[Fraction, ...], ...]:
    """L (s×s) with c_m = Σ_i L[m][i] Δθ_i, for ∫_{(i−1)/s}^{i/s} ω̃ dx = Δθ_i."""
    # ∫ x^m over [(i-1)/s, i/s] = (i^{m+1} − (i−1)^{m+1}) / ((m+1) s^{m+1})
    a = [[Fraction(i ** (m + 1) - (i - 1) ** (m + 1), (m + 1) * s ** (m + 1)) for m in range(s)]
         for i in range(1, s + 1)]
    eye = [[Fraction(int(r == c)) for c in range(s)] for r in range(s)]
    return tuple(tuple(row) for row in _solve(a, eye))


@lru_cache(maxsize=None)
def rate_fit(nodes: tuple[int, ...], span: int) -> tuple[tuple[Fraction, ...], ...]:
    """L for the polynomial through rate samples at ``nodes`` (units of h), T = span·h.

    The data are v_j = h·w(t_j); ω̃(x) = T·w = span·v at x_j = node_j/span.
    """
    p = len(nodes)
    xs = [Fraction(nd, span) for nd in nodes]
    a = [[x ** m for m in range(p)] for x in xs]        # Vandermonde: ω̃(x_j) = Σ c_m x_j^m
    rhs = [[Fraction(span) * int(r == c) for c in range(p)] for r in range(p)]
    return tuple(tuple(row) for row in _solve(a, rhs))


def as_array(fit) -> np.ndarray:
    return np.array([[float(x) for x in row] for row in fit], dtype=float)


@lru_cache(maxsize=None)
def second_order_weights(fit) -> tuple[tuple[Fraction, ...], ...]:
    """w_ij with ½∫₀¹ (α × ω̃) dx = ½ Σ_ij w_ij v_i × v_j, α(x) = ∫₀ˣ ω̃.

    From c = L v: ∫₀¹ (x^{a+1}/(a+1)) x^b dx = 1/((a+1)(a+b+2)).
    """
    p = len(fit)
    s = len(fit[0])
    out = [[Fraction(0)] * s for _ in range(s)]
    for a_ in range(p):
        for b_ in range(p):
            k = Fraction(1, (a_ + 1) * (a_ + b_ + 2))
            for i in range(s):
                for j in range(s):
                    out[i][j] += k * fit[a_][i] * fit[b_][j]
    return tuple(tuple(r) for r in out)


def coning_coefficients(fit) -> dict[tuple[int, int], Fraction]:
    """The cross-product form ½Σ w_ij v_i×v_j = Σ_{i<j} k_ij v_i × v_j (k_ij = ½(w_ij − w_ji))."""
    w = second_order_weights(fit)
    s = len(w)
    return {(i, j): (w[i][j] - w[j][i]) / 2 for i in range(s) for j in range(i + 1, s)}


@lru_cache(maxsize=None)
def optimized_separation_sums(s: int) -> tuple[Fraction, ...]:
    """Coefficients K_d (d = 1..s−1) of the s-sample coning correction
    Σ_d K_d Σ_{j−i=d} Δθ_i × Δθ_j that is exact to the highest order under classical
    coning (the class of algorithms of Miller 1983 and Ignagni 1990).

    Under a cone of any small half-angle, the phase-mean of Δθ_i×Δθ_j (z) is
    ∝ 4 sin²(μ/2) sin((j−i)μ), and the exact coning increment over T = s h is
    ∝ ½(sμ − sin sμ) (see :mod:`sinscli.drift.laws`). Matching the Taylor coefficients of
    μ³, μ⁵, …, μ^{2s−1} gives s−1 linear equations for K_d; the residual drift is then
    O(μ^{2s}).
    """
    n = s - 1
    # Taylor coefficient of μ^(2r+3), r = 0..n-1, in 4 sin²(μ/2) sin(dμ) and ½(sμ − sin sμ).
    def sin_coef(k: int, a: Fraction) -> Fraction:  # coefficient of μ^k in sin(aμ)
        if k % 2 == 0:
            return Fraction(0)
        return (-1) ** ((k - 1) // 2) * a ** k / Fraction(factorial(k))

    def sin2half_coef(k: int) -> Fraction:          # 4 sin²(μ/2) = 2 − 2 cos μ
        if k == 0 or k % 2:
            return Fraction(0)
        return Fraction(-2 * (-1) ** (k // 2), factorial(k))

    rows, rhs = [], []
    for r in range(n):
        k = 2 * r + 3
        rows.append([sum(sin2half_coef(q) * sin_coef(k - q, Fraction(d)) for q in range(k + 1))
                     for d in range(1, s)])
        rhs.append([-Fraction(1, 2) * sin_coef(k, Fraction(s))])
    sol = _solve(rows, rhs)
    return tuple(row[0] for row in sol)


def evenly_spread_coning_coefficients(s: int) -> dict[tuple[int, int], Fraction]:
    """k_ij with the optimal separation sums K_d (:func:`optimized_separation_sums`)
    spread evenly over the s − d pairs j − i = d. Any split of a K_d has the same
    small-amplitude law under classical coning; for s = 4 the published optimal set
    splits K_1 unevenly (see :mod:`sinscli.integrators.methods.bortz`)."""
    sums = optimized_separation_sums(s)
    return {(i, j): sums[j - i - 1] / (s - (j - i)) for i in range(s) for j in range(i + 1, s)}


__all__ = ["increment_fit", "rate_fit", "as_array", "second_order_weights",
           "coning_coefficients", "optimized_separation_sums",
           "evenly_spread_coning_coefficients"]

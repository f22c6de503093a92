"""Building blocks shared by the method families: Picard transitions on a rate
polynomial, and the forms of a transition (for the drift laws) that follow from a fit.

A Picard method fits the rate over one update by a polynomial c = L v
(:mod:`sinscli.integrators.polynomial`) and keeps ``n`` successive approximations of the
kinematic equation; the compiled kernels do the work (:mod:`sinscli.integrators.kernels`).

The drift laws need a method's transition as a polynomial in its data to degree 4, written
as *words*: for data letters V_j (the generators [v_j×], or the pure quaternions ½v_j),
``words[r-1][i1, …, ir]`` is the weight of the product V_i1 ⋯ V_ir. The graded algebra
below (lists of 5 weight tensors, degrees 0…4) builds them from a method's own recursion:
Picard's ordered iterated integrals of the fit (:func:`picard_words`), the Bortz equation's
Lie recursion (:func:`bortz_picard_words`) and any explicit rule (RK4, trapezoids: the
rule evaluated on the letters, see :mod:`sinscli.integrators.methods.poisson`).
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


def fit_form(fit, n: int, tau, data: str, symmetric_defect: bool,
             rotvec: bool = False) -> SecondOrderForm:
    """Form of a Picard method on fit ``fit`` with ``n`` approximations.

    α_j = ∫₀¹ ω̃ dx per datum (Σ_m L[m, j]/(m + 1)); γ from the ordered double integral
    (:func:`poly.second_order_weights`), absent for n = 1; the words of degree 3 and 4
    from the ordered triple and quadruple integrals (:func:`picard_words`: terms the
    method keeps only for n ≥ 3, 4) or, for the Bortz equation (``rotvec``), from its Lie
    recursion (:func:`bortz_picard_words`, n = 4).
    """
    L = poly.as_array(fit)
    alpha = np.array([sum(L[m, j] / (m + 1) for m in range(L.shape[0])) for j in range(L.shape[1])])
    gamma = poly.as_array(poly.second_order_weights(fit)) if n >= 2 else np.zeros((L.shape[1],) * 2)

    def higher():
        words = bortz_picard_words(fit, n) if rotvec else picard_words(fit, n)
        return words[2], words[3]
    return SecondOrderForm(tau=tau, alpha=alpha, gamma=gamma, data=data,
                           symmetric_defect=symmetric_defect, higher=higher)


def form_from_words(A, tau, data: str, symmetric_defect: bool) -> SecondOrderForm:
    """The form of a transition given as a graded element A (degrees 0..4) of the letters."""
    return SecondOrderForm(tau=tau, alpha=A[1], gamma=A[2], cubic=A[3], quartic=A[4],
                           data=data, symmetric_defect=symmetric_defect)


# --- the graded free algebra of words (degrees 0..4) -------------------------------------

DEGREE = 4


def graded(p: int, scalar: float = 0.0) -> list[np.ndarray]:
    """The element ``scalar``·1 of the algebra on p letters: weight tensors of degree 0..4."""
    return [np.full((p,) * r, float(scalar) if r == 0 else 0.0) for r in range(DEGREE + 1)]


def letter(j: int, p: int, weight: float = 1.0) -> list[np.ndarray]:
    """weight·V_j."""
    out = graded(p)
    out[1][j] = weight
    return out


def g_add(*terms) -> list[np.ndarray]:
    """Σ c·x over (c, x) pairs."""
    return [sum(c * x[r] for c, x in terms) for r in range(DEGREE + 1)]


def g_mul(a, b) -> list[np.ndarray]:
    """Product (concatenation of words), truncated above degree 4."""
    return [sum(np.multiply.outer(a[i], b[r - i]) for i in range(r + 1))
            for r in range(DEGREE + 1)]


def _long(fit) -> np.ndarray:
    """The fit's exact fractions in extended precision: the words are sums of products of
    its large alternating entries, which lose ~4 digits in double precision."""
    return np.array([[np.longdouble(x.numerator) / np.longdouble(x.denominator) for x in row]
                     for row in fit])


def picard_words(fit, n: int) -> list[np.ndarray]:
    """Words of degree 1..4 of Picard's n approximations for X' = X W(x), W = Σ_m c_m x^m,
    c = L v, over x ∈ [0, 1]: the r-fold ordered integral (x1 < … < xr, earlier factors on
    the left) gives w[i1..ir] = Σ_m Π_k L[m_k, i_k] / Π_k (m_1 + … + m_k + k); degrees
    above n are absent. Returns [w1 (s,), w2 (s, s), w3, w4] (float64, summed in
    extended precision)."""
    L = _long(fit)
    p, s = L.shape
    out, integ, msum = [], np.ones((), dtype=np.longdouble), np.zeros((), dtype=np.longdouble)
    for r in range(1, DEGREE + 1):
        msum = msum[..., None] + np.arange(p)
        integ = integ[..., None] / (msum + r)
        w = integ
        for _ in range(r):  # contract each power index m_k with L[m_k, i_k]
            w = np.tensordot(w, L, axes=([0], [0]))
        out.append(w.astype(float) if r <= n else np.zeros((s,) * r))
    return out


def _x_mul(a, b):
    """Product of two graded elements whose weights are polynomials in x (last axis)."""
    D = a[0].shape[-1]
    out = []
    for r in range(DEGREE + 1):
        acc = 0.0
        for i in range(r + 1):
            x, y = a[i], b[r - i]
            term = np.zeros(x.shape[:-1] + y.shape[:-1] + (D,), dtype=x.dtype)
            for d in range(D):
                if np.any(x[..., d]):
                    term[..., d:] += np.multiply.outer(x[..., d], y[..., :D - d])
            acc = acc + term
        out.append(acc)
    return out


def bortz_picard_words(fit, n: int = 4) -> list[np.ndarray]:
    """Words of [φ×] (a Lie element: [(a×b)×] = [a×][b×] − [b×][a×]) of Picard's method on
    the Bortz equation as the kernel grades it (:func:`kernels.bortz_picard`):
    φ₁ = ∫W, φ₂ = ½∫[φ₁, W], φ₃ = ½∫[φ₂, W] + (1/12)∫[φ₁, [φ₁, W]],
    φ₄ = ½∫[φ₃, W] + (1/12)∫([φ₁, [φ₂, W]] + [φ₂, [φ₁, W]]), evaluated at x = 1."""
    L = _long(fit)
    p, s = L.shape
    D = DEGREE * p + 2
    zero = [np.zeros((s,) * r + (D,), dtype=np.longdouble) for r in range(DEGREE + 1)]
    W = [z.copy() for z in zero]
    W[1][:, :p] = L.T                                  # W[1][i, m] = L[m, i]

    def integral(a):
        out = [np.zeros_like(x) for x in a]
        for r, x in enumerate(a):
            out[r][..., 1:] = x[..., :-1] / np.arange(1, D)
        return out

    def comm(a, b):
        return [u - v for u, v in zip(_x_mul(a, b), _x_mul(b, a))]

    def lin(*terms):
        return [sum(c * x[r] for c, x in terms) for r in range(DEGREE + 1)]

    phi = [integral(W)]
    phi.append(integral(lin((0.5, comm(phi[0], W)))))
    phi.append(integral(lin((0.5, comm(phi[1], W)),
                            (1 / 12, comm(phi[0], comm(phi[0], W))))))
    phi.append(integral(lin((0.5, comm(phi[2], W)),
                            (1 / 12, comm(phi[0], comm(phi[1], W))),
                            (1 / 12, comm(phi[1], comm(phi[0], W))))))
    return [phi[r - 1][r].sum(axis=-1).astype(float) if r <= n else np.zeros((s,) * r)
            for r in range(1, DEGREE + 1)]


def increment_nodes(s: int) -> np.ndarray:
    """Node times (units of h) of s increments: the middle of each sample interval."""
    return np.arange(s) + 0.5

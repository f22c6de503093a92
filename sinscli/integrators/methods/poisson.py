"""Methods for the Poisson equation dC/dt = C [w×] (DCM kept directly, thesis eq. (8)).

Classical rules on rate samples (rectangles, trapezoids, Heun, Runge–Kutta 4) and the
Picard family on increments (the thesis's SAKS3h4 / SAKS4h4 among them) and on rate
samples. Every transition is A_k with C_{k+1} = C_k A_k; each method's second-order form
(α, γ, node times) for the drift law is written out beside it.
"""

from __future__ import annotations

import numpy as np

from sinscli.attitude import skew
from sinscli.integrators import polynomial as poly
from sinscli.integrators.method import Method, SecondOrderForm
from sinscli.integrators.picard import (fit_form, form_from_words, g_add, g_mul, graded,
                                        increment_nodes, letter, picard_transition,
                                        poisson_picard_run)
from sinscli.integrators.registry import register

RULE_ORDER = "rule order"
PICARD_ORDER = "approximations"
_SAKS = {(3, 4): "SAKS3h4", (4, 4): "SAKS4h4"}


def _rect(v, h):
    return np.eye(3) + skew(v[:, 0])


def _trap(v, h):
    # implicit trapezoidal rule, solved exactly since Poisson's equation is linear:
    # C_{k+1} (I − ½W_{k+1}) = C_k (I + ½W_k)
    w0, w1 = skew(0.5 * v[:, 0]), skew(0.5 * v[:, 1])
    eye = np.eye(3)
    return np.linalg.solve(np.swapaxes(eye - w1, -1, -2), np.swapaxes(eye + w0, -1, -2)).swapaxes(-1, -2)


def _heun(v, h):
    # Euler predictor, trapezoidal corrector: A = I + ½W_0 + ½(I + W_0) W_1
    w0, w1 = skew(v[:, 0]), skew(v[:, 1])
    return np.eye(3) + 0.5 * w0 + 0.5 * (np.eye(3) + w0) @ w1


def rk4_dcm(v0, vm, v1):
    """Classical RK4 for dC/dx = C W(x) over x ∈ [0, 1] (W in rad per unit x)."""
    eye = np.eye(3)
    k1 = skew(v0)
    k2 = (eye + 0.5 * k1) @ skew(vm)
    k3 = (eye + 0.5 * k2) @ skew(vm)
    k4 = (eye + k3) @ skew(v1)
    return eye + (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0


def rk4_words(c: float, letters=(0, 1, 2)):
    """The RK4 recursion of :func:`rk4_dcm` evaluated on letters (W = c·V at the nodes
    ``letters``): its words to degree 4 — (W0 + 4Wm + W1)/6, (W0Wm + WmWm + WmW1)/6,
    (W0WmWm + WmWmW1)/12, W0WmWmW1/24."""
    p = max(letters) + 1
    one = graded(p, 1.0)
    w0, wm, w1 = (letter(j, p, c) for j in letters)
    k1 = w0
    k2 = g_mul(g_add((1.0, one), (0.5, k1)), wm)
    k3 = g_mul(g_add((1.0, one), (0.5, k2)), wm)
    k4 = g_mul(g_add((1.0, one), (1.0, k3)), w1)
    return g_add((1.0, one), (1 / 6, k1), (2 / 6, k2), (2 / 6, k3), (1 / 6, k4))


def rk4_form(c: float, tau, symmetric_defect: bool) -> SecondOrderForm:
    """RK4 on a linear equation (:func:`rk4_words`), W = c·v at the nodes (c = T/h, the
    update interval in sample intervals)."""
    return form_from_words(rk4_words(c), tau, "rate", symmetric_defect)


def _trap_words():
    # (I + ½V0)(I − ½V1)⁻¹ = (I + ½V0) Σ_k (½V1)^k
    one = graded(2, 1.0)
    half1 = letter(1, 2, 0.5)
    series, power = one, one
    for _ in range(4):
        power = g_mul(power, half1)
        series = g_add((1.0, series), (1.0, power))
    return g_mul(g_add((1.0, one), (1.0, letter(0, 2, 0.5))), series)


def _trap_beyond(top: int = 8):
    """Its words of degree 5..``top``: (½)^r (V1^r + V0 V1^(r−1))."""
    out = []
    for r in range(5, top + 1):
        w = np.zeros((2,) * r)
        w[(1,) * r] = w[(0,) + (1,) * (r - 1)] = 0.5 ** r
        out.append(w)
    return tuple(out)


def _trap_form():
    f = form_from_words(_trap_words(), (0, 1), "rate", True)
    return SecondOrderForm(tau=f.tau, alpha=f.alpha, gamma=f.gamma, cubic=f.cubic,
                           quartic=f.quartic, data="rate", symmetric_defect=True,
                           beyond=_trap_beyond())


def _classic(name, span, nodes, order, description, transition, law, input="rate"):
    register(Method(name=name, equation="poisson", input=input, span=span, nodes=nodes,
                    order=order, order_means=RULE_ORDER, output="dcm",
                    description=description, transition=transition, law=law,
                    family="poisson-classic"))


_classic("poisson-rect", 1, (0,), 1, "Rectangles (Euler): A = I + h[w_k×], left rate sample.",
         _rect, SecondOrderForm(tau=(0,), alpha=(1.0,), gamma=[[0.0]], data="rate",
                                symmetric_defect=True))
_classic("poisson-trap", 1, (0, 1), 2,
         "Trapezoids (implicit, solved exactly): A = (I + h/2 W_k)(I − h/2 W_{k+1})⁻¹.", _trap,
         _trap_form())
_classic("poisson-heun", 1, (0, 1), 2,
         "Predictor–corrector: Euler predictor, trapezoidal corrector (Heun).", _heun,
         SecondOrderForm(tau=(0, 1), alpha=(0.5, 0.5), gamma=[[0, 0.5], [0, 0]], data="rate",
                         symmetric_defect=True))
# samples at 0, h, 2h; T = 2h, so the rate per unit x is T·w = 2 v
_classic("poisson-rk4", 2, (0, 1, 2), 4,
         "Runge–Kutta 4 over T = 2h: rate samples at t, t+h (mid-step), t+2h.",
         lambda v, h: rk4_dcm(2.0 * v[:, 0], 2.0 * v[:, 1], 2.0 * v[:, 2]),
         rk4_form(2.0, (0, 1, 2), True))
# all nodes at the step start: A = Σ_{j≤4} V0^j/j!
_classic("poisson-rk4-hold", 1, (0,), 4,
         "Runge–Kutta 4 over T = h with one rate sample per step held through the step "
         "(no intra-step rate information).",
         lambda v, h: rk4_dcm(v[:, 0], v[:, 0], v[:, 0]),
         form_from_words(rk4_words(1.0, (0, 0, 0)), (0,), "rate", True))
_classic("poisson-rk4-exact", 1, (0, 0.5, 1), 4,
         "Runge–Kutta 4 over T = h with the exact analytic rate at t, t+h/2, t+h (study).",
         lambda v, h: rk4_dcm(v[:, 0], v[:, 1], v[:, 2]), rk4_form(1.0, (0, 0.5, 1), True),
         input="analytic")

for s in range(1, 5):
    for n in range(1, 5):
        alias = (_SAKS[(s, n)],) if (s, n) in _SAKS else ()
        fit = poly.increment_fit(s)
        register(Method(
            name=f"poisson-picard-s{s}n{n}", equation="poisson", input="increment", span=s,
            nodes=tuple(range(s)), order=n, order_means=PICARD_ORDER, output="dcm",
            description=f"Picard, Poisson DCM: {s} increment(s)/update, degree-{s - 1} rate "
                        f"polynomial, {n} approximation(s)"
                        + (f" ({alias[0]})" if alias else "") + ".",
            transition=picard_transition("poisson_picard", fit, n),
            law=fit_form(fit, n, increment_nodes(s), "increment", True),
            aliases=alias, family="poisson-picard", run=poisson_picard_run(fit, n)))

for s in range(1, 5):
    for n in range(1, 5):
        nodes = tuple(range(s + 1))
        fit = poly.rate_fit(nodes, s)
        register(Method(
            name=f"poisson-picard-rate-s{s}n{n}", equation="poisson", input="rate", span=s,
            nodes=nodes, order=n, order_means=PICARD_ORDER, output="dcm",
            description=f"Picard, Poisson DCM on rate samples: update over {s}h, degree-{s} "
                        f"polynomial through the {s + 1} samples at t..t+{s}h, "
                        f"{n} approximation(s).",
            transition=picard_transition("poisson_picard", fit, n),
            law=fit_form(fit, n, np.asarray(nodes, dtype=float), "rate", True),
            family="poisson-picard-rate", run=poisson_picard_run(fit, n)))

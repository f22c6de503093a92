"""Rate gyros for increment methods: angle increments from rate samples by quadrature over
the actual sample intervals.

An increment method (SAKS3h4 and the other ``input="increment"`` methods) takes the angle
increments ``Δ_k = ∫ w dt`` over ``[t_k, t_{k+1}]``; a MEMS rate gyro gives the rate
``w_k = w(t_k)`` at its time stamps. N rate samples give N − 1 increments, stamped at the
end of their interval ``t_{k+1}``; the initial attitude belongs to ``t_0``. The intervals
``h_k = t_{k+1} − t_k`` are the record's own (a jittered time base is integrated as it is),
and the rate is taken to be the value at the stamp (a sensor whose output is a mean over
its interval is already an increment divided by ``h``: import it as such).

Two rules, per gyro axis (w smooth, ``ξ`` some point of the nodes' span):

``trapezoid`` (second order)
    ``Δ_k = h_k (w_k + w_{k+1}) / 2``. The linear interpolant's remainder is
    ``w''(ξ)/2 (t − t_k)(t − t_{k+1})``, whose integral over the interval is
    ``−w''(ξ) h_k³ / 12``, so the converted increment **exceeds** the exact one by

        ε_k = + h_k³ w''(ξ) / 12.

``cubic`` (fourth order)
    ``Δ_k = ∫ p`` with ``p`` the cubic through the four nearest samples
    ``t_{k−1} … t_{k+2}`` (Lagrange form on the actual stamps, integrated exactly by
    two-point Gauss–Legendre). The remainder ``w''''(ξ)/24 Π_j (t − t_j)`` integrates, on
    a uniform grid (``t = t_k + s h``), to ``w''''/24 · h⁵ ∫₀¹ (s+1) s (s−1)(s−2) ds =
    (11/720) h⁵ w''''``, so

        ε_k = − (11/720) h⁵ w''''(ξ).

    The first and last intervals have a neighbour on one side only: the quadratic
    through three samples, ``∫₀¹ s(s−1)(s−2) ds = 1/4`` (``∫₁² … = −1/4``), gives
    ``ε_0 = −h⁴ w'''/24`` and ``ε_{N−2} = +h⁴ w'''/24`` (third order, two intervals only).

For ``w = A sin(Ωt)`` these are ``ε = −A Ω² h³ sin(Ω t̄)/12`` and
``ε = −(11/720) A Ω⁴ h⁵ sin(Ω t̄)`` at the interval's mid-time ``t̄``, relative errors
``(Ωh)²/12`` and ``(11/720)(Ωh)⁴`` of the increment — what ``tests/test_integrate_pipeline.py``
checks. The leading terms are estimated on the data themselves from the finite differences
of the samples (``w'' ≈ Δ²w / h²``, ``w'''' ≈ Δ⁴w / h⁴``); on noisy data the differences
are dominated by the noise, so the estimate is then an upper bound, not the error.

Effect on a coning drift. Both stencils are symmetric about the interval, so their response
to a sinusoid of ``μ = ω h`` is the exact increment times a real gain ``g(μ)`` (``g − 1 ≈
−(11/720) μ⁴``, cubic; ``−μ²/12``, trapezoid): the converted data of the thesis coning are
the increments of the coning with amplitudes ``g θ_m, g φ_m``, except the mean body z rate
(second order, ``−½ θ_m φ_m ω sin ε``), which is converted exactly instead of scaled by
``g²``. An increment method with the closed-form law ``δ_law(μ)`` then drifts by

    δ = g² δ_law(μ) − ½ (1 − g²) sin ε

— for SAKS3h4 on cubic-converted rates ``≈ (1/80 − 11/720) μ⁴ = −μ⁴/360`` at ε = 90°
(checked by simulation in ``tests/test_integrate_pipeline.py``).

References: Davis & Rabinowitz, *Methods of Numerical Integration*, 2nd ed., §2.1–2.2
(Newton–Cotes remainders); Savage, "Strapdown inertial navigation integration algorithm
design, part 1", J. Guidance 21 (1998) on increments versus rate samples.
"""

from __future__ import annotations

import numpy as np

from sinscli.errors import SinsError

#: rule -> (order of the increment error in h, leading error term, samples needed)
RULES = {
    "trapezoid": (3, "+h^3 w''/12 per interval (second order)", 2),
    "cubic": (5, "-(11/720) h^5 w'''' per interval (fourth order; first and last interval "
                 "-/+ h^4 w'''/24)", 4),
}

_GAUSS = (0.5 - 0.5 / np.sqrt(3.0), 0.5 + 0.5 / np.sqrt(3.0))  # nodes on [0, 1], weights ½


def _lagrange_integral(nodes: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Weights ``W`` (K, n) with ``∫_a^b p = Σ_j W_j w_j`` for the interpolant through
    ``nodes`` (K, n) of degree n − 1 ≤ 3, integrated exactly by 2-point Gauss–Legendre."""
    n = nodes.shape[1]
    out = np.zeros_like(nodes)
    for g in _GAUSS:
        x = a + g * (b - a)                                    # (K,)
        for j in range(n):
            lj = np.ones_like(x)
            for m in range(n):
                if m != j:
                    lj = lj * (x - nodes[:, m]) / (nodes[:, j] - nodes[:, m])
            out[:, j] += 0.5 * (b - a) * lj
    return out


def rates_to_increments(rate: np.ndarray, t: np.ndarray, rule: str = "cubic") -> np.ndarray:
    """Angle increments over the sample intervals from rate samples.

    Parameters
    ----------
    rate : (N, 3) rad/s, the rate at each time stamp.
    t : (N,) s, strictly increasing stamps (the actual, possibly jittered, ones).
    rule : ``"trapezoid"`` or ``"cubic"`` (module docstring: their errors).

    Returns
    -------
    (N − 1, 3) rad, the increment over ``[t_k, t_{k+1}]`` (stamped ``t_{k+1}``).

    Raises
    ------
    SinsError
        An unknown rule, or fewer samples than the rule needs.
    """
    if rule not in RULES:
        raise SinsError(f"rate-to-increment rule {rule!r} is not known; choose one of "
                        f"{', '.join(RULES)}")
    w = np.asarray(rate, dtype=float)
    t = np.asarray(t, dtype=float)
    need = RULES[rule][2]
    if len(t) < need:
        raise SinsError(f"the {rule} rate-to-increment rule needs at least {need} rate "
                        f"samples; the record has {len(t)}")
    h = np.diff(t)
    if rule == "trapezoid":
        return h[:, None] * 0.5 * (w[:-1] + w[1:])
    n = len(t)
    out = np.empty((n - 1, 3))
    # interior intervals k = 1 … n−3: cubic through k−1, k, k+1, k+2
    k = np.arange(1, n - 2)
    if len(k):
        idx = k[:, None] + np.arange(-1, 3)[None, :]
        wts = _lagrange_integral(t[idx], t[k], t[k + 1])
        out[k] = np.einsum("kj,kjc->kc", wts, w[idx])
    # end intervals: quadratic through the three nearest samples
    wts = _lagrange_integral(t[:3][None, :], t[0:1], t[1:2])
    out[0] = wts[0] @ w[:3]
    out[n - 2] = _end_interval(w, t)
    return out


def leading_error_estimate(rate: np.ndarray, t: np.ndarray, rule: str) -> dict:
    """The leading error term of :func:`rates_to_increments` evaluated on the data.

    ``w''`` (trapezoid) or ``w''''`` (cubic) from finite differences of the samples over
    the mean interval; returns the largest per-interval term and the sum of their
    magnitudes (rad, per axis the largest), with what they are. On noisy data the
    differences measure the noise: an upper bound then.
    """
    w = np.asarray(rate, dtype=float)
    t = np.asarray(t, dtype=float)
    h = float(np.mean(np.diff(t))) if len(t) > 1 else 0.0
    if rule == "trapezoid":
        d = np.diff(w, 2, axis=0) / h ** 2 if len(w) > 2 else np.zeros((1, 3))
        term = np.abs(d) * h ** 3 / 12.0
    else:
        d = np.diff(w, 4, axis=0) / h ** 4 if len(w) > 4 else np.zeros((1, 3))
        term = np.abs(d) * 11.0 * h ** 5 / 720.0
    return {"rule": rule, "leading_error": RULES[rule][1],
            "estimated_max_per_interval_rad": float(term.max()) if term.size else 0.0,
            "estimated_sum_rad": float(term.sum(axis=0).max()) if term.size else 0.0,
            "note": "from finite differences of the rate samples (on noisy data an upper "
                    "bound dominated by the noise)"}


class StreamedConversion:
    """:func:`rates_to_increments` over rate samples given in consecutive pieces: ``push``
    returns the increments whose stencils are complete, ``push(..., final=True)`` the rest;
    together they are the one-pass result bit for bit (each interval is computed from the
    same samples by the same vectorised formula: a piece is passed with the samples its
    first interval's stencil needs, and only the intervals of its interior are kept).

    Also accumulates the leading-error estimate of :func:`leading_error_estimate` over the
    pieces, with the record's nominal interval ``h`` for the finite differences.
    """

    #: samples carried from one piece to the next (the cubic's stencil is k−1 … k+2)
    KEEP = 3

    def __init__(self, rule: str, h: float):
        if rule not in RULES:
            raise SinsError(f"rate-to-increment rule {rule!r} is not known; choose one of "
                            f"{', '.join(RULES)}")
        self.rule, self.h = rule, float(h)
        self.order = 2 if rule == "trapezoid" else 4
        self._w = np.empty((0, 3))
        self._t = np.empty(0)
        self._g0 = 0                    # record index of the carried samples' first
        self._first = True              # no interval returned yet
        self._counted = 0               # finite differences counted (record index)
        self._max = 0.0
        self._sum = np.zeros(3)
        self.samples = 0

    def push(self, rate: np.ndarray, t: np.ndarray, final: bool = False) -> np.ndarray:
        w = np.concatenate([self._w, np.asarray(rate, dtype=float)])
        tt = np.concatenate([self._t, np.asarray(t, dtype=float)])
        self.samples += len(rate)
        self._estimate(w)
        lo = 0 if self._first else 1
        if final:
            if self.samples < RULES[self.rule][2]:
                raise SinsError(f"the {self.rule} rate-to-increment rule needs at least "
                                f"{RULES[self.rule][2]} rate samples; the record has "
                                f"{self.samples}")
            if len(w) < 4 and self.rule == "cubic":     # only the record's last interval
                return _end_interval(w, tt)[None]
            return rates_to_increments(w, tt, self.rule)[lo:]
        if len(w) < self.KEEP + 2:
            self._w, self._t = w, tt
            return np.empty((0, 3))
        out = rates_to_increments(w, tt, self.rule)
        hi = len(w) - 2          # the last interval may be the record's: kept for later
        self._first = False
        start = hi - 1           # the next piece's interval 1 is this one's interval hi
        self._w, self._t, self._g0 = w[start:], tt[start:], self._g0 + start
        return out[lo:hi]

    def _estimate(self, w):
        """Count the finite differences of the rule's order not counted yet."""
        k = self.order
        if len(w) <= k:
            return
        d = np.abs(np.diff(w, k, axis=0))[max(self._counted - self._g0, 0):]
        self._counted = self._g0 + len(w) - k
        h = self.h
        term = d * h ** 3 / 12.0 / h ** 2 if k == 2 else d * 11.0 * h ** 5 / 720.0 / h ** 4
        if term.size:
            self._max = max(self._max, float(term.max()))
            self._sum += term.sum(axis=0)

    def estimate(self) -> dict:
        """:func:`leading_error_estimate`'s figures over every piece."""
        return {"rule": self.rule, "leading_error": RULES[self.rule][1],
                "estimated_max_per_interval_rad": self._max,
                "estimated_sum_rad": float(self._sum.max()),
                "note": "from finite differences of the rate samples over the nominal "
                        "interval (on noisy data an upper bound dominated by the noise)"}


def _end_interval(w: np.ndarray, t: np.ndarray) -> np.ndarray:
    """The cubic rule's last interval: the quadratic through the last three samples."""
    n = len(t)
    idx = np.array([n - 3, n - 2, n - 1])
    k = n - 2
    return _lagrange_integral(t[idx][None, :], t[k:k + 1], t[k + 1:k + 2])[0] @ w[idx]

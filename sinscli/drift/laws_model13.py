"""What the two-term drift law (:func:`sinscli.drift.laws.delta_law`) says about the
thesis's refined model (13), δ = k μ^N + g μ^(N+2).

Two readings of "the g the law implies":

* the law's own Taylor series in μ at the amplitude and phase of the fit,
  δ_law = c_N μ^N + c_{N+2} μ^{N+2} + …, so k = c_N, g = c_{N+2} (:func:`law_series`);
  at small μ model (13) is this series cut after two terms;
* the thesis's fitting procedure (:func:`sinscli.drift.sweep.fit_models`: N and k of model
  (11) on μ ≤ 0.1, N rounded, g fitted to the relative residual over the whole grid)
  applied to the law's values on the fit's grid instead of the simulated ones
  (:func:`fitted_on_law`). Over a band reaching μ ≈ 1.9 (Fig. 7: 60 Hz at 200 Hz) the
  powers beyond μ^{N+2} matter and the fitted g is an effective value of the band, not
  c_{N+2}.
"""

from __future__ import annotations

import numpy as np

#: μ range and number of even powers of the least-squares series fit (Chebyshev-spaced
#: points): reproduces the second-order law's exact 1/80 and −13/1680 (SAKS3h4) to 1e-8
SERIES_RANGE = (0.05, 0.6)
SERIES_TERMS = 8


def law_series(method, epsilon: float, theta_m: float, phi_m: float,
               terms: int = SERIES_TERMS) -> tuple[int, np.ndarray]:
    """(N, c): the two-term law δ_law(μ) = Σ_j c_j μ^(N + 2j) at ``epsilon`` (rad) and
    amplitudes ``theta_m``, ``phi_m`` (rad), N its leading power.

    The coefficients come from a least-squares fit of the law (exact in μ) by ``terms``
    even powers over :data:`SERIES_RANGE`; they are exact to ~1e-8 relative for the first
    two (checked against the hand expansion of the second-order law in the tests).
    """
    from sinscli.drift.laws import delta_law, leading_coefficient

    N, _ = leading_coefficient(method, epsilon)
    lo, hi = SERIES_RANGE
    mu = lo + (hi - lo) * 0.5 * (1 + np.cos(np.linspace(0, np.pi, 8 * terms)))
    y = delta_law(method, mu, epsilon, theta_m, phi_m) / mu ** N
    powers = 2 * np.arange(terms)
    c = np.linalg.lstsq(mu[:, None] ** powers, y, rcond=None)[0]
    return N, c


def implied_model13(method, epsilon: float, theta_m: float, phi_m: float) -> dict:
    """{"N", "k", "g"} of model (13) as the leading two terms of the law's series, and
    the same of the second-order law alone ("k2", "g2")."""
    N, c = law_series(method, epsilon, theta_m, phi_m)
    _, c2 = law_series(method, epsilon, 0.0, 0.0)
    return {"N": N, "k": float(c[0]), "g": float(c[1]), "k2": float(c2[0]), "g2": float(c2[1])}


def fitted_on_law(df, fit) -> dict:
    """The thesis's model (11)/(13) fits (:func:`sinscli.drift.sweep.fit_models`) of the
    law column ``delta_law`` of a sweep table ``df`` instead of the simulated δ: every
    grid point with a finite, nonzero law counts as resolved."""
    from sinscli.drift.sweep import fit_models

    law = df.copy()
    ok = np.isfinite(law["delta_law"]) & (law["delta_law"] != 0)
    law = law[ok]
    law["delta"] = law["delta_law"]
    law["drift"] = 1.0
    law["drift_stderr"] = 0.0
    return fit_models(law, fit)

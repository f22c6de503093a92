"""Noise terms identified from an Allan variance curve, each with its uncertainty.

The model (IEEE Std 952-1997 Annex C, eq. C.20; IEEE Std 1293-1998 Annex D; El-Sheimy, Hou
& Niu 2008, IEEE Trans. Instrum. Meas. 57(1)) is a sum of independent terms, each with its
own slope on the log–log Allan deviation plot:

==================  ===================  =======  ==========================
term                σ²(τ)                slope    coefficient (SI, rate u)
==================  ===================  =======  ==========================
quantization        3 Q² / τ²            −1       Q, u·s
white (ARW / VRW)   N² / τ               −1/2     N, u/√Hz
bias instability    (2 ln 2 / π) B²      0        B, u
rate random walk    K² τ / 3             +1/2     K, u/√s
rate ramp           R² τ² / 2            +1       R, u/s
==================  ===================  =======  ==========================

Fit. The squared coefficients ``c`` enter linearly, so they are found by non-negative
least squares on σ̂², in two stages. First weighted, iterated: the weight of a point is the
inverse of its variance ``2 σ⁴_model / ν`` with ``ν`` the EDF of the noise type the current
model says dominates there (:mod:`sinscli.noise.edf`) — weights from the model, not the
data, so that the fit is not pulled towards low points. Then generalised: the estimates at
neighbouring τ share most of their data, and their full covariance Σ, computed from the
fitted spectrum (:func:`sinscli.noise.covariance.avar_covariance`), whitens the residuals
(``L⁻¹``, ``L Lᵀ = Σ``), re-evaluated with the model until it settles. The points may be
limited to a τ range (``fit_min_tau``, ``fit_max_tau``); ``chi2`` / ``dof`` is the fit's
goodness on the whitened residuals.

Uncertainty. ``ĉ_j = g_j·σ̂²`` with ``g_j`` the row of the least-squares map (the term let
free when the non-negative fit leaves it out). Its spread under a hypothesised true value
``c`` is ``√(g_j Σ(c) g_jᵀ)``, Σ scaled with the model the hypothesis implies. The interval
is a Neyman belt on that: ``ĉ_j`` is modelled as ``c χ²_ν/ν`` (the term's own scatter,
``ν = 2c²/var``: Satterthwaite) plus Gaussian scatter from the other terms, and the
interval holds the ``c`` for which ``ĉ_j`` lies in neither tail. A term whose lower limit is
0 is *not resolved*: only its upper limit is claimed (computed with ``ĉ_j ≥ 0``). The
coverage of these intervals is measured on simulated records in
``tests/test_noise_coverage.py``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from sinscli.noise.synth import FLAT

#: term name -> (basis of σ²(τ) per unit c, EDF noise type α, log–log ADEV slope)
TERMS: dict[str, tuple] = {
    "quantization": (lambda t: 3.0 / t ** 2, 2, -1.0),
    "white": (lambda t: 1.0 / t, 0, -0.5),
    "bias_instability": (lambda t: np.full_like(t, FLAT), -1, 0.0),
    "rate_random_walk": (lambda t: t / 3.0, -2, 0.5),
    "rate_ramp": (lambda t: t ** 2 / 2.0, -2, 1.0),
}
TERM_NAMES = tuple(TERMS)


@dataclass
class TermEstimate:
    """One identified term (SI amplitude, e.g. N in rad/s/√Hz)."""

    name: str
    value: float                      # amplitude √ĉ (0 if the fit left it out)
    std: float                        # standard uncertainty of the amplitude
    interval: tuple[float, float]     # (lo, hi) of the amplitude at ``confidence``
    resolved: bool                    # False: only ``interval[1]`` (an upper limit) holds
    dof: float                        # Satterthwaite degrees of freedom of ĉ
    tau_range: tuple[float, float]    # τ (s) where the term is ≥ half of the model σ²
    dominant: bool                    # False: it never is; tau_range is where it peaks
    tau_peak: float                   # τ (s) where its share of σ² is largest


@dataclass
class Identification:
    """Result of :func:`identify`."""

    terms: dict[str, TermEstimate]
    coef: dict[str, float]            # ĉ = amplitude², SI
    cov: np.ndarray                   # covariance of ĉ over ``active`` (order of TERMS)
    active: tuple[str, ...]
    model_avar: np.ndarray            # (P,) fitted σ², NaN at unused points
    alpha: np.ndarray                 # (P,) noise type used for the EDF
    edf: np.ndarray                   # (P,) EDF used
    used: np.ndarray                  # (P,) bool, points in the fit
    confidence: float
    iterations: int
    chi2: float = float("nan")        # goodness of fit: rᵀ Σ⁻¹ r over the fitted points
    dof: int = 0                      # fitted points − terms in the fit
    notes: list[str] = field(default_factory=list)

    @property
    def p_value(self) -> float:
        """P(χ²_dof ≥ chi2): small when the model does not describe the curve."""
        from scipy.stats import chi2

        return float(chi2.sf(self.chi2, self.dof)) if self.dof > 0 else float("nan")


def _basis(tau: np.ndarray, names) -> np.ndarray:
    return np.column_stack([TERMS[n][0](tau) for n in names])


def _fit(phi, y, white, cols):
    """Least squares on the columns ``cols`` after whitening (``white`` @ residual):
    (ĉ, G) with ĉ = G y."""
    a = white @ phi[:, cols]
    scale = np.linalg.norm(a, axis=0)
    g = (np.linalg.pinv(a / scale) / scale[:, None]) @ white
    return g @ y, g


def _nnls(phi, y, white):
    from scipy.optimize import nnls

    a = white @ phi
    scale = np.linalg.norm(a, axis=0)
    sol, _ = nnls(a / scale, white @ y)
    return sol / scale


def _whitener(cov: np.ndarray) -> np.ndarray:
    """``L⁻¹`` with ``L Lᵀ = cov`` (a little diagonal added if it is near singular)."""
    d = np.sqrt(np.diag(cov))
    corr = cov / np.outer(d, d)
    for jitter in (0.0, 1e-10, 1e-8, 1e-6, 1e-4):
        try:
            low = np.linalg.cholesky(corr + jitter * np.eye(len(d)))
            return np.linalg.solve(low, np.eye(len(d))) / d[None, :]
        except np.linalg.LinAlgError:
            continue
    return np.diag(1.0 / d)


_QUANTILES = (np.arange(200) + 0.5) / 200


def _belt_cdf(obs: float, value: float, spread, floor: float) -> float:
    """P(ĉ ≤ obs) if the term's true value is ``value``: ĉ = value·χ²_ν/ν (the term's own
    scatter, ν from its variance) plus Gaussian scatter ``floor`` from the other terms."""
    from scipy.stats import chi2, norm

    own = spread(value) ** 2 - floor ** 2 if value > 0 else 0.0
    if own <= 0:
        return float(norm.cdf((obs - value) / floor)) if floor > 0 else float(obs >= value)
    nu = 2.0 * value ** 2 / own
    if floor <= 1e-9 * math.sqrt(own):
        return float(chi2.cdf(nu * obs / value, nu)) if obs > 0 else 0.0
    x = value * chi2.ppf(_QUANTILES, nu) / nu
    return float(np.mean(norm.cdf((obs - x) / floor)))


def _belt(obs: float, spread, alpha: float) -> tuple[float, float]:
    """Neyman interval (lo, hi) of a squared coefficient from its estimate ``obs``: the
    values for which ``obs`` is not in the upper (lower) ``alpha/2`` tail of
    :func:`_belt_cdf`. ``lo`` is 0 when even a zero term makes ``obs`` likely enough; an
    estimate below zero is taken as zero for ``hi`` (the limit is then the sensitivity of
    the record to the term, never an empty interval)."""
    from scipy.optimize import brentq

    tail = alpha / 2.0
    obs = max(obs, 0.0)
    floor = spread(0.0)
    scale = max(abs(obs), floor, 1e-300)

    def f(v, target):
        return _belt_cdf(obs, v, spread, floor) - target

    lo = 0.0
    if f(0.0, 1.0 - tail) > 0 and obs > 0:
        lo = brentq(f, 0.0, obs, args=(1.0 - tail,), xtol=1e-12 * scale)
    top = max(obs, 0.0) + scale
    for _ in range(200):
        if f(top, tail) < 0:
            break
        top *= 2.0
    bottom = max(obs, 0.0)
    hi = brentq(f, bottom, top, args=(tail,), xtol=1e-12 * scale) if f(bottom, tail) > 0 \
        else bottom
    return lo, hi


def pure_avar(name: str, tau):
    """σ²(τ) of term ``name`` at unit coefficient."""
    return TERMS[name][0](np.asarray(tau, float))


def identify(tau, avar, edf_by_alpha: dict[int, np.ndarray], ms, h: float, n_terms=None,
             terms=TERM_NAMES, confidence: float = 0.683, correlated: bool = True,
             fit_min_tau: float | None = None, fit_max_tau: float | None = None,
             max_iter: int = 50) -> Identification:
    """Fit the noise terms to an Allan variance curve.

    Parameters
    ----------
    tau : ndarray, shape (P,)
        Averaging times, s.
    avar : ndarray, shape (P,)
        Overlapping Allan variance estimates, u² (NaN where none).
    edf_by_alpha : dict
        Noise type α (:data:`sinscli.noise.edf.ALPHAS`) -> EDF of each point, shape (P,).
    ms : ndarray of int, shape (P,)
        Averaging factors (τ / h), for the correlation.
    h : float
        Sample interval, s.
    n_terms : ndarray, shape (P,), optional
        Second differences of the full overlapping estimate per point (all stretches);
        with it the covariance of the points comes from the fitted spectrum
        (:func:`sinscli.noise.covariance.avar_covariance`), without it from the EDF and
        the spectral correlation.
    terms : names of :data:`TERMS` to fit.
    confidence : coverage of the intervals (0.683: "1 σ").
    correlated : use the correlation between points (False: treat them as independent,
        which understates the uncertainty; kept to show by how much).
    fit_min_tau : points below this τ (s) are left out of the fit (a sensor's internal
        low-pass filter bends the first octaves of a real curve below white noise).
    fit_max_tau : points above this τ (s) are left out of the fit (they stay in the
        curve): the last octaves rest on a handful of differences, where the EDF and the
        correlation are least accurate.

    Returns
    -------
    Identification
    """
    from sinscli.noise.covariance import avar_correlation, avar_covariance

    tau = np.asarray(tau, float)
    avar = np.asarray(avar, float)
    ms = np.asarray(ms)
    names = [n for n in TERM_NAMES if n in terms]
    used = np.isfinite(avar) & (avar > 0) & (edf_by_alpha[0] >= 1)
    if fit_max_tau is not None:
        used &= tau <= fit_max_tau
    if fit_min_tau is not None:
        used &= tau >= fit_min_tau
    p_all = len(tau)
    notes: list[str] = []
    if used.sum() < 2:
        raise ValueError("fewer than two Allan variance points to fit")
    t, y, m_used = tau[used], avar[used], ms[used]
    edfs = {a: np.asarray(e, float)[used] for a, e in edf_by_alpha.items()}
    phi = _basis(t, names)

    def point_sd(coef_vec):
        model = np.maximum(phi @ coef_vec, 1e-300)
        share = phi * coef_vec / model[:, None]
        alpha = np.array([TERMS[names[k]][1] for k in np.argmax(share, axis=1)])
        edf = np.select([alpha == a for a in (2, 0, -1)], [edfs[2], edfs[0], edfs[-1]],
                        edfs[-2])
        return model * np.sqrt(2.0 / edf), alpha, edf

    def covariance(coef_vec, sd, alpha, edf):
        coef = {n: float(v) for n, v in zip(names, coef_vec)}
        if not correlated:
            return np.diag(sd ** 2)
        if n_terms is not None:
            return avar_covariance(m_used, h, coef, np.asarray(n_terms, float)[used], edf,
                                   alpha, pure_avar)
        return avar_correlation(m_used, h, coef) * np.outer(sd, sd)

    # 1. weighted fit, weights from the model's EDF variances (iterated)
    sd = y * np.sqrt(2.0 / edfs[0])
    c = np.zeros(len(names))
    it = 0
    for it in range(1, max_iter + 1):
        new = _nnls(phi, y, np.diag(1.0 / sd))
        sd, alpha, edf = point_sd(new)
        done = np.allclose(new, c, rtol=1e-7, atol=0.0)
        c = new
        if done:
            break
    else:
        notes.append(f"the weighted fit did not settle in {max_iter} iterations")
    # 2. generalised least squares with the covariance of the points (twice: the covariance
    # follows the model)
    cov_y = covariance(c, sd, alpha, edf)
    white = np.diag(1.0 / sd)
    if correlated:
        for _ in range(3):
            white = _whitener(cov_y)
            new = _nnls(phi, y, white)
            sd, alpha, edf = point_sd(new)
            done = np.allclose(new, c, rtol=1e-4, atol=0.0)
            c = new
            cov_y = covariance(c, sd, alpha, edf)
            if done:
                break
        white = _whitener(cov_y)
    coef = {n: float(v) for n, v in zip(names, c)}
    active = [k for k in range(len(names)) if c[k] > 0]
    g_act = _fit(phi, y, white, active)[1] if active else np.zeros((0, len(t)))
    cov = g_act @ cov_y @ g_act.T
    model_full = np.full(p_all, np.nan)
    model_full[used] = phi @ c
    sd0 = np.sqrt(np.diag(cov_y))
    rho = cov_y / np.outer(sd0, sd0)
    model0 = phi @ c
    share = phi * c / model0[:, None]
    out: dict[str, TermEstimate] = {}
    for k, name in enumerate(names):
        cols = active if k in active else sorted(active + [k])
        est, g = _fit(phi, y, white, cols)
        row = g[cols.index(k)]
        ck = float(est[cols.index(k)])

        def spread(value, k=k, row=row):
            # standard deviation of ĉ_k if the term's true value were ``value``: the point
            # deviations scale with the model
            m = np.maximum(model0 + (value - c[k]) * phi[:, k], 1e-300)
            d = sd0 * m / model0
            return math.sqrt(max(float(row @ (rho * np.outer(d, d)) @ row), 0.0))

        lo_c, hi_c = _belt(ck, spread, 1.0 - confidence)
        s_hat = spread(max(ck, 0.0))
        resolved = lo_c > 0.0
        sh = share[:, k]
        dom = sh >= 0.5
        peak = int(np.argmax(sh))
        rng_t = (float(t[dom].min()), float(t[dom].max())) if dom.any() else (float(t[peak]),) * 2
        own = spread(ck) ** 2 - spread(0.0) ** 2 if ck > 0 else 0.0
        out[name] = TermEstimate(
            name, math.sqrt(ck) if ck > 0 else 0.0,
            s_hat / (2.0 * math.sqrt(ck)) if resolved else float("nan"),
            (math.sqrt(lo_c), math.sqrt(hi_c)), bool(resolved),
            2.0 * ck ** 2 / own if own > 0 else 0.0, rng_t, bool(dom.any()), float(t[peak]))
    alpha_full = np.zeros(p_all, dtype=int)
    alpha_full[used] = alpha
    edf_full = np.zeros(p_all)
    edf_full[used] = edf
    resid = white @ (y - phi @ c)
    return Identification(out, coef, cov, tuple(names[k] for k in active), model_full,
                          alpha_full, edf_full, used, confidence, it, float(resid @ resid),
                          int(len(t) - len(active)), notes)

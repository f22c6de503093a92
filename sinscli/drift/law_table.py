"""Fast evaluation of the drift law to eighth order in the amplitudes (:func:`law_terms`),
from coefficient functions of μ tabulated once per method, and the law's range of
validity (:func:`validity`).

Structure in ε and the amplitudes. For θ_m = φ_m = a the terms of δ are

    δ = δ₂(μ, ε) + a² c₄(μ, ε) + a⁴ c₆(μ, ε) + a⁶ c₈(μ, ε),

and each c_{2r} is a trigonometric polynomial in ε of degree ≤ 2r − 1: the λ^{2r} drift is
a sum of monomials θ_m^p φ_m^q (p + q = 2r, p, q ≥ 1), each θ_m carrying e^{±iε}. (Were
the drift a pure phase mean, only harmonics ≤ min(p, q) ≤ r would survive; the yaw is
read in the frame of the initial attitude, P(φ₀ = 0), which keeps the others — poisson-rect's
c₄ has a 3ε term of 10 % of its largest.) So δ₂ = A(μ) sin ε + B(μ) cos ε (the closed form of
:mod:`sinscli.drift.laws`, evaluated directly: this is the only order that is a plain
sin/cos combination), c₄ = a₀ + Σ_{n≤3} (a_n cos nε + b_n sin nε), c₆ to 5ε, c₈ to 7ε.
The 33 real coefficient functions of each method (7 + 11 + 15) come from the exact Floquet
evaluation (:func:`sinscli.drift.laws_fourth.thesis_terms` with ``order=8``, at unit
amplitude, where the λ-jets are exact polynomials) at 15 equally spaced ε, which resolve
harmonics ≤ 7 exactly.

Table. They are tabulated on :data:`N_MU` points equally spaced in ln μ over
[:data:`MU_MIN`, :data:`MU_MAX`] (file ``sinscli/drift/data/law_coefficients.npz``, made by
``tools/make_law_table.py``, keyed by a fingerprint of each method's words; a method
whose words changed, or that the file lacks, is tabulated on first use in the process,
~15 s). Between grid points, 4-point Lagrange interpolation in ln μ. Its error, measured
against the direct evaluation midway between nodes over μ = 0.01…0.5 (tests/test_law_table.py):
median 2e-4 of the sum of the terms' magnitudes, worst 3 % for the one-sample methods, and
where δ₂ and δ₄ cancel it is amplified (bortz-poly-s4, ε = 90°, μ = 0.136: δ is 1.5 % of δ₂
and the table's δ misses the simulation by 1.7 %). The table is a design tool's quick
estimate; ``exact=True`` (and :func:`delta_law_full`, the law sweep-coning prints)
evaluates the jets directly. A denser or pole-aware grid is left to do. Outside the range, the
direct evaluation (exact, ~10 ms per μ). Unequal amplitudes θ_m ≠ φ_m are evaluated
directly too (the table holds the θ_m = φ_m combinations only).

Validity. The series in the amplitude converges fast away from resonances: each further
order multiplies by ≈ a² times the ratio of coefficient functions, and the last term
carried (δ₈) bounds the truncation error (the error is the δ₁₀ term, smaller still where
the series converges). Measured against simulation (tests/test_drift_sixth.py): at a =
0.1 rad the eighth-order law holds to 1 % at every resolved point of μ = 0.01…0.5, ε = 0,
45°, 90°, every method (the sixth-order law leaves 3 % at a few points: poisson-picard-s4n4
at ε = 45°, μ ≈ 0.14; the two-term law ~200 points). :func:`validity` flags a
prediction outside the range where |δ₈| exceeds the tolerance of |δ|, or κ = span·μ > 2
(the tested range; beyond it the resonances 3κ, 2κ ≈ 2π of the normal form's divisors
e^{inκ} − 1 come within reach and the series stops converging), or within
:data:`RESONANCE_BAND` of nκ = 2πm (n ≤ 7, :func:`resonance_distance`), where the table's grid does not resolve the
coefficient functions' poles and no phase-averaged law holds over records shorter than
the beat period 2π/|nκ − 2π| updates.
"""

from __future__ import annotations

import hashlib
import threading
from functools import lru_cache
from pathlib import Path

import numpy as np

MU_MIN, MU_MAX, N_MU = 1e-3, 1.0, 121
#: ε samples per period: harmonics ≤ 7 are resolved exactly
N_EPS = 15
NH = 7
ORDERS = (4, 6, 8)
#: harmonics of each tabulated order's coefficient function (≤ r for the order 2r)
HARMONICS = {4: 3, 6: 5, 8: 7}
TABLE_FILE = Path(__file__).with_name("data") / "law_coefficients.npz"
#: a prediction within this distance (rad) of nκ = 2π, n ≤ 4, is flagged by validity
RESONANCE_BAND = 0.15
KAPPA_MAX = 2.0

_LOCK = threading.Lock()


def mu_grid() -> np.ndarray:
    return np.exp(np.linspace(np.log(MU_MIN), np.log(MU_MAX), N_MU))


def fingerprint(method) -> str:
    """Hash of what the law depends on: the method's words, nodes, data kind, span."""
    form = method.law
    h = hashlib.sha1()
    h.update(f"{method.output}|{method.span}|{form.data}|{form.symmetric_defect}".encode())
    h.update(np.asarray(form.tau, float).tobytes())
    for w in form.words(method.output):
        h.update(np.ascontiguousarray(w, dtype=float).tobytes())
    return h.hexdigest()[:16]


def coefficients(method, mu) -> np.ndarray:
    """(len(ORDERS), 15, nμ): per order, the cos/sin coefficients [a₀, a₁, b₁, …, a₇, b₇]
    of its coefficient function at unit amplitude, by the direct evaluation at N_EPS
    phases ε and their discrete Fourier transform (exact for harmonics ≤ 7)."""
    from sinscli.drift.laws_fourth import thesis_terms

    mu = np.atleast_1d(np.asarray(mu, dtype=float))
    eps = 2 * np.pi * np.arange(N_EPS) / N_EPS
    samples = np.stack([np.stack(thesis_terms(method, mu, e, 1.0, 1.0, order=8)[1:])
                        for e in eps], axis=-1)                       # (3, nμ, N_EPS)
    spec = np.fft.fft(samples, axis=-1) / N_EPS
    out = np.zeros((len(ORDERS), 2 * NH + 1, len(mu)))
    out[:, 0] = spec[..., 0].real
    for n in range(1, NH + 1):
        out[:, 2 * n - 1] = 2 * spec[..., n].real
        out[:, 2 * n] = -2 * spec[..., n].imag
    return out


def _pack(c):
    """The harmonics each order has (HARMONICS), flattened: (33, nμ)."""
    return np.concatenate([c[i, :2 * HARMONICS[o] + 1] for i, o in enumerate(ORDERS)])


def _unpack(flat):
    out = np.zeros((len(ORDERS), 2 * NH + 1) + flat.shape[1:])
    k = 0
    for i, o in enumerate(ORDERS):
        n = 2 * HARMONICS[o] + 1
        out[i, :n] = flat[k:k + n]
        k += n
    return out


@lru_cache(maxsize=1)
def _shipped() -> dict:
    if not TABLE_FILE.exists():
        return {}
    with np.load(TABLE_FILE) as z:
        return {k: z[k] for k in z.files}


_TABLES: dict = {}


def method_table(method) -> np.ndarray:
    """(len(ORDERS), 15, N_MU) coefficients of ``method`` on :func:`mu_grid`: from the
    shipped file when its fingerprint matches, else computed (and kept for the process)."""
    got = _TABLES.get((method.name, id(method)))
    if got is not None:
        return got[1]
    name = f"{method.name}|{fingerprint(method)}"
    ship = _shipped()
    with _LOCK:
        table = _unpack(ship[name]) if name in ship else coefficients(method, mu_grid())
        table.setflags(write=False)
        # the method is kept with its table: its id is not reused while the entry lives
        _TABLES[method.name, id(method)] = (method, table)
    return table


def _interp(table, mu):
    """4-point Lagrange interpolation in ln μ of (…, N_MU) rows at ``mu`` (in range)."""
    x = (np.log(mu) - np.log(MU_MIN)) / ((np.log(MU_MAX) - np.log(MU_MIN)) / (N_MU - 1))
    i = np.clip(np.floor(x).astype(int) - 1, 0, N_MU - 4)
    t = x - i                                      # in [0, 3] about nodes i … i + 3
    w = [-(t - 1) * (t - 2) * (t - 3) / 6, t * (t - 2) * (t - 3) / 2,
         -t * (t - 1) * (t - 3) / 2, t * (t - 1) * (t - 2) / 6]
    return sum(wk * table[..., i + k] for k, wk in enumerate(w))


def _harmonic_sum(c, eps):
    """Σ a_n cos nε + b_n sin nε over the 15 coefficients (axis 0 of ``c``)."""
    out = c[0].copy()
    for n in range(1, NH + 1):
        out = out + c[2 * n - 1] * np.cos(n * eps) + c[2 * n] * np.sin(n * eps)
    return out


def law_terms(method, mu, epsilon, theta_m: float = 1.0, phi_m: float | None = None,
              exact: bool = False) -> dict:
    """The terms of the drift law δ = d2 + d4 + d6 + d8, each of the shape of ``mu``.

    Parameters
    ----------
    method : a registered method with a law.
    mu : (…) ω h (rad).
    epsilon : phase shift ε (rad), scalar or broadcastable against ``mu`` (one per
        coning component).
    theta_m, phi_m : amplitudes (rad); ``phi_m`` defaults to ``theta_m``. With the default
        1, d4, d6, d8 are the coefficient functions c₄, c₆, c₈ (δ = d2 + a² d4 + a⁴ d6 + a⁶ d8
        for θ_m = φ_m = a).
    exact : evaluate the jets directly (~10 ms per μ) instead of the table.

    Returns
    -------
    {"d2", "d4", "d6", "d8"}: dimensionless terms of δ = (dψ/dt)/(θ_m φ_m ω), the amplitude
    factors included.
    """
    from sinscli.drift.laws import second_order_form, small_amplitude_delta

    second_order_form(method)
    mu = np.asarray(mu, dtype=float)
    phi_m = theta_m if phi_m is None else phi_m
    eps = np.broadcast_to(np.asarray(epsilon, dtype=float), mu.shape)
    out = {}
    # δ₂ = A sin ε + B cos ε: A, B from the closed form at ε = 90° and 0
    out["d2"] = small_amplitude_delta(method, mu, np.pi / 2) * np.sin(eps) \
        + small_amplitude_delta(method, mu, 0.0) * np.cos(eps)
    for k in ("d4", "d6", "d8"):
        out[k] = np.zeros(mu.shape)
    if theta_m * phi_m == 0:
        return out
    inside = (mu >= MU_MIN) & (mu <= MU_MAX)
    tabled = theta_m == phi_m and not exact
    if tabled and inside.any():
        c = _interp(method_table(method), mu[inside])          # (3, 15, n)
        for i, k in enumerate(("d4", "d6", "d8")):
            out[k][inside] = theta_m ** (2 * i + 2) * _harmonic_sum(c[i], eps[inside])
    direct = ~inside if tabled else np.ones(mu.shape, bool)
    if direct.any():
        from sinscli.drift.laws_fourth import thesis_terms

        for e in np.unique(eps[direct]):
            sel = direct & (eps == e)
            terms = thesis_terms(method, mu[sel], float(e), theta_m, phi_m, order=8)
            for k, t in zip(("d4", "d6", "d8"), terms[1:]):
                out[k][sel] = t
    return out


def delta_law_full(method, mu, epsilon, theta_m: float, phi_m: float | None = None,
                   exact: bool = True):
    """δ to eighth order in the amplitudes (:func:`law_terms` summed, by default evaluated
    directly: the law sweep-coning prints); shape of ``mu``."""
    t = law_terms(method, mu, epsilon, theta_m, phi_m, exact=exact)
    return t["d2"] + t["d4"] + t["d6"] + t["d8"]


def resonance_distance(kappa, n_max: int = 7) -> np.ndarray:
    """min over 1 ≤ n ≤ ``n_max``, m ≥ 1 of |nκ − 2πm| (rad): the small divisors
    e^{inκ} − 1 of the terms to eighth order (n ≤ 7) are poles of their coefficient
    functions, which the table's grid does not resolve."""
    kappa = np.asarray(kappa, dtype=float)
    out = np.full(kappa.shape, np.inf)
    for n in range(1, n_max + 1):
        m = np.maximum(np.round(n * kappa / (2 * np.pi)), 1)
        out = np.minimum(out, np.abs(n * kappa - 2 * np.pi * m))
    return out


def validity(method, mu, epsilon, theta_m: float, phi_m: float | None = None,
             tol: float = 0.01) -> dict:
    """Whether the law's prediction at each μ is inside its range of validity.

    Returns
    -------
    {"valid": bool array, "tail": |d8| / |δ| (the last term carried, a bound on the
    truncation error where the series converges), "kappa": span·μ, "resonance": distance
    (rad) of the nearest nκ = 2πm, n ≤ 7}, each of the shape of ``mu``. Valid: tail ≤
    ``tol``, κ ≤ :data:`KAPPA_MAX` and resonance ≥ :data:`RESONANCE_BAND`.
    """
    t = law_terms(method, mu, epsilon, theta_m, phi_m)
    total = t["d2"] + t["d4"] + t["d6"] + t["d8"]
    with np.errstate(divide="ignore", invalid="ignore"):
        tail = np.where(total != 0, np.abs(t["d8"]) / np.abs(total), np.inf)
    kappa = method.span * np.asarray(mu, dtype=float)
    res = resonance_distance(kappa)
    valid = (tail <= tol) & (kappa <= KAPPA_MAX) & (res >= RESONANCE_BAND)
    return {"valid": valid, "tail": tail, "kappa": kappa, "resonance": res}


def build(methods) -> dict:
    """{name|fingerprint: (33, N_MU)} for ``methods`` (tools/make_law_table.py)."""
    grid = mu_grid()
    return {f"{m.name}|{fingerprint(m)}": _pack(coefficients(m, grid)) for m in methods}

"""Drift law of a multi-component coning motion to fourth order in the amplitudes (cross
terms between components included), exact in every μ_k = ω_k h, for every registered method.

Motion: ψ = 0, θ = Σ_k θ_k sin(ω_k t + ε_k), γ = Σ_k φ_k sin(ω_k t)
(:class:`sinscli.motion.MultiConing`).

Derivation. As in :mod:`sinscli.drift.laws_fourth`, F_{k+1} = F_k H_k with
H_k = C(t_k) A_k C(t_{k+1})ᵀ exactly; now H_k = H(φ_k) depends on the update through the
vector of phases φ = (ω_1 t, …, ω_K t) on the K-torus, which advances by κ = ωT (T = span·h)
per update. The discrete Floquet normal form carries over: H(φ) = P(φ)⁻¹ e^L P(φ + κ) with
P = e^Q periodic on the torus, and order by order in the amplitude scale λ

    L_r = mean over the torus of R_r,   Q̂_{r,n} = R̂_{r,n} / (e^{i n·κ} − 1),  n ∈ Zᴷ \\ {0},

R_r the λ^r term of log(e^Q H(φ) e^{−Q(φ+κ)}) computed with Q's lower terms. This is the
long-record average when the orbit {φ_0 + kκ} fills the torus evenly (κ_1, …, κ_K, 2π
rationally independent on the harmonics that occur, below). The yaw read is that of
laws_fourth with the torus mean (φ_0 = 0: the simulation starts at t = 0 from the exact
attitude). Every product of a component with itself (n_k = +1 − 1) is stationary, so at
λ⁴ the law holds terms ∝ a_j² a_k² (j ≠ k) that no single-component law has: the cross
terms; a term with a component appearing once averages out (except through the initial
attitude error P(φ_0), also included).

Data. The rate's λ^r term is a trigonometric polynomial in φ of total degree ≤ r; rate
samples h w(t + τh) are its values at φ + τμ (μ = ωh); increments are integrated exactly
harmonic by harmonic, ∫ e^{i n·ω t} over an interval of h centred at τh giving
h e^{i τν} sinc(ν/2), ν = n·μ (well defined at ν = 0: a commensurate pair).

Grid. Every jet coefficient of λ^r has harmonics in S_r = {n : |n|₁ ≤ r}. The torus is
sampled on a rank-1 lattice φ_j = 2π j z / M mod 2π (j < M): a trigonometric polynomial
with harmonics in S is recovered from its M values by one FFT if n ↦ n·z mod M is
injective on S (then means, shifts by κ and the divisors are exact, up to rounding). At
order 4 this needs M = 41 points for K = 2 (z = (1, 9)) and M = 147 for K = 3
(z = (1, 19, 67)), instead of 9ᴷ on a tensor grid (9 = 2·4 + 1 phases per axis: the
least that separates harmonics −4…4); order 6: 85 and 455 (13 per axis). K = 1 uses the
16 phases of laws_fourth, so that the law is that of laws_fourth to rounding.

Resonances. The divisors e^{i n·κ} − 1 with 0 < |n|₁ ≤ 4 enter the λ⁴ term (and a
harmonic of R_4 with n·κ ≡ 0 mod 2π does not average out along the orbit). Near
n·κ ≈ 2πm (m = 0: a near-commensurate pair n·ω ≈ 0, beats; m ≠ 0: aliasing against the
update rate) the fourth-order term grows as 1/detune and a record shorter than a few
2π/detune updates does not see the average; at n·κ ≡ 0 exactly (ω_1 = ω_2, ω_2 = 3ω_1, …
commensurate frequencies: the motion is periodic and its drift depends on the initial
phases) there is no phase-averaged law. :func:`multi_drift` reports the smallest detune
and its n, and flags the prediction invalid when a record of ``record_periods`` periods of
the slowest component holds fewer than ``min_beats`` cycles of that harmonic (detune
below min_beats·κ_min/record_periods) or when n·ω = 0 (commensurate).

References: as :mod:`sinscli.drift.laws_fourth`; the rank-1 lattice rule: I. H. Sloan and
S. Joe, "Lattice Methods for Multiple Integration", Oxford 1994.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from sinscli.drift import jets
from sinscli.drift.laws_fourth import _shared, normal_frame, transition, yaw_growth

#: a harmonic n is a resonance when n·κ is nearer a multiple of 2π than this many
#: "beats" over the record: the average needs the record (``record_periods`` periods of
#: the slowest component, κ_min per update) to cover a few cycles of e^{i n·κ k}
MIN_BEATS = 2.0
RECORD_PERIODS = 20.0
DEG_H_PER_RAD_S = 180.0 / math.pi * 3600.0


def harmonics(K: int, order: int) -> np.ndarray:
    """S = {n ∈ Zᴷ : |n|₁ ≤ order}, (|S|, K) integers."""
    r = range(-order, order + 1)
    return np.array([n for n in itertools.product(r, repeat=K) if sum(map(abs, n)) <= order])


@dataclass(frozen=True)
class Lattice:
    """Rank-1 lattice on the K-torus: ``points`` (M, K) rad; ``harm`` (M, K) the harmonic
    n that the FFT's index j carries (n·z ≡ j mod M; zero where none of S does) and
    ``used`` (M,) where one does."""

    z: tuple
    M: int
    points: np.ndarray
    harm: np.ndarray
    used: np.ndarray


@lru_cache(maxsize=None)
def lattice(K: int, order: int = jets.ORDER) -> Lattice:
    """The smallest rank-1 lattice (z = (1, a) for K = 2, Korobov z = (1, a, a², …) mod M
    beyond) whose index map is injective on S; for K = 1 the 16 phases of laws_fourth."""
    if K == 1:
        M, z = jets.N_PHASE, (1,)
        harm = np.round(np.fft.fftfreq(M, 1.0 / M)).astype(int)[:, None]
        return Lattice(z, M, jets.phase_grid()[:, None], harm, np.ones(M, bool))
    s = harmonics(K, order)
    for M in range(len(s), 50 * len(s)):
        a = np.arange(1, M)
        zs = np.stack([a ** 0] + [a] + [a ** p % M for p in range(2, K)], axis=1) % M \
            if K > 2 else np.stack([a ** 0, a], axis=1)
        v = np.sort((s @ zs.T) % M, axis=0)
        ok = np.all(np.diff(v, axis=0) > 0, axis=0)
        if ok.any():
            z = zs[int(np.argmax(ok))]
            break
    else:                                    # pragma: no cover - the loop always finds one
        raise RuntimeError(f"no rank-1 lattice for K={K}, order={order}")
    harm = np.zeros((M, K), int)
    used = np.zeros(M, bool)
    idx = (s @ z) % M
    harm[idx], used[idx] = s, True
    points = 2 * np.pi * ((np.arange(M)[:, None] * z[None, :]) % M) / M
    return Lattice(tuple(int(x) for x in z), M, points, harm, used)


@dataclass(frozen=True)
class MultiMotionJet:
    """The multi-component thesis coning as λ-jets over torus phases (…, K); rates in
    units of ω_ref = ``omega[0]`` (rad/s)."""

    theta: tuple
    phi: tuple
    omega: tuple
    epsilon: tuple
    order: int = jets.ORDER
    readout: str = "yaw"

    def _sum(self, phase, amp, f, shift=None, scale=None):
        out = None
        for k in range(len(self.omega)):
            arg = phase[..., k] if shift is None else phase[..., k] + shift[k]
            term = amp[k] * f(arg) if scale is None else amp[k] * scale[k] * f(arg)
            out = term if out is None else out + term
        return jets.lin(out, self.order)

    def _ratio(self):
        return [w / self.omega[0] for w in self.omega]

    def angles(self, phase):
        return (self._sum(phase, self.theta, np.sin, self.epsilon),
                self._sum(phase, self.phi, np.sin))

    def rate(self, phase):
        """Body rate / ω_ref, (J, *phase.shape[:-1], 3): (θ' cos γ, γ', θ' sin γ)."""
        _, ga = self.angles(phase)
        r = self._ratio()
        dth = self._sum(phase, self.theta, np.cos, self.epsilon, r)
        dga = self._sum(phase, self.phi, np.cos, None, r)
        return np.stack([jets.mul(dth, jets.cos(ga)), dga, jets.mul(dth, jets.sin(ga))], -1)

    def dcm(self, phase):
        """C = R_x(θ) R_y(γ), (J, *phase.shape[:-1], 3, 3)."""
        th, ga = self.angles(phase)
        ct, st, cg, sg = jets.cos(th), jets.sin(th), jets.cos(ga), jets.sin(ga)
        shape = phase.shape[:-1]
        one, zero = jets.const(np.ones(shape), self.order), jets.zeros(shape, self.order)
        rx = np.stack([np.stack([one, zero, zero], -1), np.stack([zero, ct, -st], -1),
                       np.stack([zero, st, ct], -1)], -2)
        ry = np.stack([np.stack([cg, zero, sg], -1), np.stack([zero, one, zero], -1),
                       np.stack([-sg, zero, cg], -1)], -2)
        return jets.matmul(rx, ry)


def _filter(x, mult, axis: int):
    """IFFT(FFT(x) · mult) along the lattice axis ``axis``; ``mult`` (nμ, M) or (M,), its
    μ axis the one just before ``axis``."""
    x = np.moveaxis(x, axis, -1)
    mult = np.asarray(mult)
    if mult.ndim == 2:
        mult = mult.reshape((mult.shape[0],) + (1,) * (x.ndim - axis - 1) + (mult.shape[1],))
    out = np.fft.ifft(np.fft.fft(x, axis=-1) * mult, axis=-1).real
    return np.moveaxis(out, -1, axis)


def _n_kappa(lat: Lattice, kappa):
    """n·κ (nμ, M) for κ (nμ, K)."""
    return kappa @ lat.harm.T.astype(float)


def _shift(x, lat, kappa, axis):
    return _filter(x, np.exp(1j * _n_kappa(lat, kappa)), axis)


def _solve(r, lat, kappa, axis):
    """Zero-mean q with q(φ + κ) − q(φ) = r(φ) − mean r, harmonic by harmonic."""
    nk = _n_kappa(lat, kappa)
    zero = np.all(lat.harm == 0, axis=1) | ~lat.used
    den = np.where(zero, 1.0, np.exp(1j * nk) - 1.0)
    # an exact resonance (den = 0) has no normal form: NaN, flagged by multi_drift
    inv = np.divide(1.0, den, out=np.full(den.shape, np.nan, complex), where=den != 0)
    return _filter(r, np.where(zero, 0.0, inv), axis)


def _data(method, motion, lat, mu):
    """The method's data (J, p, nμ, M, 3) rad at the update-start phases; ``mu`` (nμ, K)."""
    form = method.law
    mu_ref = mu[:, :1]

    def make():
        out = []
        for tau in form.tau:
            if form.data == "rate":
                ph = lat.points[None] + tau * mu[:, None, :]
                out.append(motion.rate(ph) * mu_ref[None, ..., None])
            else:
                nu = _n_kappa(lat, mu)                       # n·μ (nμ, M)
                g = mu_ref * np.exp(1j * tau * nu) * np.sinc(nu / (2 * np.pi))
                w = motion.rate(lat.points)[:, None]         # (J, 1, M, 3)
                out.append(_filter(w, g, axis=2))
        return np.stack(out, axis=1)
    return _shared(("multi-data", motion, lat.M, form.data, tuple(map(float, form.tau)),
                    mu.tobytes()), make)


def floquet(H, lat, kappa):
    """(L (J, nμ, n, n), Q (J, nμ, M, n, n)) of H(φ) = e^{−Q(φ)} e^L e^{Q(φ+κ)}."""
    Q = np.zeros_like(H)
    L = np.zeros_like(H[:, :, 0])
    for r in range(1, len(H)):
        q, h = Q[:r + 1], H[:r + 1]
        M = jets.logm(jets.matmul(jets.matmul(jets.expm(q), h),
                                  jets.expm(-_shift(q, lat, kappa, axis=2))))
        L[r] = np.mean(M[r], axis=1)
        Q[r] = _solve(M[r], lat, kappa, axis=1)
    return L, Q


def drift_per_update(method, motion, h):
    """Jet (J, nh) of the yaw's growth per update (rad) at gyro intervals ``h`` (s)."""
    h = np.atleast_1d(np.asarray(h, dtype=float))
    lat = lattice(len(motion.omega), motion.order)
    mu = h[:, None] * np.asarray(motion.omega, float)[None, :]      # (nh, K)
    kappa = method.span * mu
    c_now = _shared(("multi-dcm", motion, lat.M), lambda: motion.dcm(lat.points)[:, None])
    c_next = _shared(("multi-dcm", motion, lat.M, kappa.tobytes()),
                     lambda: motion.dcm(lat.points[None] + kappa[:, None, :]))
    A = transition(method, _data(method, motion, lat, mu))
    H = jets.matmul(jets.matmul(c_now, A), jets.transpose(c_next))
    L, Q = floquet(H, lat, kappa)
    return np.mean(yaw_growth(*normal_frame(L, Q), c_now), axis=2)


def detune(omega, span: int, h, order: int = jets.ORDER):
    """(d (nh,), n (nh, K)): the least distance of n·κ to a multiple of 2π (rad per
    update) over 0 < |n|₁ ≤ ``order``, and the n that attains it."""
    h = np.atleast_1d(np.asarray(h, float))
    s = harmonics(len(omega), order)
    s = s[np.any(s != 0, axis=1)]
    nk = span * h[:, None] * (s @ np.asarray(omega, float))[None, :]
    d = np.abs(nk - 2 * np.pi * np.round(nk / (2 * np.pi)))
    i = np.argmin(d, axis=1)
    return d[np.arange(len(h)), i], s[i]


def commensurate(omega, order: int = jets.ORDER, rtol: float = 1e-9):
    """An n with 0 < |n|₁ ≤ ``order`` and n·ω = 0 (to ``rtol`` of max ω), or None."""
    s = harmonics(len(omega), order)
    s = s[np.any(s != 0, axis=1)]
    nw = np.abs(s @ np.asarray(omega, float))
    i = int(np.argmin(nw))
    return tuple(int(x) for x in s[i]) if nw[i] <= rtol * max(omega) else None


@dataclass(frozen=True)
class MultiDrift:
    """``drift_rad_s`` / ``drift_deg_h`` (nh,): the law (terms of order 2 … ``order``);
    ``terms`` (order/2, nh) rad/s, the second, fourth (, sixth) order terms; ``valid``
    (nh,) False at a resonance (``detune``, rad per update, too small at harmonic
    ``resonance``: :data:`MIN_BEATS`) or for commensurate frequencies (``commensurate``: the n with n·ω = 0)."""

    drift_rad_s: np.ndarray
    terms: np.ndarray
    valid: np.ndarray
    detune: np.ndarray
    resonance: np.ndarray
    commensurate: tuple | None

    @property
    def drift_deg_h(self) -> np.ndarray:
        return self.drift_rad_s * DEG_H_PER_RAD_S


def multi_motion(components, order: int = jets.ORDER) -> MultiMotionJet:
    """The jet motion of components with ``theta``, ``phi``, ``frequency`` (rad/s),
    ``epsilon`` (:class:`sinscli.advise.environment.Component`)."""
    return MultiMotionJet(tuple(float(c.theta) for c in components),
                          tuple(float(c.phi) for c in components),
                          tuple(float(c.frequency) for c in components),
                          tuple(float(c.epsilon) for c in components), order)


def multi_drift(method, components, h, order: int = jets.ORDER,
                min_beats: float = MIN_BEATS, record_periods: float = RECORD_PERIODS,
                resonance_order: int | None = None) -> MultiDrift:
    """Yaw drift (rad/s, growing > 0) of ``method`` on the components' motion at gyro
    sample intervals ``h`` (s; array): the normal form on the torus of their phases, to
    ``order`` (4, or 6 for the diagnostic sixth-order term) in the amplitudes.
    ``resonance_order``: the harmonics |n|₁ judged for resonances (default ``order``).
    The mean L_r is formed from Q_1 … Q_{r−1}, whose harmonics are |n|₁ ≤ r − 1; a
    near-resonance of |n|₁ = r enlarges only Q_r, the λ^r periodic part (an oscillation
    of the yaw, not its growth): at 5·f₂ − f₁ = 0.6 Hz (f = 75.2, 15.2, 6.8 Hz, 3200 Hz,
    poisson-picard-s3n4, bortz-poly-s4, poisson-picard-s2n4) the sixth-order law is
    within 1.5e-4 of the simulated drift over 20 periods of the slowest component."""
    if method.law is None:
        from sinscli.errors import SinsError

        raise SinsError(f"no second-order form is written out for method {method.name!r}")
    h = np.atleast_1d(np.asarray(h, dtype=float))
    motion = multi_motion(components, order)
    T = method.span * h
    d = drift_per_update(method, motion, h)
    terms = np.stack([d[r] / T for r in range(2, order + 1, 2)])
    det, n = detune(motion.omega, method.span, h, order)
    comm = commensurate(motion.omega, order)
    valid = resonance_free(method.span, motion.omega, h, resonance_order or order,
                           min_beats, record_periods) & np.isfinite(terms).all(axis=0)
    return MultiDrift(terms.sum(axis=0), terms, valid & (comm is None), det, n, comm)


def resonance_free(span: int, omega, h, order: int = jets.ORDER,
                   min_beats: float = MIN_BEATS, record_periods: float = RECORD_PERIODS):
    """(nh,) bool: every harmonic 0 < |n|₁ ≤ ``order`` has n·κ at least
    min_beats·κ_min/record_periods from a multiple of 2π (κ_min the slowest component's
    advance per update, wrapped): a record of ``record_periods`` periods of the slowest
    component sees ≥ ``min_beats`` cycles of each."""
    h = np.atleast_1d(np.asarray(h, float))
    det, _ = detune(omega, span, h, order)
    k = span * h[:, None] * np.asarray(omega, float)[None, :]
    k_min = np.min(np.abs(k - 2 * np.pi * np.round(k / (2 * np.pi))), axis=1)
    return det * record_periods >= min_beats * k_min

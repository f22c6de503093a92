"""Drift laws to fourth order in the amplitudes, exact in μ, for every registered method.

Derivation. Let C_k be the computed attitude after k updates and C(t) the exact one;
write C_k = F_k C(t_k), F the error in the reference frame. With C_{k+1} = C_k A_k
(A_k the method's transition: a DCM factor, or the DCM of its quaternion or rotation
vector),

    F_{k+1} = F_k H_k,   H_k = C(t_k) A_k C(t_{k+1})ᵀ,

exactly. H_k = H(φ_k) depends on the update only through the motion's phase φ_k = ω t_k,
which advances by κ = ωT (T = span·h) per update. Such a product has a discrete Floquet
normal form: a periodic P(φ) and a constant generator L with

    H(φ) = P(φ)⁻¹ e^L P(φ + κ),   so   F_k = P(φ_0)⁻¹ e^{kL} P(φ_k).

Expanded in an amplitude scale λ (θ_m, φ_m ∝ λ; H = I at λ = 0), P = e^Q and the order-r
terms follow one by one: with R_r the λ^r term of log(e^Q H(φ) e^{−Q(φ+κ)}) computed with
Q's lower terms, L_r = mean_φ R_r and Q_r solves Q_r(φ + κ) − Q_r(φ) = R_r − L_r (for each
harmonic n ≠ 0, Q̂_n = R̂_n / (e^{inκ} − 1)). This is the phase average of the chained
updates with every between-update (BCH) term of order ≤ 4 included: the non-orthonormal
(symmetric) part of a Poisson method's H, the first-order gain error of rate methods and
their cross terms are all in R_r. The yaw read from the DCM's elements,
ψ = atan2(−C₀₁, C₁₁) (:func:`sinscli.attitude.yaw_from_elements`), then grows per update by

    dψ/dk = mean_φ ∇ψ(X) : (P(φ_0)⁻¹ L P(φ) C(φ)),   X = P(φ_0)⁻¹ P(φ) C(φ),

(to first order in L, which is O(λ² μ^N); the simulation starts at φ_0 = 0 from the exact
attitude), and δ = (dψ/dk) / (κ θ_m φ_m). Odd orders in λ vanish (λ → −λ is the phase
shift φ → φ + π); the λ² term is the second-order law of :mod:`sinscli.drift.laws` (an
independent derivation of it, compared in the tests), the λ⁴ term the new one.

Every ingredient is exact: the data (rate samples h w(t + τh), increments ∫w dt) and C(t)
are trigonometric functions of the phase, expanded in λ (their λ^r terms are
trigonometric polynomials of degree ≤ r, integrated harmonic by harmonic); A is the
method's own polynomial in its data to degree 4 (its words,
:meth:`sinscli.integrators.SecondOrderForm.words`, from its fit, Picard/Bortz structure or
rule), exponentiated for rotation vectors and normalised for quaternions; means and
shifts over 16 phases are exact for degree ≤ 4 (:mod:`sinscli.drift.jets`). The result is
therefore exact in μ up to rounding (no series in μ is truncated); rounding sets a floor
where the drift of a high-order method is below ~1e-16 relative to the data (for the
4-sample sets, whose δ₄ ∝ μ⁶, below μ ≈ 0.02, where their drift at 0.1 rad is of sixth
order anyway).

Higher orders. The same evaluation with jets to λ⁶ or λ⁸ (``order=6``, ``8``) gives the
sixth- and eighth-order terms, complete for every registered method: their transitions
are polynomials of degree ≤ 4 in the data, and the trapezoidal rule declares its words to
degree 8 (:attr:`sinscli.integrators.SecondOrderForm.beyond`). Past order 7 the phase
grid grows (:func:`sinscli.drift.jets.n_phase`: 2·order + 2 phases keep the means and
shifts exact). :func:`delta_law` here stays δ₂ + δ₄; the law to eighth order, tabulated
for speed, is :mod:`sinscli.drift.law_table` (the one sweep-coning prints), within 1 % of
the simulation at 0.1 rad wherever it resolves the drift (tests/test_drift_sixth.py).

Classical cone. The same, with C(t) the cone's attitude and the error read as F's
rotation about z, ½(F₁₀ − F₀₁) (:func:`cone_terms`).

Resonances. Q_r carries the divisors e^{inκ} − 1 (n ≤ 3 enter the λ⁴ term): near
nκ = 2πm the fourth-order term grows and a finite record samples the phases unevenly; at
a resonance the orbit of phases is periodic and the drift depends on the initial phase —
there is no phase-averaged law. Over the tests' range (μ ≤ 0.5, s ≤ 4: κ ≤ 2) the nearest
are 3κ ≈ 2π for s = 4 and 4κ ≈ 2π for s = 3 at μ = 0.5.

References
----------
J. E. Bortz, "A new mathematical formulation for strapdown inertial navigation", IEEE
Trans. Aerosp. Electron. Syst. AES-7(1), 1971 (the rotation-vector equation).
R. B. Miller, "A new strapdown attitude algorithm", J. Guidance 6(4), 1983; M. B. Ignagni,
"Optimal strapdown attitude integration algorithms", J. Guidance 13(2), 1990 (coning
algorithms and their classical-cone drift).
W. Magnus, "On the exponential solution of differential equations for a linear operator",
Comm. Pure Appl. Math. 7, 1954 (the exponential of ordered products, behind the BCH terms
that the normal form sums).
"""

from __future__ import annotations

import threading
from dataclasses import dataclass

import numpy as np

from sinscli.drift import jets

#: where the error is read: the yaw from DCM elements (thesis) or the z rotation (cone)
READOUTS = ("yaw", "z")


@dataclass(frozen=True)
class ThesisMotionJet:
    """Thesis coning ψ = 0, θ = θ_m sin(φ + ε), γ = φ_m sin φ, φ = ωt, as λ-jets."""

    theta_m: float
    phi_m: float
    epsilon: float
    readout: str = "yaw"
    order: int = jets.ORDER

    def angles(self, phase):
        th = jets.lin(self.theta_m * np.sin(phase + self.epsilon), self.order)
        ga = jets.lin(self.phi_m * np.sin(phase), self.order)
        return th, ga

    def rate(self, phase):
        """Body rate / ω, (J, *phase.shape, 3): (θ' cos γ, γ', θ' sin γ)."""
        _, ga = self.angles(phase)
        dth = jets.lin(self.theta_m * np.cos(phase + self.epsilon), self.order)
        dga = jets.lin(self.phi_m * np.cos(phase), self.order)
        return np.stack([jets.mul(dth, jets.cos(ga)), dga, jets.mul(dth, jets.sin(ga))], -1)

    def dcm(self, phase):
        """C = R_x(θ) R_y(γ) (enu-rfu, ψ = 0), (J, *phase.shape, 3, 3)."""
        th, ga = self.angles(phase)
        ct, st, cg, sg = jets.cos(th), jets.sin(th), jets.cos(ga), jets.sin(ga)
        one = jets.const(np.ones(phase.shape), self.order)
        zero = jets.zeros(phase.shape, self.order)
        rx = np.stack([np.stack([one, zero, zero], -1), np.stack([zero, ct, -st], -1),
                       np.stack([zero, st, ct], -1)], -2)
        ry = np.stack([np.stack([cg, zero, sg], -1), np.stack([zero, one, zero], -1),
                       np.stack([-sg, zero, cg], -1)], -2)
        return jets.matmul(rx, ry)


@dataclass(frozen=True)
class ConeMotionJet:
    """Classical cone of half-angle α (:class:`sinscli.motion.ClassicalCone`), φ = Ωt:
    C = I + sin α [n×] + (1 − cos α)[n×]², n = (cos φ, sin φ, 0); its error read as the
    rotation about z."""

    half_angle: float
    readout: str = "z"
    order: int = jets.ORDER

    def _trig(self, shape):
        a = jets.const(np.zeros(shape), self.order)
        a[1] = self.half_angle
        one_minus_cos = -jets.cos(a)
        one_minus_cos[0] += 1.0          # only the λ⁰ term of 1
        return jets.sin(a), one_minus_cos

    def rate(self, phase):
        s, c1 = self._trig(phase.shape)
        return np.stack([-s * np.sin(phase), s * np.cos(phase), -c1], -1)

    def dcm(self, phase):
        s, c1 = self._trig(phase.shape)
        n = np.stack([np.cos(phase), np.sin(phase), np.zeros_like(phase)], -1)
        k = jets.skew(n)
        eye = np.broadcast_to(np.eye(3), k.shape)
        return eye[None] * jets.const(np.ones(phase.shape), self.order)[..., None, None] \
            + s[..., None, None] * k[None] + c1[..., None, None] * (k @ k)[None]


def _increments(motion, start, stop):
    """∫ w dt over phases [start, stop] (arrays of one shape), harmonic by harmonic."""
    grid = jets.phase_grid(jets.n_phase(motion.order))
    spec = np.fft.fft(motion.rate(grid), axis=1) / len(grid)        # (J, n, 3)
    n = np.fft.fftfreq(len(grid), 1.0 / len(grid))
    safe = np.where(n == 0, 1.0, n)

    def primitive(x):
        e = np.exp(1j * n * x[..., None])
        return np.where(n == 0, x[..., None], e / (1j * safe))
    basis = primitive(stop) - primitive(start)                       # (*shape, n)
    return np.einsum("jnc,...n->j...c", spec, basis).real


#: arrays that depend on the motion and μ but not on the method's words (the motion's
#: DCM, the data at a set of node times), shared by the methods of a sweep; read-only
_SHARED: dict = {}
_SHARED_MAX = 64
_SHARED_LOCK = threading.Lock()          # tasks may evaluate laws in threads


def _shared(key, make):
    out = _SHARED.get(key)
    if out is None:
        out = make()
        out.setflags(write=False)
        with _SHARED_LOCK:
            while len(_SHARED) >= _SHARED_MAX:
                _SHARED.pop(next(iter(_SHARED)))
            _SHARED[key] = out
    return out


def method_data(method, motion, mu, phase):
    """The method's data v_j per update, (J, p, nμ, nφ, 3) rad, at update-start phases
    (read-only)."""
    form = method.law
    mu = np.asarray(mu, dtype=float)[:, None]

    def make():
        out = []
        for tau in form.tau:
            if form.data == "rate":
                out.append(motion.rate(phase[None, :] + tau * mu) * mu[None, ..., None])
            else:
                out.append(_increments(motion, phase + (tau - 0.5) * mu,
                                       phase + (tau + 0.5) * mu))
        return np.stack(out, axis=1)
    return _shared(("data", motion, form.data, tuple(map(float, form.tau)), mu.tobytes(),
                    phase.tobytes()), make)


def _generators(v, output):
    """The letters: [v×] (3×3), or for quaternions the left product by the pure
    quaternion ½v (4×4, u⊗q = [−u·q_v, q₀u + u×q_v])."""
    if output != "quat":
        return jets.skew(v)
    u = 0.5 * v
    g = np.zeros(v.shape[:-1] + (4, 4))
    g[..., 1:, 0] = u
    g[..., 0, 1:] = -u
    g[..., 1:, 1:] = jets.skew(u)
    return g


def _word_sum(words, G):
    """Σ over words of degree 1..len(words) of w[i1..ir] G_i1 ⋯ G_ir (Horner from the right).
    G: (J, p, …, n, n) jets; returns (J, …, n, n).

    Step r forms, for each prefix i1..i_{r−1}, Σ_{i_r} G_{i_r} (w[i1..i_r] I + tail[i1..i_r]),
    letter by letter (i_r ascending): G_{i_r} times w I is w G_{i_r}, exactly, and only
    the terms to λ^(K−r+1) are formed (the r − 1 letters still to come, each O(λ), push
    the rest beyond λ^K). The sums are those of the full products, in the same order."""
    K = len(G) - 1
    p = G.shape[1]
    rest = G.ndim - 4                    # axes between the letter and the matrix axes
    nonzero_g = [k for k in range(1, K + 1) if G[k].any()]
    tail = None                          # Σ over the last letters, indexed by the prefix
    words = words[:K]                    # a word of degree > K is O(λ^(K+1))
    for r in range(len(words), 0, -1):
        top = K - (r - 1)
        w = words[r - 1].reshape((p,) * r + (1,) * rest + (1, 1))
        acc = None
        for i in range(p):
            g = G[:, i]
            w_i = w[(slice(None),) * (r - 1) + (i,)]
            if tail is None:             # the first step: Σ w G, summed in place
                if acc is None:
                    acc = np.zeros((top + 1,) + np.broadcast_shapes(w_i.shape, g.shape[1:]))
                if w_i.any():
                    for k in nonzero_g:
                        if k <= top:
                            acc[k] += w_i * g[k]
                continue
            s = jets.mul(g, tail[(slice(None),) * r + (i,)], np.matmul, order=top)
            if w_i.any():
                for k in nonzero_g:
                    if k <= top:
                        s[k] += w_i * g[k]
            if acc is None:
                acc = s
            else:
                acc += s
        tail = acc                       # its terms to λ^top
    return tail


def _quat_dcm(a):
    """DCM of the quaternion jets a (J, …, 4), normalised (as dcm_from_quat does)."""
    q0, qv = a[..., 0], a[..., 1:]
    n2 = jets.mul(q0, q0) + jets.mul(qv, qv).sum(-1)
    eye = np.eye(3)
    c = (jets.mul(q0, q0) - jets.mul(qv, qv).sum(-1))[..., None, None] * eye \
        + 2.0 * jets.mul(qv[..., :, None], qv[..., None, :]) \
        + 2.0 * jets.mul(q0[..., None, None], jets.skew(qv))
    return jets.mul(c, jets.reciprocal(n2)[..., None, None])


def transition(method, v):
    """The method's transition A (J, …, 3, 3) from its data jets v (J, p, …, 3)."""
    words = method.law.words(method.output)
    total = _word_sum(words, _generators(v, method.output))
    if method.output == "rotvec":
        return jets.expm(total)
    n = total.shape[-1]
    one = jets.const(np.broadcast_to(np.eye(n), total.shape[1:]).copy(), len(total) - 1)
    if method.output == "quat":
        return _quat_dcm((one + total)[..., :, 0])
    return one + total


def floquet(H, kappa):
    """(L (J, nμ, n, n), Q (J, nμ, nφ, n, n)) of H(φ) = e^{−Q(φ)} e^L e^{Q(φ+κ)}."""
    Q = np.zeros_like(H)
    L = np.zeros_like(H[:, :, 0])
    for r in range(1, len(H)):
        # R_r needs the jets to λ^r only (their lower terms do not depend on the higher)
        q, h = Q[:r + 1], H[:r + 1]
        M = jets.logm(jets.matmul(jets.matmul(jets.expm(q), h),
                                  jets.expm(-jets.phase_shift(q, kappa, axis=2))))
        L[r] = jets.phase_mean(M[r], axis=1)
        Q[r] = jets.solve_shift(M[r], kappa, axis=1)
    return L, Q


def drift_per_update(method, motion, mu):
    """Jet (J, nμ) of the error's growth per update: yaw (rad) or z rotation (rad)."""
    mu = np.atleast_1d(np.asarray(mu, dtype=float))
    phase = jets.phase_grid(jets.n_phase(motion.order))
    kappa = method.span * mu
    c_now = _shared(("dcm", motion, phase.tobytes()),
                    lambda: motion.dcm(phase)[:, None])                # (J, 1, nφ, 3, 3)
    c_next = _shared(("dcm", motion, phase.tobytes(), kappa.tobytes()),
                     lambda: motion.dcm(phase[None, :] + kappa[:, None]))   # (J, nμ, nφ, 3, 3)
    A = transition(method, method_data(method, motion, mu, phase))
    H = jets.matmul(jets.matmul(c_now, A), jets.transpose(c_next))
    L, Q = floquet(H, kappa)
    P, p0_inv, left = normal_frame(L, Q)
    if motion.readout == "z":
        d = jets.matmul(left, P)
        return jets.phase_mean(0.5 * (d[..., 1, 0] - d[..., 0, 1]), axis=2)
    return jets.phase_mean(yaw_growth(P, p0_inv, left, c_now), axis=2)


def normal_frame(L, Q):
    """(P = e^Q, P(φ₀)⁻¹, P(φ₀)⁻¹ L) of the normal form, the phases on axis 2 and
    φ₀ = 0 (the record starts at t = 0 from the exact attitude)."""
    P = jets.expm(Q)
    p0_inv = jets.expm(-Q[:, :, :1])
    return P, p0_inv, jets.matmul(p0_inv, L[:, :, None])


def yaw_growth(P, p0_inv, left, c_now):
    """Jet of the yaw's growth per update at each phase (before the phase mean): the
    attitude X = P(φ₀)⁻¹ P C read in the initial frame, d atan(x₀₁/x₁₁) along dX."""
    X = jets.matmul(jets.matmul(p0_inv, P), c_now)
    dX = jets.matmul(jets.matmul(left, P), c_now)
    x01, x11, d01, d11 = X[..., 0, 1], X[..., 1, 1], dX[..., 0, 1], dX[..., 1, 1]
    num = jets.mul(x01, d11) - jets.mul(d01, x11)
    den = jets.mul(x01, x01) + jets.mul(x11, x11)
    return jets.mul(num, jets.reciprocal(den))


def thesis_terms(method, mu, epsilon, theta_m, phi_m, order: int = jets.ORDER):
    """The terms of δ = (dψ/dt)/(θ_m φ_m ω) of second, fourth, … order in the amplitudes
    for the thesis motion (arrays over ``mu``): (δ₂, δ₄) by default, the two-term law
    δ₂ + δ₄. With ``order`` = 6, also δ₆ — a diagnostic, complete only for methods whose
    transition is a polynomial of degree ≤ 4 in the data (all registered ones except the
    trapezoidal rule's inverse, whose words stop at degree 4)."""
    mu = np.atleast_1d(np.asarray(mu, dtype=float))
    d = drift_per_update(method, ThesisMotionJet(theta_m, phi_m, epsilon, order=order), mu)
    scale = method.span * mu * theta_m * phi_m
    return tuple(d[r] / scale for r in range(2, order + 1, 2))


def cone_terms(method, half_angle, coning_rate, h):
    """(second, fourth)-order terms of the drift (rad/s, about body/reference z) of a
    method on the classical cone of ``half_angle`` (rad) at ``coning_rate`` (rad/s, > 0),
    sampled at ``h`` (s); arrays over ``h``."""
    if coning_rate <= 0:
        raise ValueError("cone_terms: the coning rate must be positive")
    h = np.atleast_1d(np.asarray(h, dtype=float))
    d = drift_per_update(method, ConeMotionJet(half_angle), coning_rate * h)
    T = method.span * h
    return d[2] / T, d[4] / T

"""Estimate coning from the gyro outputs themselves: the cone axis, the frequency, the two
oscillation amplitudes and the phase shift between them, over sliding windows.

To first order in the amplitudes the thesis coning (:class:`sinscli.motion.ThesisConing`)
has body rate w_x = θ_m ω cos(ωt + ε), w_y = φ_m ω cos ωt, w_z ≈ 0. Per window:

1. the mean rate (a bias or a steady rotation) is removed and the *cone axis* n is the
   eigenvector of the smallest eigenvalue of the rate covariance — the body direction
   about which the base does not oscillate (estimated, not assumed to be z). If the
   ellipse the rate draws is flat (second variance under ``FLAT`` of the largest: ε near
   0 or π) every direction of a plane qualifies and n is the one nearest a body axis;
2. the plane ⊥ n gets the basis u₁ = the body axis after the one nearest n (cyclic order)
   projected on the plane, u₂ = n × u₁ (for n = z: u₁ = x, u₂ = y, the thesis's axes);
3. ω is the dominant peak of the summed periodogram of the two in-plane components
   (zero-padded 8×), refined by minimising the residual of the least-squares sinusoid
   fit over ±1 bin;
4. at that ω each component is fitted by linear least squares to c + A cos(ωt + p);
   θ_m = A₁/ω, φ_m = A₂/ω, ε = p₁ − p₂ wrapped to (−π, π].

Increments are mean rates over [t − h, t]: their sinusoid is the rate's delayed by h/2 and
scaled by sin(μ/2)/(μ/2); both are undone. The confidence measures are the share of the
in-plane variance the two sinusoids explain (r²), the SNR (sinusoid power over residual
variance) and the standard error of ε from the residual, σ_ε² ≈ 2σ₁²/(nA₁²) +
2σ₂²/(nA₂²) (the large-sample variance of a sinusoid's phase in white noise).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from sinscli.errors import SinsError

#: defaults of the decision "there is coning to speak of"
MIN_R2 = 0.5
MIN_PERIODS = 2.0
MIN_AMPLITUDE_RAD = 1e-7
#: the rate ellipse counts as flat (a line) below this ratio of its principal variances
FLAT = 1e-2


@dataclass(frozen=True)
class ConingEstimate:
    """One window's estimate (angles in rad, ω in rad/s, times in s)."""

    t_start: float
    t_end: float
    omega: float
    theta_m: float
    phi_m: float
    epsilon: float
    epsilon_stderr: float
    axis: tuple            # cone axis, body frame, unit
    r2: float
    snr: float
    coning: bool
    reason: str

    def as_dict(self) -> dict:
        d = asdict(self)
        d["axis"] = [float(v) for v in self.axis]
        return {k: (float(v) if isinstance(v, (np.floating, float)) else v) for k, v in d.items()}


def _plane(rate):
    """Cone axis n (body) and in-plane basis u₁, u₂ from the rate covariance."""
    c = np.cov(rate.T)
    val, vec = np.linalg.eigh(c)
    n = vec[:, 0]
    if val[1] < FLAT * val[2]:
        # a flat ellipse (ε near 0 or π, or one axis): the rate keeps to a line and the
        # base is still about a whole plane; take the direction in it nearest a body axis
        span = vec[:, :2]
        j = int(np.argmax(np.sum(span ** 2, axis=1)))
        n = span @ span[j]
        n = n / np.linalg.norm(n)
    j = int(np.argmax(np.abs(n)))
    n = n * np.sign(n[j])
    e = np.zeros(3)
    e[(j + 1) % 3] = 1.0
    u1 = e - n * (n @ e)
    u1 /= np.linalg.norm(u1)
    return n, u1, np.cross(n, u1), val


def _fit(t, y, omega):
    """Least squares y ≈ c + a cos ωt + b sin ωt per column; (coef (3, k), residual)."""
    design = np.stack([np.ones_like(t), np.cos(omega * t), np.sin(omega * t)], axis=1)
    coef, *_ = np.linalg.lstsq(design, y, rcond=None)
    return coef, y - design @ coef


def estimate_window(t, rate, kind: str = "rate", h: float | None = None,
                    min_r2: float = MIN_R2, min_periods: float = MIN_PERIODS,
                    min_amplitude: float = MIN_AMPLITUDE_RAD) -> ConingEstimate:
    """Coning parameters from one window of gyro data.

    Parameters
    ----------
    t : (n,) s, sample stamps (for increments: the end of each interval).
    rate : (n, 3) rad/s, body rate (for increments: increment / interval).
    kind : "rate" or "increment".
    h : s, the sample interval (default: the median spacing of ``t``).
    min_r2, min_periods, min_amplitude : the decision "coning": r² at least ``min_r2``,
        at least ``min_periods`` periods in the window, both amplitudes (rad) above
        ``min_amplitude``.
    """
    t = np.asarray(t, float)
    rate = np.asarray(rate, float)
    if len(t) < 16 or rate.shape != (len(t), 3):
        raise SinsError("a coning estimate needs at least 16 samples of (n, 3) rates")
    if kind not in ("rate", "increment"):
        raise SinsError(f"gyro kind {kind!r}: expected 'rate' or 'increment'")
    h = float(np.median(np.diff(t))) if h is None else float(h)
    tc = t - h / 2 if kind == "increment" else t
    tc = tc - tc[0]
    x = rate - rate.mean(axis=0)
    n_ax, u1, u2, _ = _plane(x)
    y = x @ np.stack([u1, u2], axis=1)                       # (n, 2) in-plane
    total = float(np.sum(y ** 2))
    span = float(tc[-1] - tc[0]) + h

    def none(reason, omega=float("nan")):
        return ConingEstimate(float(t[0]), float(t[-1]), omega, 0.0, 0.0, 0.0,
                              float("nan"), tuple(n_ax), 0.0, 0.0, False, reason)

    scale = float(np.sqrt(np.mean(rate ** 2)))
    if not np.isfinite(total) or not np.sqrt(total / len(tc)) > 1e-10 * scale:
        return none("no oscillation (constant rate)")
    pad = 8 * len(tc)
    spec = np.sum(np.abs(np.fft.rfft(y, n=pad, axis=0)) ** 2, axis=1)
    freqs = np.fft.rfftfreq(pad, d=h) * 2 * np.pi
    spec[0] = 0.0
    k = int(np.argmax(spec))
    dw = 2 * np.pi / span                                     # one unpadded bin

    def cost(w):
        return float(np.sum(_fit(tc, y, w)[1] ** 2))

    from scipy.optimize import minimize_scalar

    lo, hi = max(freqs[k] - dw, 0.25 * dw), freqs[k] + dw
    omega = float(minimize_scalar(cost, bounds=(lo, hi), method="bounded",
                                  options={"xatol": 1e-9 * hi}).x)
    coef, res = _fit(tc, y, omega)
    amp = np.hypot(coef[1], coef[2])                          # rate amplitudes, rad/s
    phase = np.arctan2(-coef[2], coef[1])                     # a cos + b sin = A cos(ωt + p)
    if kind == "increment":
        mu = omega * h
        amp = amp * (mu / 2) / np.sin(mu / 2)
    sig2 = np.sum(res ** 2, axis=0) / max(len(tc) - 3, 1)
    r2 = 1.0 - float(np.sum(res ** 2)) / total
    snr = float(np.sum(amp ** 2 / 2) / max(np.sum(sig2), 1e-300))
    eps = float(np.angle(np.exp(1j * (phase[0] - phase[1]))))
    with np.errstate(divide="ignore", invalid="ignore"):
        se = float(np.sqrt(np.sum(2 * sig2 / (len(tc) * amp ** 2))))
    theta, phi = float(amp[0] / omega), float(amp[1] / omega)
    periods = omega * span / (2 * np.pi)
    reason = "coning"
    if periods < min_periods:
        reason = f"under {min_periods:g} periods in the window ({periods:.3g})"
    elif r2 < min_r2:
        reason = f"not harmonic (r2 {r2:.3g} < {min_r2:g})"
    elif min(theta, phi) <= min_amplitude:
        reason = f"amplitude below {min_amplitude:g} rad on one axis (coning needs two)"
    return ConingEstimate(float(t[0]), float(t[-1]), omega, theta, phi, eps, se,
                          tuple(float(v) for v in n_ax), r2, snr, reason == "coning", reason)


def estimate_sliding(t, rate, window_s: float | None, hop_s: float | None = None,
                     kind: str = "rate", h: float | None = None, **decision):
    """Estimates over windows of ``window_s`` s every ``hop_s`` s (default window/2);
    ``window_s`` None: one estimate over the whole record. List of :class:`ConingEstimate`."""
    t = np.asarray(t, float)
    dt = float(np.median(np.diff(t))) if h is None else float(h)
    sliding = SlidingConing(t[0], t[-1], window_s, hop_s, kind, dt, h, **decision)
    sliding.push(t, np.asarray(rate))
    return sliding.finish()


class SlidingConing:
    """:func:`estimate_sliding` over a record given in consecutive pieces (``push``), the
    same windows and estimates; memory bounded by a window, unless the window covers the
    record (then it is the record).

    ``t_first``, ``t_last``: the record's first and last stamps (s); ``dt``: its sample
    interval (s); ``h`` as :func:`estimate_window` takes it.
    """

    def __init__(self, t_first: float, t_last: float, window_s: float | None,
                 hop_s: float | None = None, kind: str = "rate", dt: float = 1.0,
                 h: float | None = None, **decision):
        self.whole = window_s is None or window_s >= t_last - t_first
        if not self.whole:
            if not window_s > 0:
                raise SinsError("the coning window must be positive (s)")
            hop = window_s / 2 if hop_s is None else float(hop_s)
            if not hop > 0:
                raise SinsError("the coning window hop must be positive (s)")
            self.hop = hop
        self.window_s, self.kind, self.dt, self.h = window_s, kind, dt, h
        self.decision = decision
        self.start = None
        self._t = []
        self._rate = []
        self.out: list[ConingEstimate] = []

    def _t0(self, t):
        return t - self.dt if self.kind == "increment" else t   # each interval's start

    def push(self, t, rate) -> None:
        if not len(t):
            return
        self._t.append(np.asarray(t, float))
        self._rate.append(np.asarray(rate))
        if self.whole:
            return
        if self.start is None:
            self.start = self._t0(self._t[0][:1])[0]
        t0_last = self._t0(self._t[-1][-1:])[0]
        # a window is complete once a sample starts at or after its end
        while t0_last >= self.start + self.window_s - 1e-6 * self.dt:
            self._window()

    def _window(self) -> None:
        t = np.concatenate(self._t) if len(self._t) > 1 else self._t[0]
        rate = np.concatenate(self._rate) if len(self._rate) > 1 else self._rate[0]
        t0, w, dt = self._t0(t), self.window_s, self.dt
        sel = (t0 >= self.start - 1e-6 * dt) & (t0 < self.start + w - 1e-6 * dt)
        self.out.append(estimate_window(t[sel], rate[sel], self.kind, self.h, **self.decision))
        self.start += self.hop
        keep = t0 >= self.start - 1e-6 * dt
        self._t, self._rate = [t[keep]], [rate[keep]]

    def finish(self) -> list[ConingEstimate]:
        """The estimates of every window (the record's last ones included)."""
        t = np.concatenate(self._t) if self._t else np.empty(0)
        if self.whole:
            rate = np.concatenate(self._rate)
            return [estimate_window(t, rate, self.kind, self.h, **self.decision)]
        if len(t):
            t0_end = self._t0(t[-1:])[0]
            while self.start + self.window_s <= t0_end + self.dt * (1 + 1e-6):
                self._window()
        return self.out

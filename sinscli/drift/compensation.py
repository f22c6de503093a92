"""Coning-drift compensation (thesis §4, "Compensation method"): estimate the coning from
the gyros (:mod:`sinscli.drift.coning_estimate`), predict the method's algorithmic drift at
the estimated parameters, and subtract it at every step from the angle about the cone axis.

Prediction. The drift is dΔψ/dt = δ θ_m φ_m ω (rad/s) with μ = ω h, h the gyro sample
interval. δ comes from

* the closed-form law of the method (:func:`sinscli.drift.laws.delta_law`: second plus
  fourth order in the amplitudes, exact in μ) carrying the ε and amplitude dependence
  (sin ε, and cos ε terms where the method has them) — the default; or
* model (13) of a ``sweep-coning`` fits file, δ₁₃ = k μ^N + g μ^(N+2), fitted at one phase
  ε₀ (and one amplitude). It is carried to the estimated ε by the law's ratio
  δ_law(μ, ε)/δ_law(μ, ε₀) where the method has a law, otherwise by sin ε / sin ε₀ — a
  limitation: model (13) itself says nothing about other phases.

Subtraction. The accumulated correction Φ(t) = ∫ D dt (D the drift predicted by the window
in force; piecewise constant) is removed by the rotation of the reference frame about the
cone axis n_ref (the mean of C n over the record): C' = R(n_ref, −Φ) C. Rotations about one
fixed axis compose by adding their angles, so applying this once per update after the
integration is the same as subtracting the increment D·T at every update of the loop.
A window with no coning to speak of predicts D = 0: the attitude is left alone; so does
one whose predicted drift is not resolved against the uncertainty of ε (see
:func:`predict_drift`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sinscli.errors import ConfigError, SinsError


def load_model13(path, method_name: str) -> dict:
    """Model (13) of ``method_name`` from a ``sweep-coning`` fits YAML: {N, k, g, epsilon,
    amplitude}. ConfigError naming the file if it has none."""
    from sinscli.io.yaml_io import read_yaml_artefact

    doc = read_yaml_artefact(path, "coning_fits")
    entries = (doc.get("fits") or {}).get(method_name)
    if not entries:
        raise ConfigError(f"{path}: no fits for method {method_name!r} "
                          f"(it has {', '.join(sorted(doc.get('fits') or {})) or 'none'})")
    for e in entries:
        m13 = e.get("model13")
        if m13:
            return {"N": int(m13["N"]), "k": float(m13["k"]), "g": float(m13["g"]),
                    "epsilon": float(e["epsilon"]), "amplitude": float(e["amplitude"]),
                    "source": str(path)}
    raise ConfigError(f"{path}: method {method_name!r} has no model13 fit "
                      "(too few resolved points in its sweep)")


def predict_delta(method, mu, epsilon, theta_m, phi_m, model: dict | None = None):
    """δ at μ = ω h and phase ε (rad) by the law (``model`` None) or model (13)."""
    from sinscli.drift.laws import delta_law, has_law
    from sinscli.drift.models import model13

    if model is None:
        if not has_law(method):
            raise SinsError(f"method {method.name!r} has no closed-form drift law: give a "
                            "model (13) fits file (`sinscli sweep-coning`) to compensate")
        return float(delta_law(method, mu, epsilon, theta_m, phi_m))
    d13 = float(model13(mu, model["k"], model["N"], model["g"]))
    e0 = model["epsilon"]
    if has_law(method):
        ref = float(delta_law(method, mu, e0, theta_m, phi_m))
        now = float(delta_law(method, mu, epsilon, theta_m, phi_m))
        return d13 * now / ref if ref != 0 else 0.0
    return d13 * np.sin(epsilon) / np.sin(e0) if np.sin(e0) != 0 else 0.0


def predict_drift(method, est, h: float, model: dict | None = None,
                  min_sigmas: float = 3.0) -> tuple[float, bool]:
    """Drift rate (rad/s, positive = yaw error growing) of ``method`` for the estimate
    ``est`` (:class:`~sinscli.drift.coning_estimate.ConingEstimate`), and whether it is
    resolved. 0 without coning, and 0 (unresolved) where the drift is under ``min_sigmas``
    times its spread over ε ± σ_ε: near ε = 0 or π the phase error alone would set the
    sign and size of the prediction, and subtracting it would add drift."""
    if not est.coning:
        return 0.0, False
    mu = est.omega * h
    scale = est.theta_m * est.phi_m * est.omega

    def at(eps):
        return predict_delta(method, mu, eps, est.theta_m, est.phi_m, model) * scale

    d = float(at(est.epsilon))
    se = est.epsilon_stderr
    if np.isfinite(se) and se > 0:
        spread = abs(at(est.epsilon + se) - at(est.epsilon - se)) / 2
        if abs(d) < min_sigmas * spread:
            return 0.0, False
    return d, True


def _rotation(axis, angle):
    """(n, 3, 3) rotations by ``angle`` (rad, (n,)) about the unit ``axis`` (Rodrigues)."""
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    s, c = np.sin(angle)[:, None, None], np.cos(angle)[:, None, None]
    return np.eye(3) + s * k + (1 - c) * (k @ k)


def compensate(t_upd, dcm, t_gyro, rate, kind: str, h: float, method,
               model: dict | None = None, window_s: float | None = 1.0,
               hop_s: float | None = None, **decision):
    """Compensated DCM history and what was estimated and subtracted.

    Parameters
    ----------
    t_upd : (m,) s, the attitude stamps; dcm : (m, 3, 3) body -> reference.
    t_gyro : (n,) s; rate : (n, 3) rad/s (increments / interval for ``kind`` increment).
    h : s, gyro sample interval (μ = ω h).
    method : the registered method integrated.
    model : model (13) from :func:`load_model13`, or None for the closed-form law.
    window_s, hop_s : sliding window and hop (s); window None: one window, the record.
        An estimate holds from the end of its window (the first one also before it).

    Returns
    -------
    dcm_c : (m, 3, 3); info : dict for the attitude metadata (estimates, drifts rad/s,
    axis, total angle subtracted rad); correction : (m,) rad, Φ at each stamp.
    """
    from sinscli.drift.coning_estimate import estimate_sliding

    t_upd = np.asarray(t_upd, float)
    dcm = np.asarray(dcm, float)
    plan = plan_drift(estimate_sliding(t_gyro, rate, window_s, hop_s, kind, h, **decision),
                      method, h, model)
    axis = ConeAxis(plan.n_body)
    axis.add(dcm)
    correction = Correction(plan, axis.reference())
    dcm_c = correction(dcm, t_upd)
    return dcm_c, compensation_info(plan, correction, method, model, window_s, hop_s), \
        correction.phi


class DriftPlan:
    """The drift predicted per window: ``ests`` the estimates, ``pred`` (drift rad/s,
    resolved) of each, ``drifts`` (n,), ``ends`` (n,) s where each starts to hold, ``used``
    the resolved estimates, ``n_body`` (3,) the cone axis in body axes."""

    def __init__(self, ests, pred, n_body):
        self.ests = ests
        self.pred = pred
        self.drifts = np.array([p[0] for p in pred])
        self.ends = np.array([e.t_end for e in ests])
        self.used = [e for e, p in zip(ests, pred) if p[1]]
        self.n_body = n_body


def plan_drift(ests, method, h: float, model: dict | None = None) -> DriftPlan:
    """The drift of ``method`` predicted for each coning estimate, and the cone axis."""
    pred = [predict_drift(method, e, h, model) for e in ests]
    used = [e for e, p in zip(ests, pred) if p[1]]
    if used:
        n_body = np.mean([np.asarray(e.axis) for e in used], axis=0)
    else:
        n_body = np.asarray(ests[0].axis)
    return DriftPlan(ests, pred, n_body)


class ConeAxis:
    """The cone axis in reference axes, the mean of ``C n_body`` over the attitudes given in
    consecutive pieces (``add``): the sum is kept in the order of one ``np.mean`` over them
    all, so pieces give the same bits."""

    def __init__(self, n_body):
        self.n_body = np.asarray(n_body, float)
        self.sum = np.zeros(3)
        self.count = 0

    def add(self, dcm) -> None:
        v = dcm @ self.n_body
        self.sum = np.concatenate([self.sum[None], v]).sum(axis=0)
        self.count += len(v)

    def reference(self) -> np.ndarray:
        n_ref = self.sum / self.count
        return n_ref / np.linalg.norm(n_ref)


class Correction:
    """The accumulated correction Φ(t) = ∫ D dt (left point: the drift of each step's
    start) subtracted by a rotation about the cone axis ``n_ref``, over attitude stamps
    given in consecutive pieces (``__call__``); ``phi`` holds Φ at every stamp so far."""

    def __init__(self, plan: DriftPlan, n_ref):
        self.plan = plan
        self.n_ref = n_ref
        self._last = None                  # (t, drift, Φ) of the last stamp seen
        self._phi: list[np.ndarray] = []

    @property
    def phi(self) -> np.ndarray:
        return np.concatenate(self._phi) if self._phi else np.empty(0)

    @property
    def subtracted(self) -> float:
        return float(self._last[2])

    def __call__(self, dcm, t_upd) -> np.ndarray:
        p = self.plan
        # D(t): estimate j holds on [end_j, end_{j+1}); the first also before its end
        idx = np.clip(np.searchsorted(p.ends, t_upd, side="right") - 1, 0, len(p.ests) - 1)
        d_at = p.drifts[idx]
        t_prev, d_prev, phi_prev = (t_upd[0], 0.0, 0.0) if self._last is None else self._last
        dt = np.diff(t_upd, prepend=t_prev)
        phi = np.cumsum(np.concatenate([[phi_prev], np.concatenate([[d_prev], d_at[:-1]]) * dt]))[1:]
        self._last = (t_upd[-1], d_at[-1], phi[-1])
        self._phi.append(phi)
        # the drift is the yaw error's slope, yaw right-handed about n (ψ = atan2(−C01, C11)
        # grows under a left rotation about +up): subtract by rotating back
        return _rotation(self.n_ref, -phi) @ dcm


def compensation_info(plan: DriftPlan, correction: Correction, method, model, window_s,
                      hop_s) -> dict:
    """What was estimated and subtracted, for the attitude's metadata."""
    ests, pred, drifts = plan.ests, plan.pred, plan.drifts
    return {
        "source": model["source"] if model else f"closed-form law of {method.name}",
        "model13": ({k: model[k] for k in ("N", "k", "g", "epsilon", "amplitude")}
                    if model else None),
        "window_s": window_s, "hop_s": hop_s if hop_s is not None
        else (None if window_s is None else window_s / 2),
        "windows": len(ests), "windows_with_coning": sum(e.coning for e in ests),
        "windows_compensated": len(plan.used),
        "cone_axis_reference": [float(v) for v in correction.n_ref],
        "cone_axis_body": [float(v) for v in plan.n_body],
        "drift_rad_s": {"mean": float(np.mean(drifts)), "min": float(np.min(drifts)),
                        "max": float(np.max(drifts))},
        "subtracted_rad": correction.subtracted,
        "estimates": [dict(e.as_dict(), drift_rad_s=float(p[0]), drift_resolved=p[1])
                      for e, p in zip(ests, pred)],
    }


def summary_line(info: dict) -> str:
    """One stderr line about a compensation."""
    if not info["windows_compensated"]:
        return (f"coning compensation: coning in {info['windows_with_coning']} of "
                f"{info['windows']} window(s), no drift resolved; nothing subtracted")
    e = [x for x in info["estimates"] if x["drift_resolved"]]
    f = np.median([x["omega"] for x in e]) / (2 * np.pi)
    eps = np.degrees(np.median([x["epsilon"] for x in e]))
    return (f"coning compensation ({info['source']}): {len(e)}/{info['windows']} window(s) "
            f"compensated, {f:.4g} Hz, eps {eps:.4g} deg; drift {info['drift_rad_s']['mean']:.4g}"
            f" rad/s, {info['subtracted_rad']:.4g} rad subtracted")


def resolve_model(value, method_name: str, where: str = "--coning-compensation"):
    """``value`` "law" (or None/True) -> None; a path -> model (13) of ``method_name``."""
    if value in (None, True, "law"):
        return None
    p = Path(value)
    if not p.is_file():
        raise ConfigError(f"{where}: {value}: no such file")
    return load_model13(p, method_name)


def compensated_drift(method, motion, h: float, data, comp) -> dict:
    """Sweep columns for one method at one coning point: the yaw drift (rad/s) after
    compensation, its standard error, δ, the estimated ε and the predicted drift.

    ``data`` are the gyro data the method integrated (as
    :func:`sinscli.drift.measure.gyro_for` makes them); ``comp`` a
    :class:`sinscli.drift.sweep.CompensationConfig`. NaN for an analytic-rate method.
    With noise in ``comp`` the *estimator* sees the noisy gyro while the attitude is the
    exact data's: the drift left is then the algorithmic drift minus the prediction made
    from noisy estimates (the noise's own random walk of the attitude, which no coning
    compensation can remove, is kept out of the reduction factor).
    """
    from sinscli.attitude import yaw_from_elements
    from sinscli.drift.measure import drift_slope
    from sinscli.integrators import integrate

    nan = float("nan")
    if method.input not in ("increment", "rate"):
        return {"drift_compensated": nan, "drift_compensated_stderr": nan,
                "delta_compensated": nan, "epsilon_estimated": nan, "drift_predicted": nan}
    model = resolve_model(comp.model, method.name, "key 'compensation.model'")
    if data is None:
        from sinscli.drift.measure import LONG_SAMPLES

        raise SinsError(f"key 'compensation': method {method.name!r} at μ = "
                        f"{motion.omega * h:.3g} needs more than {LONG_SAMPLES} gyro samples, "
                        "which the drift streams but the compensation needs in memory at "
                        "once: raise key 'mu.min' or lower key 'periods'")
    n = len(data)
    seen = data
    if comp.arw_deg_rth > 0 or comp.quantization_arcsec > 0:
        key = np.frombuffer(np.array([motion.theta_m, motion.phi_m, motion.omega,
                                      motion.epsilon, h]).tobytes(), dtype=np.uint32)
        rng = np.random.default_rng([int(comp.seed), *key.tolist()])
        seen = gyro_noise(data, h, method.input, comp.arw_deg_rth, comp.quantization_arcsec,
                          rng)
    if method.input == "increment":
        t, rate = np.arange(1, n + 1) * h, seen / h
    else:
        t, rate = np.arange(n) * h, seen
    hist = integrate(data, h, method, method.input, initial_dcm=motion.dcm(0.0))
    dc, info, _ = compensate(hist.t, hist.dcm, t, rate, method.input, h, method, model,
                             window_s=comp.window_s)
    slope, se = drift_slope(hist.t, yaw_from_elements(dc), motion.period_s)
    e = info["estimates"][0]
    return {"drift_compensated": slope, "drift_compensated_stderr": se,
            "delta_compensated": slope / (motion.theta_m * motion.phi_m * motion.omega),
            "epsilon_estimated": float(e["epsilon"]) if e["coning"] else nan,
            "drift_predicted": info["drift_rad_s"]["mean"]}


def gyro_noise(data, h: float, kind: str, arw_deg_rth: float, quantization_arcsec: float,
               rng) -> np.ndarray:
    """``data`` (increments rad, or rates rad/s, sampled every ``h`` s) with white noise of
    angle random walk ``arw_deg_rth`` (deg/√h: σ = ARW·√h per increment) and pulse
    quantisation of ``quantization_arcsec`` (the accumulated angle read in whole pulses,
    the remainder carried)."""
    inc = np.asarray(data, float) * (1.0 if kind == "increment" else h)
    sigma = np.radians(arw_deg_rth) / 60.0 * np.sqrt(h)
    if sigma > 0:
        inc = inc + rng.normal(0.0, sigma, inc.shape)
    if quantization_arcsec > 0:
        q = np.radians(quantization_arcsec / 3600.0)
        pulses = np.floor(np.cumsum(inc, axis=0) / q)
        inc = np.diff(pulses, axis=0, prepend=0.0) * q
    return inc if kind == "increment" else inc / h

"""Stand sessions of an IMU with exact truth: a fixed base, constant rotations and coning on
a turntable at a site on the Earth, through the sensor models of :mod:`sinscli.sensors`.

Frames (``enu-rfu``, :mod:`sinscli.attitude.conventions`): the reference is the local
geographic frame ENU at the site, the body the IMU's RFU axes; the truth DCM ``C(t)`` maps
body to ENU. The geographic frame turns with the Earth, so the gyros sense the body rate
relative to ENU plus the Earth rate projected on the body axes, and the accelerometers the
specific force of a body at rest (the IMU sits at the centre of rotation)::

    w_ib(t) = w_nb(t) + C(t)^T W_ie,      W_ie = Omega [0, cos L, sin L]
    f_b(t)  = C(t)^T [0, 0, g(L, h)]

(Titterton & Weston, *Strapdown Inertial Navigation Technology*, 2nd ed., §3.5; transport
rate and Coriolis terms vanish on a fixed base.)

A session is a sequence of segments on a common sample grid; each starts where the last
ended (attitude continuous):

- ``static``: ``C = C_s``, ``w_nb = 0``;
- ``rotation``: constant body rate ``w`` relative to ENU, ``C(tau) = C_s exp(tau [w x])``.
  Means over a sample interval of ``C^T`` are the closed form of
  :func:`sinscli.calibration.stand.rotation_average` (both terms above are exact);
- ``coning``: the thesis's coning (:class:`sinscli.motion.ThesisConing`) about the
  segment's start, ``C(tau) = C_s C_k(0)^T C_k(tau)``; the body rate and its increments
  are ThesisConing's (exact), the Earth and gravity terms are integrated over each sample
  interval by Gauss–Legendre quadrature with the nodes ThesisConing chooses for its own
  increments (errors far below 1e-15 of the term).

Outputs: gyro ``increment`` rows hold the increment over ``[t_k - h, t_k]`` (``t`` is the
interval's end, so the initial attitude ``truth_initial_q`` is the truth at ``t_0 - h = 0``),
``rate`` rows the rate at ``t_k = k h``; accelerometers as velocity ``increment`` (m/s,
with increment gyros) or ``specific_force`` (m/s^2: the mean over the row's interval with
increment gyros — an integrating accelerometer — or the value at ``t_k`` with rate gyros). The true inputs (means over the interval,
or instantaneous values) go through :func:`sinscli.sensors.models.triad_output`: bias, scale
factor, cross-coupling, white noise and quantization. The instabilities (``dB``, ``dk``)
are drawn once per session here — a turn-on to turn-on repeatability — and folded into the
bias and matrix of the triad, which the metadata keeps as the session's truth.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from sinscli.config import spec
from sinscli.errors import ConfigError
from sinscli.sensors.models import AccelSpec, GyroSpec, TriadSpec

#: Kyiv (the thesis's university), geodetic latitude, rad
KYIV_LATITUDE_RAD = math.radians(50.45)
#: metadata key of a stand session's description (segments, sensors, drawn truth)
STAND_KEY = "stand_session"


@dataclass(frozen=True)
class StandSite:
    """Where the stand is: geodetic latitude (``latitude_deg`` accepted) and height."""

    latitude: float = spec(KYIV_LATITUDE_RAD, unit="rad", ge=-math.pi / 2, le=math.pi / 2)
    height_m: float = spec(0.0, ge=-500.0, le=10000.0)


@dataclass(frozen=True)
class SegmentSpec:
    """One segment of a stand session (keys in SI, or ``_deg``, ``_deg_s``, ``_hz``)."""

    kind: str = spec("static", choices=("static", "rotation", "coning"))
    duration_s: float = spec(1.0, gt=0.0, le=1e6)
    rate: tuple[float, ...] = spec((0.0, 0.0, 0.0), unit="rad/s",
                                   doc="rotation: constant body rate relative to ENU")
    theta_m: float = spec(math.radians(1.0), unit="rad", ge=0.0, le=math.pi / 4,
                          doc="coning: pitch amplitude")
    phi_m: float = spec(math.radians(1.0), unit="rad", ge=0.0, le=math.pi / 4,
                        doc="coning: roll amplitude")
    omega: float = spec(4.0 * math.pi, unit="rad/s", cyclic=True, gt=0.0,
                        doc="coning: angular frequency")
    epsilon: float = spec(math.pi / 2, unit="rad", doc="coning: phase of pitch ahead of roll")

    def __post_init__(self):
        if len(self.rate) != 3:
            raise ConfigError(f"a segment's 'rate_deg_s' (or 'rate') needs 3 values, got "
                              f"{len(self.rate)}")


@dataclass(frozen=True)
class StandSessionConfig:
    """A stand session: site, sampling, sensor kinds and errors, and segments."""

    name: str = "stand"
    site: StandSite = spec(factory=StandSite)
    sample_rate_hz: float = spec(1000.0, gt=0.0, le=1e5)
    gyro_kind: str = spec("increment", choices=("increment", "rate"))
    accel_kind: str = spec("specific_force", choices=("specific_force", "increment"))
    initial_euler: tuple[float, ...] = spec((0.0, 0.0, 0.0), unit="rad",
                                            doc="attitude at t = 0: yaw, pitch, roll")
    segments: tuple[SegmentSpec, ...] = spec((SegmentSpec(),))
    gyro: GyroSpec = spec(factory=GyroSpec)
    accel: AccelSpec = spec(factory=AccelSpec)
    sources: dict = spec(factory=dict, doc="where each number comes from (free text)")

    def __post_init__(self):
        if len(self.initial_euler) != 3:
            raise ConfigError("key 'initial_euler' needs 3 values (yaw, pitch, roll)")
        if not self.segments:
            raise ConfigError("key 'segments' needs at least one segment")
        if self.accel_kind == "increment" and self.gyro_kind == "rate":
            raise ConfigError("key 'accel_kind' is 'increment' but 'gyro_kind' is 'rate': a "
                              "record has one time base (increments over [t - h, t], rates at "
                              "t); use accel_kind specific_force with rate gyros")
        h = 1.0 / self.sample_rate_hz
        for i, seg in enumerate(self.segments):
            n = seg.duration_s * self.sample_rate_hz
            if abs(n - round(n)) > 1e-6 or round(n) < 1:
                raise ConfigError(f"key 'segments[{i}].duration_s' is {seg.duration_s:g} s, "
                                  f"not a whole number of samples of {h:g} s (sample_rate_hz "
                                  f"{self.sample_rate_hz:g})")
            if seg.kind == "rotation":
                per_sample = float(np.linalg.norm(seg.rate)) * h
                if per_sample > 1.0:
                    raise ConfigError(f"key 'segments[{i}].rate' turns {per_sample:.3g} rad per "
                                      "sample; at most 1 rad (raise sample_rate_hz)")

    @property
    def counts(self) -> list[int]:
        """Samples of each segment."""
        return [int(round(s.duration_s * self.sample_rate_hz)) for s in self.segments]

    @property
    def samples(self) -> int:
        return sum(self.counts)


def _session_triad(spec_: TriadSpec, rng: np.random.Generator) -> TriadSpec:
    """The triad with this session's instabilities drawn and folded in (``dB`` into the
    bias, ``dk`` into the scale factors: ``K + diag(dk diag K)``), instabilities zeroed."""
    db = rng.standard_normal(3) * spec_.bias_instability
    dk = rng.standard_normal(3) * spec_.scale_factor_instability
    sf = np.asarray(spec_.scale_factor) + dk * np.diag(spec_.matrix)
    return dataclasses.replace(spec_, bias=tuple(spec_.bias_vector + db),
                               scale_factor=tuple(sf.tolist()), bias_instability=0.0,
                               scale_factor_instability=0.0)


class _Segment:
    """Exact attitude and interval-mean inputs of one segment (local time tau from 0)."""

    def __init__(self, seg: SegmentSpec, c_start: np.ndarray):
        from sinscli.motion.models import ThesisConing

        self.spec = seg
        self.c_start = c_start
        self.coning = None
        if seg.kind == "coning":
            self.coning = ThesisConing(seg.theta_m, seg.phi_m, seg.omega, seg.epsilon)
            self.c_base = c_start @ self.coning.dcm(0.0).T
        self.w = np.zeros(3) if seg.kind != "rotation" else np.asarray(seg.rate, float)

    def dcm(self, tau: np.ndarray) -> np.ndarray:
        from sinscli.attitude import dcm_from_rotvec

        tau = np.asarray(tau, dtype=float)
        if self.coning is not None:
            return self.c_base @ self.coning.dcm(tau)
        return self.c_start @ dcm_from_rotvec(tau[..., None] * self.w)

    def rate(self, tau: np.ndarray) -> np.ndarray:
        """Body rate relative to ENU, body axes, rad/s, shape (n, 3)."""
        tau = np.asarray(tau, dtype=float)
        if self.coning is not None:
            return self.coning.rate(tau)
        return np.broadcast_to(self.w, tau.shape + (3,)).copy()

    def means(self, tau0, tau1, f_ref, w_ie):
        """Exact means over [tau0, tau1] of f_b and w_ib (each shape (n, 3))."""
        if self.coning is None:
            from sinscli.calibration.stand import mean_inputs

            return mean_inputs(self.c_start[None], self.w[None], tau0, tau1, np.eye(3),
                               f_ref, w_ie)
        dt = (tau1 - tau0)[:, None]
        x, wq = np.polynomial.legendre.leggauss(self.coning.quadrature_nodes(float(dt.max())))
        nodes = tau0[:, None] + dt * 0.5 * (x + 1.0)                 # (n, q)
        ct_mean = np.einsum("q,nqji->nij", 0.5 * wq, self.dcm(nodes))  # mean of C^T
        w_nb = self.coning.increments(tau0, tau1) / dt
        return ct_mean @ f_ref, w_nb + ct_mean @ w_ie


def simulate_stand(cfg: StandSessionConfig, rng: np.random.Generator):
    """An IMU table (pandas) of a stand session with exact truth.

    Parameters
    ----------
    cfg : the session.
    rng : numpy Generator. Draw order: accelerometer instabilities (dB, dk: 3 + 3 normals),
        gyro instabilities (3 + 3), then :func:`~sinscli.sensors.models.triad_output` for
        the accelerometers and for the gyros (noise, quantization residue).

    Returns
    -------
    data : pandas.DataFrame, ``imu`` schema: ``t``, gyro, accel, ``truth_q*``,
        ``truth_gyro_*`` (rad/s) and ``truth_accel_*`` (m/s^2): the true inputs of each row
        (interval means for increments, instantaneous values for rates).
    units : dict, column -> unit.
    meta : dict: ``gyro_kind``, ``accel_kind``, ``sample_interval_s``, ``frame``, ``t0``,
        ``truth_initial_q``, ``latitude_rad``, ``height_m`` and ``stand_session`` (segments
        with their start and end times, the sensor specs, and the drawn session truth:
        bias (output units) and matrix of each triad).
    """
    import pandas as pd

    from sinscli.attitude import dcm_from_euler, quat_from_dcm
    from sinscli.config import to_dict
    from sinscli.earth import earth_rate_reference, specific_force_at_rest_reference
    from sinscli.io.schemas import ACCEL, GYRO, T, TRUTH_ACCEL, TRUTH_GYRO, TRUTH_Q
    from sinscli.sensors.models import triad_output

    fs = cfg.sample_rate_hz
    h = 1.0 / fs
    lat, height = cfg.site.latitude, cfg.site.height_m
    f_ref = specific_force_at_rest_reference(lat, height, "enu-rfu")
    w_ie = earth_rate_reference(lat, "enu-rfu")
    accel_spec = _session_triad(cfg.accel, rng)
    gyro_spec = _session_triad(cfg.gyro, rng)
    increments = cfg.gyro_kind == "increment"
    c = dcm_from_euler(np.asarray(cfg.initial_euler, float), "enu-rfu")
    c_initial = c
    k0 = 0
    t_parts, f_parts, w_parts, q_parts, segments = [], [], [], [], []
    for seg_spec, n in zip(cfg.segments, cfg.counts):
        seg = _Segment(seg_spec, c)
        k = np.arange(n, dtype=float)
        tau0, tau1 = k * h, (k + 1.0) * h
        f_mean, w_mean = seg.means(tau0, tau1, f_ref, w_ie)
        tau_row = tau1 if increments else tau0
        c_row = seg.dcm(tau_row)
        if cfg.gyro_kind == "rate":
            w_parts.append(seg.rate(tau0) + np.einsum("nji,j->ni", c_row, w_ie))
        else:
            w_parts.append(w_mean)
        if cfg.accel_kind == "specific_force" and not increments:
            f_parts.append(np.einsum("nji,j->ni", c_row, f_ref))
        else:
            f_parts.append(f_mean)
        t_parts.append((k0 + k + (1.0 if increments else 0.0)) * h)
        q_parts.append(quat_from_dcm(c_row))
        segments.append({"kind": seg_spec.kind, "t_start_s": k0 * h, "t_end_s": (k0 + n) * h,
                         "samples": n})
        c = seg.dcm(n * h)
        k0 += n
    t = np.concatenate(t_parts)
    f_true, w_true = np.concatenate(f_parts), np.concatenate(w_parts)
    q = np.concatenate(q_parts)
    position = np.zeros(len(t), dtype=int)
    accel = triad_output(f_true, position, 1, accel_spec, fs, rng)
    gyro = triad_output(w_true, position, 1, gyro_spec, fs, rng, specific_force=f_true)
    if increments:
        gyro = gyro * h
    if cfg.accel_kind == "increment":
        accel = accel * h
    cols = {T: t}
    cols.update({name: gyro[:, i] for i, name in enumerate(GYRO)})
    cols.update({name: accel[:, i] for i, name in enumerate(ACCEL)})
    cols.update({name: q[:, i] for i, name in enumerate(TRUTH_Q)})
    cols.update({name: w_true[:, i] for i, name in enumerate(TRUTH_GYRO)})
    cols.update({name: f_true[:, i] for i, name in enumerate(TRUTH_ACCEL)})
    units = {T: "s", **{n: "rad" if increments else "rad/s" for n in GYRO},
             **{n: "m/s" if cfg.accel_kind == "increment" else "m/s^2" for n in ACCEL},
             **{n: "-" for n in TRUTH_Q}, **{n: "rad/s" for n in TRUTH_GYRO},
             **{n: "m/s^2" for n in TRUTH_ACCEL}}
    meta = {"gyro_kind": cfg.gyro_kind, "accel_kind": cfg.accel_kind, "sample_interval_s": h,
            "frame": "enu-rfu", "t0": 0.0, "truth_initial_q": quat_from_dcm(c_initial).tolist(),
            "latitude_rad": lat, "height_m": height,
            STAND_KEY: {"name": cfg.name, "segments": segments,
                        "sensors": {"gyro": to_dict(cfg.gyro), "accel": to_dict(cfg.accel)},
                        "truth": {"gyro": {"bias": gyro_spec.bias_vector,
                                           "matrix": gyro_spec.matrix},
                                  "accel": {"bias": accel_spec.bias_vector,
                                            "matrix": accel_spec.matrix},
                                  "units": {"gyro_bias": "rad/s", "accel_bias": "m/s^2"}}}}
    return pd.DataFrame(cols), units, meta


def stand_memory_bytes(cfg: StandSessionConfig) -> float:
    """Estimated peak memory of :func:`simulate_stand` (see :mod:`sinscli.memory`)."""
    from sinscli.memory import motion_bytes, session_bytes

    nodes = 16 if any(s.kind == "coning" for s in cfg.segments) else 0
    return session_bytes(cfg.samples) + motion_bytes(cfg.samples, nodes)

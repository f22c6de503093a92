"""Config of `sinscli simulate motion` and the record it makes."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sinscli.config import spec
from sinscli.errors import ConfigError

#: the largest μ = ω h (rad) of a simulated record, as `sweep-coning` allows: beyond it a
#: method has under one update per half period (for a constant rotation: the angle turned
#: per sample, beyond which the attitude is ambiguous)
MAX_MU_RAD = 3.0


@dataclass(frozen=True)
class MotionConfig:
    kind: str = spec("coning", choices=("coning", "cone", "rotation", "static"))
    theta_m: float = spec(0.1, unit="rad", ge=0.0, le=math.pi / 4, doc="coning pitch amplitude")
    phi_m: float = spec(0.1, unit="rad", ge=0.0, le=math.pi / 4, doc="coning roll amplitude")
    omega: float = spec(1.0, unit="rad/s", cyclic=True, gt=0.0, doc="coning oscillation rate")
    epsilon: float = spec(math.pi / 2, unit="rad", doc="coning phase shift")
    half_angle: float = spec(0.1, unit="rad", gt=0.0, lt=math.pi / 2, doc="cone half-angle")
    coning_rate: float = spec(1.0, unit="rad/s", cyclic=True, doc="cone rate Ω")
    rate_body: tuple[float, ...] = spec((0.0, 0.0, 1.0), unit="rad/s", doc="constant body rate")
    euler: tuple[float, ...] = spec((0.0, 0.0, 0.0), unit="rad", doc="static attitude yaw, pitch, roll")
    latitude: float = spec(0.8726646259971648, unit="rad", ge=-math.pi / 2, le=math.pi / 2)

    def __post_init__(self):
        if len(self.rate_body) != 3:
            raise ConfigError("key 'motion.rate_body' needs 3 values")
        if len(self.euler) != 3:
            raise ConfigError("key 'motion.euler' needs 3 values")

    def mu(self, h: float) -> tuple[float, str] | None:
        """μ (rad) of this motion sampled at ``h`` (s) and how it is computed, or None for a
        fixed base (whose only rate, the Earth's, is tiny)."""
        if self.kind == "coning":
            return self.omega * h, "μ = ω h from keys 'motion.omega' and 'sample_interval'"
        if self.kind == "cone":
            return (abs(self.coning_rate) * h,
                    "μ = |Ω| h from keys 'motion.coning_rate' and 'sample_interval'")
        if self.kind == "rotation":
            return (float(np.linalg.norm(self.rate_body)) * h,
                    "the angle per sample |w| h from keys 'motion.rate_body' and "
                    "'sample_interval'")
        return None

    def build(self):
        from sinscli.motion import ClassicalCone, ConstantRotation, FixedBase, ThesisConing

        if self.kind == "coning":
            return ThesisConing(self.theta_m, self.phi_m, self.omega, self.epsilon)
        if self.kind == "cone":
            return ClassicalCone(self.half_angle, self.coning_rate)
        if self.kind == "rotation":
            return ConstantRotation(tuple(self.rate_body))
        return FixedBase(tuple(self.euler), self.latitude)


@dataclass(frozen=True)
class SimulationConfig:
    motion: MotionConfig = spec(factory=MotionConfig)
    sample_interval: float = spec(0.01, gt=0.0, le=10.0, doc="gyro sample interval h (s)")
    duration: float = spec(10.0, gt=0.0, le=1e6, doc="record length (s)")
    gyro_kind: str = spec("increment", choices=("increment", "rate"))

    def __post_init__(self):
        if self.duration < self.sample_interval:
            raise ConfigError("key 'duration' is shorter than one sample interval")
        mu = self.motion.mu(self.sample_interval)
        if mu is not None and mu[0] > MAX_MU_RAD:
            raise ConfigError(f"{mu[1]} is {mu[0]:.4g} rad; at most {MAX_MU_RAD:g} rad (beyond "
                              "it a method has under one update per half period)")

    @property
    def samples(self) -> int:
        """Samples of the record: duration / sample_interval, rounded."""
        return int(round(self.duration / self.sample_interval))

    def memory_bytes(self) -> float:
        """Estimated peak memory of :func:`simulate_record` (see :mod:`sinscli.memory`)."""
        from sinscli.memory import motion_bytes

        nodes = 0
        if self.gyro_kind == "increment" and self.motion.kind == "coning":
            nodes = self.motion.build().quadrature_nodes(self.sample_interval)
        return motion_bytes(self.samples, nodes)

    def check_memory(self, where: str = "config") -> None:
        """Refuse a record the machine cannot hold (:class:`~sinscli.errors.ResourceError`
        naming the keys and both figures)."""
        from sinscli.memory import require_memory

        require_memory(self.memory_bytes(),
                       f"{where}: {self.samples:.3g} samples (keys 'duration' {self.duration:g} s "
                       f"/ 'sample_interval' {self.sample_interval:g} s)",
                       "shorten 'duration' or lengthen 'sample_interval'")


def record_layout(cfg: SimulationConfig, motion=None) -> tuple[dict, dict]:
    """(units, meta) of the record :func:`simulate_record` makes: column -> unit in the
    table's column order, and its metadata (gyro kind, sample interval, frame, the truth
    at the start)."""
    from sinscli.attitude import quat_from_dcm
    from sinscli.io.schemas import ACCEL, GYRO, T, TRUTH_Q

    motion = cfg.motion.build() if motion is None else motion
    units = {T: "s", **{k: ("rad" if cfg.gyro_kind == "increment" else "rad/s") for k in GYRO},
             **{k: "m/s^2" for k in ACCEL}, **{k: "-" for k in TRUTH_Q}}
    meta = {"gyro_kind": cfg.gyro_kind, "accel_kind": "specific_force",
            "sample_interval_s": cfg.sample_interval, "frame": "enu-rfu", "t0": 0.0,
            "truth_initial_q": quat_from_dcm(motion.dcm(0.0)).tolist()}
    return units, meta


def simulate_record(cfg: SimulationConfig, where: str = "config"):
    """An IMU table (pandas) with exact gyro outputs, specific force and truth attitude.

    Increments: row k holds ∫ over [t_k − h, t_k] (``t`` is the interval's end), so the
    initial attitude is the truth at t₀ − h. Rates: row k is the rate at t_k.
    Specific force is gravity only (the motions are rotations about a fixed point):
    f_b = Cᵀ [0, 0, g], g = normal gravity at the configured latitude.

    The whole record is made at once (:mod:`sinscli.motion.record_stream` makes the same
    record, bit for bit, in bounded memory); a record larger than the memory available is
    refused first (``where`` names the config in the message).
    """
    import pandas as pd

    from sinscli.attitude import quat_from_dcm
    from sinscli.earth import normal_gravity
    from sinscli.io.schemas import ACCEL, GYRO, T, TRUTH_Q
    from sinscli.motion import gyro_samples

    cfg.check_memory(where)
    motion = cfg.motion.build()
    h = cfg.sample_interval
    n = cfg.samples
    gyro = gyro_samples(motion, h, n, cfg.gyro_kind)
    t = h * (np.arange(n) + (1.0 if cfg.gyro_kind == "increment" else 0.0))
    c = motion.dcm(t)
    g = float(normal_gravity(cfg.motion.latitude))
    f = np.einsum("kji,j->ki", c, np.array([0.0, 0.0, g]))
    q = quat_from_dcm(c)
    cols = {T: t}
    cols.update({name: gyro[:, i] for i, name in enumerate(GYRO)})
    cols.update({name: f[:, i] for i, name in enumerate(ACCEL)})
    cols.update({name: q[:, i] for i, name in enumerate(TRUTH_Q)})
    units, meta = record_layout(cfg, motion)
    return pd.DataFrame(cols), units, meta

"""Alignment errors against their theoretical limits, over many seeds (`sinscli align
--study`): simulated fixed-base stand sessions (:mod:`sinscli.motion.stand`) of several
sensor classes, aligned on windows of several lengths, and per class and window the RMS
over the runs of the predicted 1σ errors (:mod:`sinscli.alignment.accuracy`) beside the
RMS of the errors observed against the simulation's exact truth.

Each run draws a new attitude (yaw uniform, pitch and roll normal with ``tilt_sigma``) and
new sensor instabilities and noise; one record of the longest window is simulated per run
and aligned on each window ``[0, T]`` (the rows of one run are correlated, the runs are
independent). A heading is counted only for runs whose gyrocompassing was well
conditioned; the others are the runs with heading unknown.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sinscli.alignment.config import DetectorConfig, GyrocompassConfig
from sinscli.config import spec
from sinscli.errors import ConfigError
from sinscli.motion.stand import StandSite
from sinscli.sensors.models import AccelSpec, GyroSpec

KIND = "alignment_study"
ANGLES = ("roll", "pitch", "heading")


@dataclass(frozen=True)
class SensorClass:
    """One sensor class of the study: its error levels and output kinds."""

    name: str = spec("sensor")
    description: str = ""
    gyro_kind: str = spec("increment", choices=("increment", "rate"))
    accel_kind: str = spec("increment", choices=("increment", "specific_force"))
    gyro: GyroSpec = spec(factory=GyroSpec)
    accel: AccelSpec = spec(factory=AccelSpec)


@dataclass(frozen=True)
class AlignmentStudyConfig:
    name: str = "alignment_study"
    runs: int = spec(200, ge=2, le=100000)
    site: StandSite = spec(factory=StandSite)
    sample_rate_hz: float = spec(100.0, gt=0.0, le=1e4)
    windows_s: tuple[float, ...] = spec((30.0, 100.0, 300.0), doc="alignment windows [0, T]")
    tilt_sigma: float = spec(math.radians(2.0), unit="rad", ge=0.0, le=math.radians(30.0))
    classes: tuple[SensorClass, ...] = spec((SensorClass(),))
    detector: DetectorConfig = spec(factory=DetectorConfig)
    gyrocompass: GyrocompassConfig = spec(factory=GyrocompassConfig)
    sources: dict = spec(factory=dict)

    def __post_init__(self):
        if not self.windows_s or min(self.windows_s) <= 0:
            raise ConfigError("key 'windows_s' needs positive window lengths (s)")
        if not self.classes:
            raise ConfigError("key 'classes' needs at least one sensor class")
        names = [c.name for c in self.classes]
        if len(set(names)) != len(names):
            raise ConfigError(f"key 'classes': names repeat ({', '.join(names)})")
        for w in self.windows_s:
            n = w * self.sample_rate_hz
            if abs(n - round(n)) > 1e-6:
                raise ConfigError(f"key 'windows_s': {w:g} s is not a whole number of samples "
                                  f"at {self.sample_rate_hz:g} Hz")

    @property
    def samples(self) -> int:
        return int(round(max(self.windows_s) * self.sample_rate_hz)) * self.runs * len(self.classes)


def _wrap(x):
    return np.angle(np.exp(1j * np.asarray(x, float)))


def _rms(x) -> float | None:
    x = np.asarray([v for v in x if v is not None and np.isfinite(v)], float)
    return float(np.sqrt(np.mean(x ** 2))) if x.size else None


def run_study(cfg: AlignmentStudyConfig, rng: np.random.Generator, progress=None) -> dict:
    """Run the study.

    Parameters
    ----------
    cfg : the study.
    rng : numpy Generator; each (class, run) gets its own child generator
        (``rng.spawn``), so adding a class does not change another's runs.
    progress : callable(n) called after each run, or None.

    Returns
    -------
    dict
        The body of the ``alignment_study`` artefact: ``study`` (settings), ``units``,
        ``rows`` (one per class and window: runs, gyrocompassed runs, predicted and
        observed RMS in degrees, observed / predicted), and ``runs`` (per run and window
        the errors and predictions, degrees).
    """
    from sinscli.alignment.align import align
    from sinscli.attitude import dcm_from_quat, euler_from_dcm
    from sinscli.config import build, to_dict
    from sinscli.io.schemas import ACCEL, GYRO, TRUTH_Q
    from sinscli.motion.stand import StandSessionConfig, simulate_stand

    fs = cfg.sample_rate_hz
    h = 1.0 / fs
    longest = max(cfg.windows_s)
    rows, per_run = [], []
    children = rng.spawn(len(cfg.classes) * cfg.runs)
    for ci, cls in enumerate(cfg.classes):
        acc = {w: {"pred": {a: [] for a in ANGLES}, "err": {a: [] for a in ANGLES},
                   "would": [], "compassed": 0} for w in cfg.windows_s}
        for r in range(cfg.runs):
            g = children[ci * cfg.runs + r]
            euler = [g.uniform(-math.pi, math.pi), *(g.standard_normal(2) * cfg.tilt_sigma)]
            session = build(StandSessionConfig, {
                "name": f"{cfg.name}:{cls.name}:{r}", "sample_rate_hz": fs,
                "gyro_kind": cls.gyro_kind, "accel_kind": cls.accel_kind,
                "initial_euler": euler, "segments": [{"kind": "static", "duration_s": longest}],
                "site": to_dict(cfg.site)}, "study")
            session = _with_sensors(session, cls)
            df, _, meta = simulate_stand(session, g)
            gyro = df[list(GYRO)].to_numpy() / (h if cls.gyro_kind == "increment" else 1.0)
            accel = df[list(ACCEL)].to_numpy() / (h if cls.accel_kind == "increment" else 1.0)
            truth = euler_from_dcm(dcm_from_quat(df[list(TRUTH_Q)].to_numpy()[0]))
            for w in cfg.windows_s:
                a = align(gyro, accel, df["t"].to_numpy(), h, cfg.site.latitude,
                          height_m=cfg.site.height_m, window=(0.0, w), detector=cfg.detector,
                          check=False,
                          gyrocompass=cfg.gyrocompass, gyro_errors=cls.gyro,
                          accel_errors=cls.accel, sensor_errors="config")
                err = np.degrees(_wrap(a.euler - truth))
                known = a.heading == "gyrocompass"
                e = {"roll": err[2], "pitch": err[1], "heading": err[0] if known else None}
                pred = {k: (None if v is None else math.degrees(v))
                        for k, v in a.expected_accuracy.items()}
                would = (a.gyrocompass.get("checks", {}).get("expected_heading", {})
                         .get("value_deg"))
                slot = acc[w]
                for k in ANGLES:
                    slot["err"][k].append(e[k])
                    slot["pred"][k].append(pred[k])
                slot["would"].append(would)
                slot["compassed"] += int(known)
                per_run.append({"class": cls.name, "run": r, "window_s": w,
                                "heading": a.heading, "error_deg": e, "predicted_deg": pred})
            if progress is not None:
                progress(1)
        for w in cfg.windows_s:
            slot = acc[w]
            pred = {k: _rms(slot["pred"][k]) for k in ANGLES}
            if pred["heading"] is None:
                pred["heading"] = _rms(slot["would"])
            obs = {k: _rms(slot["err"][k]) for k in ANGLES}
            ratio = {k: (obs[k] / pred[k] if obs[k] is not None and pred[k] else None)
                     for k in ANGLES}
            rows.append({"class": cls.name, "window_s": float(w), "runs": cfg.runs,
                         "gyrocompassed": slot["compassed"], "predicted_rms_deg": pred,
                         "observed_rms_deg": obs, "observed_over_predicted": ratio,
                         "description": cls.description})
    study = {"name": cfg.name, "runs": cfg.runs, "sample_rate_hz": fs,
             "windows_s": list(cfg.windows_s), "latitude_deg": math.degrees(cfg.site.latitude),
             "tilt_sigma_deg": math.degrees(cfg.tilt_sigma),
             "classes": [c.name for c in cfg.classes]}
    return {"study": study, "units": {"angles": "deg"}, "rows": rows, "runs": per_run,
            "config": to_dict(cfg)}


def _with_sensors(session, cls: SensorClass):
    import dataclasses

    return dataclasses.replace(session, gyro=cls.gyro, accel=cls.accel)

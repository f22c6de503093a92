"""Config of `sinscli align`: the static detector, the gyrocompass conditioning, the site and
the sensor error levels behind the expected accuracy (frozen dataclasses, SI inside;
``_deg``, ``_deg_s``, ``_deg_h`` … keys as everywhere in :mod:`sinscli.config`)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from sinscli.config import spec
from sinscli.errors import ConfigError
from sinscli.sensors.models import AccelSpec, GyroSpec

HEADING_MODES = ("auto", "gyrocompass", "unknown")


@dataclass(frozen=True)
class DetectorConfig:
    """A static window: every sub-window of ``window_s`` below every threshold.

    The figures are taken on block means of ``block_s`` (so that the pulse quantization
    and white noise of one sample do not count as motion): the magnitude of the mean gyro
    rate over a sub-window (a steady rotation), the spread (largest per-axis standard
    deviation) of the block means of the gyros and of the accelerometers within a
    sub-window (vibration, handling, coning), and the tilt between each sub-window's mean
    specific force and the whole window's (a slow tilt).
    """

    window_s: float = spec(1.0, gt=0.0, le=3600.0, doc="sub-window length")
    block_s: float = spec(0.05, gt=0.0, le=60.0, doc="block over which samples are averaged")
    gyro_rate_threshold: float = spec(math.radians(2.0), unit="rad/s", gt=0.0,
                                      doc="|mean gyro rate| of a sub-window")
    gyro_spread_threshold: float = spec(math.radians(0.2), unit="rad/s", gt=0.0,
                                        doc="spread of block-mean gyro rates in a sub-window")
    accel_spread_threshold: float = spec(0.1, unit="m/s^2", gt=0.0,
                                         doc="spread of block-mean specific force in a sub-window")
    tilt_threshold: float = spec(math.radians(0.5), unit="rad", gt=0.0,
                                 doc="tilt of a sub-window's mean specific force from the window's")
    gravity_tolerance: float = spec(0.05, gt=0.0, lt=1.0,
                                    doc="relative difference of |mean f| from normal gravity")
    min_duration_s: float = spec(2.0, gt=0.0, doc="shortest window the detector accepts")
    margin_s: float = spec(0.5, ge=0.0, doc="trimmed from a detected window's ends next to motion")
    choose: str = spec("first", choices=("first", "longest"))

    def __post_init__(self):
        if self.block_s > self.window_s:
            raise ConfigError(f"key 'detector.block_s' ({self.block_s:g} s) is longer than "
                              f"'detector.window_s' ({self.window_s:g} s)")


@dataclass(frozen=True)
class GyrocompassConfig:
    """When gyrocompassing is well conditioned (all must hold; else the heading is unknown,
    or, with ``heading: gyrocompass``, the alignment is refused)."""

    max_latitude: float = spec(math.radians(85.0), unit="rad", gt=0.0, le=math.pi / 2,
                               doc="|latitude| above it: too near a pole")
    min_snr: float = spec(10.0, gt=0.0, doc="Ω cos L over the noise of the mean east rate")
    max_bias_ratio: float = spec(0.5, gt=0.0,
                                 doc="observed north/up gyro bias over Ω cos L")
    max_heading_error: float = spec(math.radians(5.0), unit="rad", gt=0.0,
                                    doc="expected heading error (1σ) from the sensor errors")


@dataclass(frozen=True)
class AlignmentConfig:
    """Everything `sinscli align` needs beside the record.

    ``latitude`` / ``height_m``: None takes the record's metadata (``latitude_rad``,
    ``height_m``). ``window``: ``[t_start_s, t_end_s]`` of the record's time stamps, None
    for the detector. ``heading``: ``auto`` (gyrocompass when conditioned, else unknown),
    ``gyrocompass`` (refuse when not conditioned), ``unknown`` (leveling only); a
    ``given_heading`` (compass heading, clockwise from north, ``given_heading_deg``) skips
    gyrocompassing. ``gyro`` / ``accel``: the sensors' error levels for the expected
    accuracy (bias, scale-factor and their instabilities, noise, quantization); None takes
    the record's (a simulated stand session carries them), else only the noise measured
    on the window enters.
    """

    latitude: float | None = spec(None, unit="rad", ge=-math.pi / 2, le=math.pi / 2)
    height_m: float | None = spec(None, ge=-500.0, le=10000.0)
    window: tuple[float, ...] | None = spec(None, doc="[t_start_s, t_end_s]")
    detector: DetectorConfig = spec(factory=DetectorConfig)
    gyrocompass: GyrocompassConfig = spec(factory=GyrocompassConfig)
    heading: str = spec("auto", choices=HEADING_MODES)
    given_heading: float | None = spec(None, unit="rad", doc="compass heading, clockwise from north")
    gyro: GyroSpec | None = spec(None)
    accel: AccelSpec | None = spec(None)

    def __post_init__(self):
        if self.window is not None:
            if len(self.window) != 2 or not self.window[1] > self.window[0]:
                raise ConfigError(f"key 'window' must be [t_start_s, t_end_s] with t_end_s > "
                                  f"t_start_s (got {list(self.window)})")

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
#: the biases counted in the expected accuracy of an uncalibrated record: an uncalibrated
#: consumer MEMS IMU's, as typical datasheet figures give them (Bosch Sensortec BMI088
#: datasheet: accelerometer zero-g offset ±20 mg, gyro zero-rate offset ±1 °/s, typical),
#: taken as 1σ per axis
STATED_ACCEL_BIAS = 0.020 * 9.80665
STATED_GYRO_BIAS = math.radians(1.0)
STATED_SOURCE = "Bosch BMI088 datasheet, typical zero-g / zero-rate offset"


@dataclass(frozen=True)
class DetectorConfig:
    """The static detector of :mod:`sinscli.statics` (the product's one definition) and what
    `align` adds to it.

    A sample is static when the gyro and accelerometer variances over the ``window_s``
    window centred on it are at most ``factor`` times the noise variance measured on the
    record (per axis), and its mean gyro rate is within ``rate_factor`` noise σ of the
    rate at rest; a window is a run of static samples at least ``min_duration_s`` long
    whose mean specific force is within ``gravity_tolerance`` of normal gravity (the units
    and the rest: the detector itself knows no units) and whose sub-windows' mean specific
    force stays within ``tilt_threshold`` of the window's (a slow tilt, below the noise of
    one window). The noise is measured on the record itself, so a record with no rest at
    all would pass as its own noise: its quietest tenth must be quieter than
    ``gyro_noise_max`` and ``accel_noise_max`` (per-sample σ; the defaults are well above a
    consumer MEMS IMU's, 0.05–0.3 °/s and 0.01–0.07 m/s² at 100 Hz–2 kHz, and below hand
    tremor and coning).
    """

    window_s: float = spec(0.5, gt=0.0, le=3600.0, doc="sliding window of the variances")
    factor: float = spec(3.0, gt=1.0, doc="variance over the measured noise variance, at most")
    rate_factor: float | None = spec(3.0, gt=0.0,
                                     doc="|mean gyro rate - rest rate| in noise σ, at most "
                                         "(null: no mean-rate test)")
    floor_quantile: float = spec(0.1, gt=0.0, lt=1.0,
                                 doc="quantile of the block variances taken as the noise")
    gravity_tolerance: float = spec(0.05, gt=0.0, lt=1.0,
                                    doc="relative difference of |mean f| from normal gravity")
    tilt_threshold: float = spec(math.radians(0.5), unit="rad", gt=0.0,
                                 doc="tilt of a sub-window's mean specific force from the window's")
    gyro_noise_max: float = spec(math.radians(1.0), unit="rad/s", gt=0.0,
                                 doc="per-sample gyro noise σ of the record's quietest tenth, "
                                     "at most (else the record has no rest)")
    accel_noise_max: float = spec(0.2, unit="m/s^2", gt=0.0,
                                  doc="per-sample accelerometer noise σ likewise")
    min_duration_s: float = spec(2.0, gt=0.0, doc="shortest window the detector accepts")
    choose: str = spec("first", choices=("first", "longest"))

    def static_detector(self):
        from sinscli.statics import StaticDetector

        return StaticDetector(window_s=self.window_s, factor=self.factor,
                              rate_factor=self.rate_factor,
                              min_duration_s=self.min_duration_s,
                              floor_quantile=self.floor_quantile)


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
    on the window enters, with the residual biases: the standard errors of the
    ``calibration`` YAML's coefficients (``bias_se``, ``matrix_se``; or the record's
    metadata ``calibration``), else the stated ``accel_bias`` / ``gyro_bias``
    (``accel_bias_mg``, ``gyro_bias_deg_h``; defaults those of an uncalibrated consumer
    MEMS IMU, :data:`STATED_ACCEL_BIAS`) — the accuracy "if the bias is as stated".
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
    calibration: str | None = spec(None, doc="calibration YAML applied to the outputs before "
                                             "leveling (unless the record is calibrated "
                                             "already); its coefficients' standard errors "
                                             "are the residual biases counted")
    accel_bias: float = spec(STATED_ACCEL_BIAS, unit="m/s^2", ge=0.0,
                             doc="stated accelerometer bias (1σ per axis) counted when no "
                                 "calibration is given")
    gyro_bias: float = spec(STATED_GYRO_BIAS, unit="rad/s", ge=0.0,
                            doc="stated gyro bias (1σ per axis) counted when no calibration "
                                "is given")

    def __post_init__(self):
        if self.given_heading is not None and self.heading in ("gyrocompass", "unknown"):
            raise ConfigError(f"key 'given_heading_deg' (or --heading-deg) gives the heading, "
                              f"key 'heading' (or --heading) {self.heading!r} asks to "
                              + ("gyrocompass it" if self.heading == "gyrocompass"
                                 else "leave it unknown") + ": give one of them")
        if self.window is not None:
            if len(self.window) != 2 or not self.window[1] > self.window[0]:
                raise ConfigError(f"key 'window' must be [t_start_s, t_end_s] with t_end_s > "
                                  f"t_start_s (got {list(self.window)})")

"""What a column's (or array's) name says: the sensor, the axis, the unit, a time stamp.

The words are those of common loggers' headers (the sources are cited in
``tests/test_import_guess.py``): ``gyr_x``, ``Gyroscope x (rad/s)``, ``w_RS_S_x [rad s^-1]``
(EuRoC / TUM-VI), ``GyX`` / ``AcX`` (MPU-6050 sketches), ``acc_x``,
``a_RS_S_x [m s^-2]``, ``Acceleration x (m/s^2)``, ``time``, ``timestamp``,
``seconds_elapsed``, ``t_ms``, ``millis``. A name is cut into lowercase tokens at every
character that is not a letter or a digit; a unit may also be written inside the name
(``(rad/s)``, ``[m s^-2]``, ``_deg_s``).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

GYRO_WORDS = ("gyr", "gyro", "gyroscope", "omega", "angular", "angularvelocity", "rot",
              "rotation", "w", "gy", "g")
ACCEL_WORDS = ("acc", "accel", "accelerometer", "acceleration", "linear", "a", "ac", "f",
               "gf", "specific")
TIME_WORDS = ("time", "timestamp", "t", "millis", "micros", "stamp", "ts", "seconds",
              "elapsed", "sec", "tick", "zeit")
#: words of a sample counter (a row index, not a time)
INDEX_WORDS = ("n", "samples", "sample", "index", "idx", "count", "counter", "nr", "no")
#: words of quantities the import does not take (left out of a proposal)
OTHER_WORDS = ("mag", "magnetometer", "magnetic", "temp", "temperature", "gravity", "quat",
               "orientation", "roll", "pitch", "yaw", "pressure", "absolute", "norm", "lux")

_TIME_UNITS = {"ns": "ns", "nanoseconds": "ns", "us": "us", "µs": "us", "micros": "us",
               "microseconds": "us", "ms": "ms", "millis": "ms", "milliseconds": "ms",
               "s": "s", "sec": "s", "seconds": "s", "secs": "s"}
_GYRO_UNIT = ((re.compile(r"rad\s*/\s*s|rad\s*s\^?-1|rad_s\b|rads\b"), "rad/s"),
              (re.compile(r"deg\s*/\s*s|°\s*/\s*s|dps\b|deg_s\b|degs\b"), "deg/s"))
_ACCEL_UNIT = ((re.compile(r"m\s*/\s*s\s*(\^?2|²)|m\s*s\^?-2|m_s2\b|m_s_2\b|ms2\b"), "m/s^2"),
               (re.compile(r"(^|[^a-z])mg($|[^a-z])"), "mg"),
               (re.compile(r"[(\[_ ]g[)\]]?$|^gf[xyz]"), "g"))


@dataclass(frozen=True)
class NameHint:
    """What a name says (None: it says nothing about that)."""

    sensor: str | None          # "gyro", "accel", "time", "index" or "other"
    axis: str | None            # "x", "y", "z"
    unit: str | None            # a unit of the mapping's gyro_unit / accel_unit / time_unit


def tokens(name: str) -> list[str]:
    """Lowercase tokens of a name, cut at anything not a letter or digit."""
    return [t for t in re.split(r"[^0-9a-zµ°]+", name.lower()) if t]


def _axis(toks: list[str]) -> tuple[str | None, list[str]]:
    """The axis letter and the tokens without it: a token x/y/z, or one ending in it
    after a sensor prefix (``gyrx``, ``acx``, ``gx``)."""
    for i, t in enumerate(toks):
        if t in ("x", "y", "z"):
            return t, toks[:i] + toks[i + 1:]
    for i, t in enumerate(toks):
        if len(t) >= 2 and t[-1] in "xyz" and t[:-1] in GYRO_WORDS + ACCEL_WORDS:
            return t[-1], toks[:i] + [t[:-1]] + toks[i + 1:]
    return None, toks


def hint(name: str) -> NameHint:
    """What ``name`` says about its column (see the module docstring)."""
    low = name.lower()
    toks = tokens(name)
    axis, rest = _axis(toks)
    head = rest[0] if rest else ""
    if any(t in OTHER_WORDS for t in rest):
        return NameHint("other", axis, None)
    if axis is None and rest and (head in TIME_WORDS or head.startswith("time")):
        unit = next((_TIME_UNITS[t] for t in rest if t in _TIME_UNITS), None)
        return NameHint("time", None, unit)
    if axis is None and rest and all(t in INDEX_WORDS for t in rest):
        return NameHint("index", None, None)
    gyro = any(t in GYRO_WORDS or t.startswith(("gyr", "angular")) for t in rest)
    accel = any(t in ACCEL_WORDS or t.startswith("acc") for t in rest)
    # 'g' alone is a gyro prefix (gx) but also the unit g (ax_g): the accel words win
    if gyro and accel:
        gyro = not any(t in ("a", "ac", "acc", "accel", "acceleration") or
                       t.startswith("acc") for t in rest)
        accel = not gyro
    sensor = "gyro" if gyro else "accel" if accel else None
    unit = None
    table = _GYRO_UNIT if sensor == "gyro" else _ACCEL_UNIT if sensor == "accel" else ()
    for pattern, u in table:
        if pattern.search(low):
            unit = u
            break
    return NameHint(sensor, axis, unit)

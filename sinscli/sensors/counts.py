"""Raw ADC counts: how a logger encodes them, and the sensor's nominal sensitivity.

A mapping whose ``gyro_unit`` or ``accel_unit`` is ``raw`` may describe the counts in a
``raw:`` block::

    raw:
      encoding: signed          # signed numbers (default) | twos_complement | offset_binary
      bits: 16                  # the converter's word length
      gyro_sensitivity: 16.384  # nominal counts per gyro_sensitivity_unit (optional)
      gyro_sensitivity_unit: deg/s
      accel_sensitivity: 2048   # nominal counts per accel_sensitivity_unit (optional)
      accel_sensitivity_unit: g

``twos_complement`` is a word written as an unsigned number (0 … 2^bits − 1, the upper
half negative); ``offset_binary`` has zero at 2^(bits−1). The import decodes both to
signed counts. The nominal sensitivities (a datasheet's LSB per unit at the configured
range) are not applied: a calibration estimates the actual matrix. They serve the
plausibility checks (gravity at rest, the turns) and the sanity of the estimated scale
factors, and give the stand-free calibration its starting point. Without them those
checks say they are not applicable.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sinscli.config import spec
from sinscli.errors import SinsError
from sinscli.sensors.raw import ACCEL_SENSITIVITY_UNITS, ENCODINGS, GYRO_SENSITIVITY_UNITS
from sinscli.units import CSV_ACCEL_UNITS, CSV_GYRO_UNITS

#: metadata key of a raw record's description (:func:`record`)
META_KEY = "raw"


@dataclass(frozen=True)
class RawSpec:
    """The ``raw:`` block of a mapping (module docstring)."""

    encoding: str = spec("signed", choices=ENCODINGS)
    bits: int = spec(16, ge=2, le=32, doc="word length of the converter")
    gyro_sensitivity: float | None = spec(None, gt=0.0, doc="nominal counts per "
                                                            "gyro_sensitivity_unit")
    gyro_sensitivity_unit: str = spec("deg/s", choices=GYRO_SENSITIVITY_UNITS)
    accel_sensitivity: float | None = spec(None, gt=0.0, doc="nominal counts per "
                                                             "accel_sensitivity_unit")
    accel_sensitivity_unit: str = spec("g", choices=ACCEL_SENSITIVITY_UNITS)

    def counts_per_si(self, triad: str) -> float | None:
        """Nominal counts per rad/s (gyro) or per m/s² (accel), None when not given."""
        if triad == "gyro":
            s, unit = self.gyro_sensitivity, CSV_GYRO_UNITS[self.gyro_sensitivity_unit][1]
        else:
            s, unit = self.accel_sensitivity, CSV_ACCEL_UNITS[self.accel_sensitivity_unit][1]
        return None if s is None else s / unit


def decode(values: np.ndarray, raw: RawSpec, what: str) -> np.ndarray:
    """Signed counts from the words of ``values`` (N, 3) as ``raw.encoding`` writes them.

    Raises
    ------
    SinsError
        A word outside the encoding's range (``what`` names the columns).
    """
    full = 2.0 ** raw.bits
    half = full / 2.0
    lo, hi = (-half, half - 1) if raw.encoding == "signed" else (0.0, full - 1)
    finite = values[np.isfinite(values)]
    if finite.size and (finite.min() < lo or finite.max() > hi):
        bad = finite.min() if finite.min() < lo else finite.max()
        raise SinsError(f"{what}: value {bad:g} is outside the {raw.bits}-bit "
                        f"{raw.encoding} range {lo:g}..{hi:g}", key="raw.encoding",
                        value=raw.encoding)
    if raw.encoding == "twos_complement":
        return np.where(values >= half, values - full, values)
    if raw.encoding == "offset_binary":
        return values - half
    return values


def record(raw: RawSpec) -> dict:
    """The metadata of a raw record: the block as given plus the nominal counts per SI
    unit (``gyro_counts_per_si``, ``accel_counts_per_si``: per rad/s and per m/s², the
    names a simulated raw session's metadata uses too; None when not given)."""
    from sinscli.config import to_dict

    return {**to_dict(raw), "gyro_counts_per_si": raw.counts_per_si("gyro"),
            "accel_counts_per_si": raw.counts_per_si("accel")}


def nominal_scale(meta: dict, triad: str) -> float | None:
    """Nominal counts per SI unit of ``triad`` of a record's metadata, None when its
    outputs are not raw or the sensitivity is not given."""
    if meta.get(f"{triad}_kind") != "raw":
        return None
    block = meta.get(META_KEY) or {}
    value = block.get(f"{triad}_counts_per_si")
    return None if value is None else float(value)


def declared(values, unit: str, triad: str, raw: dict, source: str, dt: float,
             key: str | None = None):
    """The values a plausibility check reads and their :class:`Declared` unit.

    SI units: ``values`` as they are and the unit table's Declared. Raw counts with a
    nominal sensitivity (``raw``: :func:`record`'s dict): the values in SI at that
    sensitivity, and a Declared of the one unit ``raw`` (so a check names the
    sensitivity, not a unit mix-up); without one: None (the checks say they do not apply).
    """
    from sinscli.plausibility.base import Declared
    from sinscli.units import CSV_ACCEL_UNITS, CSV_GYRO_UNITS

    key = key or f"{triad}_unit"
    table = CSV_GYRO_UNITS if triad == "gyro" else CSV_ACCEL_UNITS
    if unit != "raw" or values is None:
        return values, Declared.from_table(unit, key, source, table, dt)
    per_si = raw.get(f"{triad}_counts_per_si")
    if per_si is None:
        return values, None
    sens = f"raw.{triad}_sensitivity"
    kind = "rate" if triad == "gyro" else "specific_force"
    return values / per_si, Declared("raw", f"{key} raw with {sens}", source,
                                     {"raw": 1.0 / per_si}, {"raw": kind})

"""The checks' vocabulary: bands, declared units, findings, overrides."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

from sinscli.errors import SinsError

#: plausible IMU sample rates, Hz (inclusive)
RATE_BAND_HZ = (1.0, 1.0e5)
#: plausible median static |f| / local gravity
ACCEL_BAND = (0.8, 1.25)
#: plausible |integrated gyro| / |commanded rotation| of a turn or rotation section
TURN_BAND = (0.5, 2.0)
#: a static gyro reading above this is no bias, rad/s (20 deg/s)
GYRO_BIAS_CEILING_RAD_S = math.radians(20.0)
#: a gyro rate above this is beyond any MEMS gyro's range, rad/s (4000 deg/s)
GYRO_RANGE_CEILING_RAD_S = math.radians(4000.0)
#: a section turning less than this is not used to judge the gyro (bias x dwell could
#: rival it), rad
MIN_TURN_RAD = math.radians(90.0)
#: an axis takes part in the direction check where its commanded share is at least this
AXIS_SHARE = 0.25
#: the order the checks run in, and their ``--no-check`` names
CHECKS = ("sample-rate", "accel-units", "gyro-units", "rotation-direction", "hold-durations",
          "gravity-turns", "earth-rate")


class ImplausibleError(SinsError):
    """A recording whose declared units (or schedule) do not fit its data."""


@dataclass(frozen=True)
class Declared:
    """A declared unit, where it was declared, and the units it could have been instead.

    Attributes
    ----------
    unit : the declared unit, e.g. ``"deg/s"``
    key : the key that declared it, as messages name it, e.g. ``"gyro_unit"``
    source : where that key lives, e.g. ``"mapping configs/real/ferraris_mapping.yaml"``
    factors : accepted unit -> factor from a value in that unit to the checked SI
        quantity (rad/s, m/s^2, or s for time); the declared unit is among them
    kinds : accepted unit -> its kind (rate, increment …); a unit of the declared kind is
        the likelier mistake, so suggestions prefer it
    """

    unit: str
    key: str
    source: str
    factors: dict[str, float] = field(default_factory=dict)
    kinds: dict[str, str] = field(default_factory=dict)

    @classmethod
    def from_table(cls, unit: str, key: str, source: str, table: dict, dt: float | None):
        """From a ``{unit: (kind, factor)}`` table; increments become rates over ``dt``
        and ``raw`` units take no part (None when the declared unit is raw)."""
        factors = {u: f / dt if kind == "increment" else f
                   for u, (kind, f) in table.items() if kind != "raw"}
        if unit not in factors:
            return None
        return cls(unit, key, source, factors, {u: table[u][0] for u in factors})

    def says(self) -> str:
        return f"{self.key} {self.unit!r} ({self.source})"

    def rescaled(self, si_value: float) -> dict[str, float]:
        """``si_value`` as each accepted unit would have made it."""
        raw = si_value / self.factors[self.unit]
        return {u: raw * f for u, f in self.factors.items()}


@dataclass
class Finding:
    """One check's outcome: ``status`` passed, failed or not applicable; ``record`` its
    measured figures (plain types); ``message`` the one-line refusal when it failed."""

    check: str
    status: str
    record: dict
    message: str | None = None


def located(findings: list[Finding], file) -> list[Finding]:
    """``findings`` with each refusal prefixed by the file it concerns (the checks name
    none: they look at arrays); an overriding record keeps the prefixed message."""
    return [f if f.message is None else dataclasses.replace(f, message=f"{file}: {f.message}")
            for f in findings]


def enforce(findings: list[Finding], off=(), inherited: dict | None = None) -> dict:
    """Raise the first failed check unless overridden; return every check's record.

    Parameters
    ----------
    findings : in the order the checks ran
    off : names of checks the user overrode (``--no-check NAME``; ``"all"`` for every one)
    inherited : an earlier ``plausibility`` record (the imported session's): a check
        overridden there stays overridden, and says so

    Returns
    -------
    dict check -> record with ``status`` (passed, overridden, not applicable) and the
    measured figures; an overridden check keeps the refusal it would have given.

    Raises
    ------
    ImplausibleError
        The first failed check that is not overridden, one line ending with the override.
    """
    off = set(off)
    inherited = inherited or {}
    out = {}
    for f in findings:
        rec = {"status": f.status, **f.record}
        if f.status == "failed":
            earlier = inherited.get(f.check) or {}
            if f.check in off or "all" in off:
                rec.update(status="overridden", message=f.message,
                           override=f"--no-check {f.check}")
            elif earlier.get("status") == "overridden":
                rec.update(status="overridden", message=f.message,
                           override=f"{earlier.get('override', 'an override')} (recorded in "
                                    "the input's metadata)")
            else:
                raise ImplausibleError(f"{f.message} (override: <<no_check>> {f.check})")
        out[f.check] = rec
    return out


def summary(records: dict) -> str:
    """One line of the measured figures, for a command's report."""
    parts = []
    for name, r in records.items():
        if r["status"] == "not applicable":
            continue
        tag = "" if r["status"] == "passed" else " OVERRIDDEN"
        if name == "accel-units":
            parts.append(f"|f| {r['measured']:.4g} m/s^2 = {r['ratio']:.4g} x gravity{tag}")
        elif name == "gyro-units" and r["unit"] == "-":
            parts.append(f"turns {r['measured']:.3g}x the schedule's{tag}")
        elif name == "gyro-units":
            parts.append(f"gyro {r['measured']:.3g} rad/s{tag}")
        elif name == "sample-rate":
            parts.append(f"{r['measured']:.4g} Hz{tag}")
        elif name == "rotation-direction":
            parts.append(f"directions {'agree' if tag == '' else 'reversed'}{tag}")
        elif name == "hold-durations":
            parts.append(f"sections {r['measured']:.3g}x the schedule's durations{tag}")
        elif name == "gravity-turns":
            parts.append(f"turns between holds missed by {r['measured']:.2g} of the tilt "
                         f"({r['pairs']} pairs){tag}")
        elif name == "earth-rate":
            parts.append(f"Earth's rate {r['measured']:.3g}x{tag}")
        elif name == "scale-factor":
            parts.append(f"largest |scale factor - 1| {r['measured']:.3g}{tag}")
    return "plausibility: " + "; ".join(parts) if parts else ""

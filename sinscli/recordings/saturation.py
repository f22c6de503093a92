"""Samples at the rail of a sensor's range.

A sensor driven beyond its full-scale range outputs its largest code: the sample says
"at least this much", and an integrator fed it loses the rest of the motion for good. With
the range in the mapping (``gyro_range_deg_s`` or ``gyro_range`` in rad/s,
``accel_range_g``), a sample is at the rail when one component's magnitude reaches
``saturation_fraction`` (default 0.99) of the range. The fraction sits below 1 because
converted full-scale codes fall a little short of the nominal range: a 16-bit gyro of
+-2000 deg/s at 16.4 LSB/(deg/s) tops out at 32767 / 16.4 = 1998 deg/s. Increments are
compared as increment / sample interval.

``saturation: refuse`` (the default) refuses a recording with any sample at the rail,
naming the first (row, column, value) and how many; ``saturation: flag`` imports it and
lists the saturated samples per column in the metadata (``saturation``: count, first and
last row, and the time of each run of consecutive samples at the rail, up to
:data:`MAX_RUNS` runs per column).
"""

from __future__ import annotations

import math

import numpy as np

from sinscli.units import STANDARD_GRAVITY_M_S2 as G_N
from sinscli.errors import ArtefactError

#: runs of saturated samples listed per column in the metadata at most
MAX_RUNS = 20


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(edges == 1).tolist(), np.flatnonzero(edges == -1).tolist()))


def check(sensors: list[tuple[str, np.ndarray, list[str], float | None, str, float, str]],
          fraction: float, policy: str, t: np.ndarray, row, mapping: str) -> dict:
    """Find samples at the rail and refuse or flag them.

    Parameters
    ----------
    sensors : per triad (key, values (N, 3) in SI rate units, column labels, range in the
        same unit or None, the unit shown in messages, factor from SI to it, the mapping
        key of the range)
    fraction : ``saturation_fraction``
    policy : ``refuse`` or ``flag``
    t : the table's time, s; ``row``: a row namer, for messages and the metadata

    Returns
    -------
    dict
        The ``saturation`` metadata (empty when no range was given).

    Raises
    ------
    ArtefactError
        ``policy`` refuse and a sample at the rail (not naming the file: the caller adds
        it).
    """
    out: dict = {}
    for key, values, labels, full, unit, factor, range_key in sensors:
        if full is None:
            continue
        rail = fraction * full
        hit = np.abs(values) >= rail
        cols = {}
        for j, label in enumerate(labels):
            runs = _runs(hit[:, j])
            if not runs:
                continue
            cols[label] = {"count": int(hit[:, j].sum()), "first_row": row(runs[0][0]),
                           "runs": [{"row": row(a), "t_s": float(t[a]), "samples": b - a}
                                    for a, b in runs[:MAX_RUNS]],
                           "runs_total": len(runs)}
        out[key] = {"range": full * factor, "unit": unit, "rail": rail * factor,
                    "fraction": fraction, "samples": int(hit.any(axis=1).sum()),
                    "columns": cols}
        if cols and policy == "refuse":
            i, j = (int(v) for v in np.argwhere(hit)[0])
            v = values[i, j] * factor
            raise ArtefactError(
                f"{key} column {labels[j]!r} is at the rail at {row(i)} "
                f"(t = {t[i]:.6g} s): {v:.5g} {unit}, |value| >= {fraction:g} x the range "
                f"{full * factor:g} {unit} ({range_key}, mapping {mapping}); "
                f"{int(hit.any(axis=1).sum())} sample(s) saturated in "
                f"{', '.join(cols)}: import them flagged with saturation: flag")
    if out:
        out["policy"] = policy
    return out


def gyro_display(gyro_unit: str) -> tuple[str, float]:
    """The unit messages show a gyro rate in, and the factor from rad/s."""
    return ("deg/s", 180.0 / math.pi) if gyro_unit.startswith("deg") else ("rad/s", 1.0)


def accel_display() -> tuple[str, float]:
    """Accelerometer ranges are stated in g."""
    return "g", 1.0 / G_N

"""All checks on one recording: where its holds and turns are, what gravity it must read."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sinscli.plausibility.base import Declared, Finding, located
from sinscli.plausibility.kinematics import check_durations, check_earth_rate, \
    check_gravity_turns
from sinscli.plausibility.checks import check_accel, check_direction, check_gyro, \
    check_sample_rate, motions


def locate(labels, schedule) -> dict[str, np.ndarray]:
    """Row indices of each schedule position in the section labels (positions not found
    are left out; the calibration itself refuses missing or repeated sections)."""
    if labels is None or schedule is None:
        return {}
    lab = np.asarray(["" if v is None or (isinstance(v, float) and np.isnan(v)) else str(v)
                      for v in labels], dtype=object)
    out = {}
    for name in schedule.names:
        r = np.flatnonzero(lab == name)
        if r.size:
            out[name] = r
    return out


def site_gravity(schedule) -> tuple[float, str]:
    """The local gravity the accelerometer must read at rest, m/s^2, and what it is."""
    from sinscli.earth import STANDARD_GRAVITY_M_S2, normal_gravity

    if schedule is None:
        return STANDARD_GRAVITY_M_S2, "standard gravity (no site latitude known)"
    site = schedule.spec.site
    if site.gravity_m_s2 is not None:
        return float(site.gravity_m_s2), "schedule's site gravity"
    g = float(normal_gravity(site.latitude, site.height_m))
    return g, (f"normal gravity at latitude {math.degrees(site.latitude):.4g} deg, "
               f"height {site.height_m:g} m")


@dataclass(frozen=True)
class Recording:
    """What the checks look at, in SI, with the declared units.

    Attributes
    ----------
    where : the file, for messages
    dt : sample interval, s (fitted to the stamps, or 1 / the given rate)
    rate_key : what gave the rate (``"time column 't'"``, ``"sample_rate_hz (mapping m)"``)
    time : the time column's declared unit (None when the rate was given)
    gyro : (N, 3) rad/s; ``gyro_unit`` its declared unit (None: raw)
    accel : (N, 3) m/s^2 or None; ``accel_unit`` its declared unit (None: raw)
    labels : section label per row, or None
    schedule : the resolved :class:`~sinscli.calibration.schedules.Schedule`, or None
    """

    where: str
    dt: float
    rate_key: str
    time: Declared | None
    gyro: np.ndarray
    gyro_unit: Declared | None
    accel: np.ndarray | None
    accel_unit: Declared | None
    labels: object = None
    schedule: object = None


def check_recording(rec: Recording) -> list[Finding]:
    """Every check of :data:`CHECKS` on one recording, in order (messages name its file)."""
    sched = rec.schedule
    rows = locate(rec.labels, sched)
    static = [rows[p.name] for p in (sched.positions if sched else ())
              if p.kind == "static" and p.name in rows]
    moving = motions(rec.gyro, rec.dt, rows, sched) if sched is not None else []
    g, g_what = site_gravity(sched)
    static_rows = np.concatenate(static) if static else None
    direction = (check_direction(moving) if sched is not None else
                 Finding("rotation-direction", "not applicable",
                         {"reason": "no schedule: nothing says how the recording turns"}))
    holds = [(int(r[0]), int(r[-1]) + 1) for r in static
             if len(r) >= 2 and r[-1] - r[0] + 1 == len(r)]
    return located([check_sample_rate(rec.dt, rec.time, rec.rate_key),
                    check_accel(rec.accel, static_rows, g, g_what, rec.accel_unit),
                    check_gyro(rec.gyro, moving, static, rec.gyro_unit),
                    direction,
                    check_durations(rows, sched, rec.dt, rec.rate_key, rec.time),
                    check_gravity_turns(rec.gyro, rec.accel, rec.dt, rec.gyro_unit, rec.time,
                                        rec.rate_key, holds),
                    check_earth_rate(rec.gyro, rows, sched, rec.gyro_unit)], rec.where)

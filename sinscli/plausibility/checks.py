"""The four checks, each on arrays already in SI (see :mod:`sinscli.plausibility`)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sinscli.plausibility.base import (ACCEL_BAND, AXIS_SHARE, GYRO_BIAS_CEILING_RAD_S,
                                      GYRO_RANGE_CEILING_RAD_S, MIN_TURN_RAD, RATE_BAND_HZ,
                                      TURN_BAND, Declared, Finding)

_XYZ = "xyz"


def _fit(declared: Declared, si_value: float, ok, closeness, unit: str) -> str:
    """The accepted unit (other than the declared one) that makes ``si_value`` pass
    ``ok``: of the declared kind if one fits, then the one ``closeness`` ranks best; as a
    clause of the message (``unit``: that of the figure it would give)."""
    alts = {u: v for u, v in declared.rescaled(si_value).items()
            if u != declared.unit and ok(v)}
    if not alts:
        return f"no unit {declared.key} accepts fits: check the columns"
    kind = declared.kinds.get(declared.unit)
    u = min(alts, key=lambda k: (declared.kinds.get(k) != kind, closeness(alts[k])))
    factor = declared.factors[declared.unit] / declared.factors[u]
    return f"{declared.key} {u!r} would give {_num(alts[u])} {unit} (a factor {factor:.4g})"


def _num(v: float) -> str:
    return f"{v:.4g}"


def _hz(v: float) -> str:
    return f"{v / 1e3:g} kHz" if v >= 1e3 else f"{v:g} Hz"


def _log_dist(target: float):
    return lambda v: abs(math.log(v / target)) if v > 0 else math.inf


# -- sample rate -------------------------------------------------------------------------

def check_sample_rate(dt: float, declared: Declared | None, key: str) -> Finding:
    """The sample rate ``1/dt`` must lie in :data:`RATE_BAND_HZ`.

    Parameters
    ----------
    dt : sample interval, s (the import's fitted time base, :mod:`sinscli.recordings.time_base`)
    declared : the time column's declared unit (factors to s), or None when the rate was
        given directly
    key : what gave the rate, for messages (``"time column 't'"``, ``"sample_rate_hz"``)
    """
    lo, hi = RATE_BAND_HZ
    rate = 1.0 / dt
    record = {"measured": rate, "unit": "Hz", "band": [lo, hi],
              "what": f"sample rate from the {key}"}
    if lo <= rate <= hi:
        return Finding("sample-rate", "passed", record)
    msg = (f"the {key} gives a sample rate of {_num(rate)} Hz, outside the "
           f"plausible IMU band {_hz(lo)} ... {_hz(hi)}")
    if declared is not None:
        step = dt / declared.factors[declared.unit]      # the interval in the column's unit
        rates = {u: 1.0 / (step * f) for u, f in declared.factors.items()}
        alts = [u for u, r in rates.items() if u != declared.unit and lo <= r <= hi]
        msg += f" with {declared.says()}"
        if alts:
            # of several fitting units, the one nearest the middle of the band (log scale)
            mid = math.sqrt(lo * hi)
            u = min(alts, key=lambda a: abs(math.log(rates[a] / mid)))
            msg += f"; {declared.key} {u!r} would give {_num(rates[u])} Hz"
        else:
            msg += "; no time unit fits"
    return Finding("sample-rate", "failed", record, msg)


# -- accelerometer -------------------------------------------------------------------------

def check_accel(accel: np.ndarray | None, static_rows: np.ndarray | None,
                gravity: float, gravity_what: str, declared: Declared | None) -> Finding:
    """The median |f| at rest must be near the local gravity (:data:`ACCEL_BAND`).

    Parameters
    ----------
    accel : (N, 3) specific force as declared, m/s^2 (None: no accelerometer)
    static_rows : row indices of the static holds (None or empty: use every row)
    gravity : local gravity, m/s^2; ``gravity_what`` says which (for messages)
    declared : the accelerometer's declared unit (None: raw, not checked)
    """
    if accel is None:
        return Finding("accel-units", "not applicable", {"reason": "no accelerometer columns"})
    if declared is None:
        return Finding("accel-units", "not applicable",
                       {"reason": "raw accelerometer outputs (no unit to check)"})
    use_static = static_rows is not None and len(static_rows) > 0
    rows = static_rows if use_static else slice(None)
    what = "over the static holds" if use_static else "over all samples (no static hold labelled)"
    measured = float(np.median(np.linalg.norm(accel[rows], axis=1)))
    lo, hi = ACCEL_BAND
    record = {"measured": measured, "unit": "m/s^2", "what": f"median |f| {what}",
              "gravity": gravity, "gravity_what": gravity_what, "ratio": measured / gravity,
              "band": [lo * gravity, hi * gravity]}
    if lo * gravity <= measured <= hi * gravity:
        return Finding("accel-units", "passed", record)
    fit = _fit(declared, measured, lambda v: lo * gravity <= v <= hi * gravity,
               _log_dist(gravity), "m/s^2")
    msg = (f"median |f| {what} is {_num(measured)} m/s^2 with {declared.says()}, "
           f"{measured / gravity:.3g} times the {gravity_what} {_num(gravity)} m/s^2; {fit}")
    return Finding("accel-units", "failed", record, msg)


# -- gyro ------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Motion:
    """A moving section: its commanded and integrated rotation vectors, rad."""

    name: str
    commanded: np.ndarray
    integrated: np.ndarray


def motions(gyro: np.ndarray, dt: float, rows: dict, schedule) -> list[Motion]:
    """The turn and rotation sections of ``schedule`` found in the recording, turning at
    least :data:`MIN_TURN_RAD`: the commanded rotation vector (a turn's known angle, or
    rate x the recorded dwell) and the gyro's rate integrated over the section."""
    out = []
    for p in schedule.positions:
        r = rows.get(p.name)
        if p.kind == "static" or r is None or len(r) < 2:
            continue
        c = np.asarray(p.turn if p.kind == "turn" else p.rate * len(r) * dt, dtype=float)
        if np.linalg.norm(c) >= MIN_TURN_RAD:
            out.append(Motion(p.name, c, gyro[r].sum(axis=0) * dt))
    return out


def check_gyro(gyro: np.ndarray, moving: list[Motion],
               static_rows: list[np.ndarray], declared: Declared | None) -> Finding:
    """The gyro's magnitude must fit the schedule (or, without motion, a bias ceiling; or,
    without a schedule, a range ceiling). ``gyro`` is (N, 3) rad/s as declared."""
    if declared is None:
        return Finding("gyro-units", "not applicable",
                       {"reason": "raw gyro outputs (no unit to check)"})
    if moving:
        ratios = np.array([np.linalg.norm(m.integrated) / np.linalg.norm(m.commanded)
                           for m in moving])
        k = int(np.argsort(ratios)[len(ratios) // 2])         # the section at the median
        ratio = float(np.median(ratios))
        lo, hi = TURN_BAND
        record = {"measured": ratio, "unit": "-", "band": [lo, hi],
                  "what": "median over the moving sections of |integrated gyro| / "
                          "|commanded rotation|",
                  "sections": {m.name: {"commanded_deg": math.degrees(np.linalg.norm(m.commanded)),
                                        "integrated_deg": math.degrees(np.linalg.norm(m.integrated))}
                               for m in moving}}
        if lo <= ratio <= hi:
            return Finding("gyro-units", "passed", record)
        m = moving[k]
        got = math.degrees(np.linalg.norm(m.integrated))
        want = math.degrees(np.linalg.norm(m.commanded))
        fit = _fit(declared, got, lambda v: lo * want <= v <= hi * want, _log_dist(want),
                   "deg")
        msg = (f"the gyro integrates {_num(got)} deg over section {m.name!r} where "
               f"the schedule turns {_num(want)} deg ({ratio:.3g} times, median of "
               f"{len(moving)} moving section(s)) with {declared.says()}; {fit}")
        return Finding("gyro-units", "failed", record, msg)
    if static_rows:
        reading = float(np.median([np.linalg.norm(gyro[r].mean(axis=0)) for r in static_rows]))
        ceiling, what = GYRO_BIAS_CEILING_RAD_S, "median over the static holds of |mean rate|"
        beyond = "the largest zero-rate offset of any gyro"
    else:
        reading = float(np.percentile(np.linalg.norm(gyro, axis=1), 99.9))
        ceiling = GYRO_RANGE_CEILING_RAD_S
        what = "99.9th percentile of |rate|; no schedule hold or turn to compare with"
        beyond = "the widest gyro range"
    record = {"measured": reading, "unit": "rad/s", "what": what, "ceiling": ceiling}
    if reading <= ceiling:
        return Finding("gyro-units", "passed", record)
    # the largest reading under the ceiling: the smallest change of unit that fits
    fit = _fit(declared, reading, lambda v: v <= ceiling, lambda v: -v, "rad/s")
    msg = (f"the gyro reads {_num(reading)} rad/s ({what}) with {declared.says()}, "
           f"above {_num(ceiling)} rad/s ({math.degrees(ceiling):g} deg/s, {beyond}); {fit}")
    return Finding("gyro-units", "failed", record, msg)


def check_direction(moving: list[Motion]) -> Finding:
    """No moving section may turn against the schedule's rotation, nor any axis against
    its commanded component in most of the sections where that component is significant."""
    if not moving:
        return Finding("rotation-direction", "not applicable",
                       {"reason": "no turn or rotation section in the schedule and recording"})
    cos = [float(m.integrated @ m.commanded / (np.linalg.norm(m.integrated)
                                               * np.linalg.norm(m.commanded) or 1.0))
           for m in moving]
    against = [m for m, c in zip(moving, cos) if c < 0]
    axes = []
    for j in range(3):
        sig = [m for m in moving
               if abs(m.commanded[j]) >= AXIS_SHARE * np.linalg.norm(m.commanded)]
        rev = [m for m in sig if m.integrated[j] * m.commanded[j] < 0]
        if sig and 2 * len(rev) > len(sig):
            axes.append((j, rev, len(sig)))
    record = {"measured": min(cos), "unit": "-",
              "what": "smallest cosine between an integrated and a commanded rotation vector",
              "sections_reversed": [m.name for m in against],
              "axes_reversed": [f"gyro_{_XYZ[j]}" for j, _, _ in axes]}
    if not against and not axes:
        return Finding("rotation-direction", "passed", record)
    names = ", ".join(f"gyro_{_XYZ[j]}" for j, _, _ in axes) or "an axis"
    cause = f"rotation direction reversed in the schedule, or the sign of {names}"
    if against:
        m = against[0]
        u = m.commanded / np.linalg.norm(m.commanded)
        u = u if u[np.argmax(np.abs(u))] > 0 else -u    # about +x rather than -x
        about = _axis_text(u)
        msg = (f"the schedule turns {math.degrees(m.commanded @ u):+.4g} "
               f"deg about {about} in section {m.name!r} but the gyro integrates "
               f"{math.degrees(m.integrated @ u):+.4g} deg ({len(against)} of {len(moving)} "
               f"moving section(s) reversed): {cause}")
    else:
        j, rev, n_sig = axes[0]
        m = rev[0]
        msg = (f"the schedule turns {math.degrees(m.commanded[j]):+.4g} deg about "
               f"{_XYZ[j]} in section {m.name!r} but the gyro integrates "
               f"{math.degrees(m.integrated[j]):+.4g} deg about {_XYZ[j]} (reversed in "
               f"{len(rev)} of {n_sig} section(s) turning about {_XYZ[j]}): {cause}")
    return Finding("rotation-direction", "failed", record, msg)


def _axis_text(u: np.ndarray) -> str:
    j = int(np.argmax(np.abs(u)))
    if abs(abs(u[j]) - 1.0) < 1e-9:
        return ("+" if u[j] > 0 else "-") + _XYZ[j]
    return "[" + ", ".join(f"{v:+.3f}" for v in u) + "]"

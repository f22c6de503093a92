"""The ``gravity-turns`` check: does the gyro, integrated over the declared time base,
turn the body the way the accelerometers saw gravity turn between two static holds?

Evidence. Between two holds A and B the accelerometers measure gravity in body axes, f_A
and f_B (unit vectors; units, scale and time play no part in a direction). The gyro,
its rest rate (the mean of the two holds' rates: bias and Earth rate) removed, integrated
sample by sample over the rows from the end of A to the start of B with the declared
sample interval, gives the rotation R from the body at B to the body at A, so that
f_A = R f_B. The integrated angle is the sum of ``rate x dt``: it is wrong by the factor
of a wrong time unit (ms read as s: x1000), a wrong gyro unit (rad/s read as deg/s: /57.3),
increments read as rates (x the sample interval), and a pair of gyro axes swapped turns
gravity about the wrong axis. None of these moves the accelerometers' directions, so the
test holds whatever rate the stamps claim — unlike the noise (white at rest at any rate)
or the sample-rate band (a 2 kHz record with ms stamps read as s gives 2 Hz, inside it).

Rule. The holds are a labelled schedule's static sections, else the static intervals of
the product's detector (:mod:`sinscli.statics`) with its windows counted in samples, not
seconds (the declared rate is what is in question): windows of ``max(8, N / 3000)``
samples, intervals of at least three windows. Of consecutive holds whose gravity
directions differ by at least :data:`MIN_TILT_DEG` (30°: a residual bias of 1 °/s over a
5 s move, 5°, stays well under it) and with a motion recorded between them (the gyro's
mean square there, rest rate removed, above :data:`MOTION_RATIO` times the holds' noise
variance: a ratio, free of units and time base; a record with its transitions cut out
shows none), the figure is the median over the pairs of
``angle(f_A, R f_B) / angle(f_A, f_B)`` — 0 when the gyro explains the tilt exactly, about
1 or more when it does not. It must be at most :data:`MAX_MISS` (0.5) over at least
:data:`MIN_PAIRS` (2) pairs; fewer pairs: not applicable (a static record, or one turned
about the vertical only, shows nothing here — its time and gyro units go unchecked by this
test, and the report says so). On failure the message names the assumptions (sample
interval and what gave it, the gyro unit) and the alternatives that fit (median at most
:data:`FIT_MISS`): another time unit, another gyro unit (including increments), or a
permutation of the gyro axes.
"""

from __future__ import annotations

import math

import numpy as np

from sinscli.plausibility.base import Declared, Finding

#: two holds take part when their gravity directions differ by at least this, deg
MIN_TILT_DEG = 30.0
#: median miss (angle between predicted and measured gravity over the tilt) accepted
MAX_MISS = 0.5
#: an alternative is named when its median miss is at most this
FIT_MISS = 0.2
#: a motion was recorded between two holds when the gyro's mean square there (rest rate
#: removed) exceeds this many times the holds' noise variance
MOTION_RATIO = 10.0
#: fewest pairs of holds the check needs
MIN_PAIRS = 2
#: at most this many pairs are used (the first ones)
MAX_PAIRS = 40

_XYZ = "xyz"


def rotation(phi: np.ndarray) -> np.ndarray:
    """The rotation matrix of the ordered product of the rotation-vector increments ``phi``
    (M, 3), rad: ``v_first = R v_last`` (a pairwise tree product, O(M))."""
    from sinscli.attitude import dcm_from_quat, quat_from_rotvec, quat_multiply

    if len(phi) == 0:
        return np.eye(3)
    q = quat_from_rotvec(phi)
    while len(q) > 1:
        if len(q) % 2:
            q = np.vstack([q, [1.0, 0.0, 0.0, 0.0]])
        q = quat_multiply(q[0::2], q[1::2])
        q /= np.linalg.norm(q, axis=1)[:, None]
    return dcm_from_quat(q[0])


def _angle(u: np.ndarray, v: np.ndarray) -> float:
    return math.atan2(np.linalg.norm(np.cross(u, v)), float(u @ v))


def detected_holds(gyro: np.ndarray, accel: np.ndarray) -> list[tuple[int, int]]:
    """Static intervals found with windows counted in samples (module docstring)."""
    from sinscli.statics import StaticDetector
    from sinscli.static_intervals import static_intervals

    n = len(gyro)
    w = max(8, n // 3000)
    det = StaticDetector(window_s=float(w), min_duration_s=float(3 * w), min_window_samples=8)
    try:
        return static_intervals(gyro, accel, 1.0, det)
    except Exception:                                      # too short a record to judge
        return []


def moved(gyro: np.ndarray, a: tuple[int, int], b: tuple[int, int]) -> bool:
    """Was a motion recorded between holds ``a`` and ``b``? The mean square of the gyro
    less the rest rate over the rows between them must exceed :data:`MOTION_RATIO` times
    the holds' noise variance on some axis (a ratio: any unit, any time base)."""
    if b[0] <= a[1]:
        return False
    ga, gb = gyro[a[0]:a[1]], gyro[b[0]:b[1]]
    rest = 0.5 * (ga.mean(axis=0) + gb.mean(axis=0))
    noise = 0.5 * (ga.var(axis=0) + gb.var(axis=0))
    power = ((gyro[a[1]:b[0]] - rest) ** 2).mean(axis=0)
    return bool(np.any(power > MOTION_RATIO * np.maximum(noise, 1e-300)))


def pairs(accel: np.ndarray, holds: list[tuple[int, int]], gyro: np.ndarray):
    """Consecutive holds whose gravity directions differ by at least :data:`MIN_TILT_DEG`,
    with a motion recorded between them (:func:`moved`; a record with the transitions cut
    out shows none): ``(a, b, f_a, f_b, tilt)`` with a, b the (start, stop) rows."""
    out = []
    holds = sorted(holds)
    for a, b in zip(holds, holds[1:]):
        fa, fb = accel[a[0]:a[1]].mean(axis=0), accel[b[0]:b[1]].mean(axis=0)
        na, nb = np.linalg.norm(fa), np.linalg.norm(fb)
        if not (na > 0 and nb > 0) or not moved(gyro, a, b):
            continue
        fa, fb = fa / na, fb / nb
        tilt = _angle(fa, fb)
        if math.degrees(tilt) >= MIN_TILT_DEG:
            out.append((a, b, fa, fb, tilt))
        if len(out) >= MAX_PAIRS:
            break
    return out


def misses(gyro: np.ndarray, dt: float, found) -> np.ndarray:
    """Per pair: angle between the measured and the gyro-predicted gravity over the tilt."""
    out = []
    for a, b, fa, fb, tilt in found:
        rest = 0.5 * (gyro[a[0]:a[1]].mean(axis=0) + gyro[b[0]:b[1]].mean(axis=0))
        r = rotation((gyro[a[1]:b[0]] - rest) * dt)
        out.append(_angle(fa, r @ fb) / tilt)
    return np.asarray(out)


def _permutations():
    import itertools

    for p in itertools.permutations(range(3)):
        if p != (0, 1, 2):
            yield p


def check_gravity_turns(gyro: np.ndarray, accel: np.ndarray | None, dt: float,
                        gyro_unit: Declared | None, time: Declared | None, rate_key: str,
                        holds: list[tuple[int, int]] | None = None,
                        hold_source: str = "labelled static sections") -> Finding:
    """The ``gravity-turns`` check (module docstring).

    Parameters
    ----------
    gyro : (N, 3) rad/s as declared (increments already divided by ``dt``)
    accel : (N, 3) specific force in any unit, or None
    dt : the declared sample interval, s; ``rate_key`` what gave it, ``time`` the time
        column's declared unit (None when the rate was given)
    gyro_unit : the gyro's declared unit (None: raw, not checked)
    holds : (start, stop) rows of the static holds, or None for the detector
    """
    name = "gravity-turns"
    if accel is None:
        return Finding(name, "not applicable", {"reason": "no accelerometer columns"})
    if gyro_unit is None:
        return Finding(name, "not applicable", {"reason": "raw gyro outputs (no unit to check)"})
    if holds is None or len(holds) < 2:
        holds, hold_source = detected_holds(gyro, accel), "detected static intervals"
    found = pairs(accel, holds, gyro)
    if len(found) < MIN_PAIRS:
        return Finding(name, "not applicable", {
            "reason": f"{len(found)} pair(s) of consecutive {hold_source} tilted by at least "
                      f"{MIN_TILT_DEG:g} deg from each other with a motion recorded between them (at least {MIN_PAIRS} needed): "
                      "the time and gyro units are not checked against the turns"})
    miss = misses(gyro, dt, found)
    median = float(np.median(miss))
    record = {"measured": median, "unit": "-", "max": MAX_MISS, "pairs": len(found),
              "holds": hold_source,
              "what": "median over pairs of holds of angle(measured gravity, gyro-predicted "
                      "gravity) / tilt between the holds"}
    if median <= MAX_MISS:
        return Finding(name, "passed", record)
    k = int(np.argsort(miss)[len(miss) // 2])
    a, b, fa, fb, tilt = found[k]
    fits = []
    # another time unit or gyro unit scales every integrated angle by one factor
    scales = {}
    if time is not None:
        for u, f in time.factors.items():
            if u != time.unit:
                s = f / time.factors[time.unit]
                scales.setdefault(s, []).append(
                    f"{time.key} {u!r} (sample interval {dt * s:.4g} s, {1 / (dt * s):.4g} Hz)")
    for u, f in gyro_unit.factors.items():
        if u != gyro_unit.unit:
            s = f / gyro_unit.factors[gyro_unit.unit]
            scales.setdefault(s, []).append(f"{gyro_unit.key} {u!r}")
    for s, what in scales.items():
        m = float(np.median(misses(gyro * s, dt, found)))
        if m <= FIT_MISS:
            fits.append((m, " or ".join(what) + f" (median {m:.2g})"))
    for p in _permutations():
        m = float(np.median(misses(gyro[:, list(p)], dt, found)))
        if m <= FIT_MISS:
            cols = ", ".join(f"gyro_{_XYZ[j]}" for j in p)
            fits.append((m, f"the gyro axes in the order {cols} (median {m:.2g})"))
    fits.sort()
    declared = (f"the sample interval {dt:.4g} s ({1 / dt:.4g} Hz, from the {rate_key}"
                + (f", {time.says()}" if time is not None else "") + f") and {gyro_unit.says()}")
    fit = ("; " + " or ".join(f for _, f in fits) + " would fit" if fits else
           "; no other time unit, gyro unit or order of the gyro axes fits: check the columns")
    msg = (f"the gyro does not turn gravity the way the accelerometers saw it turn between "
           f"{hold_source}: rows {a[0]}-{a[1] - 1} and {b[0]}-{b[1] - 1} tilt by "
           f"{math.degrees(tilt):.3g} deg, and the gyro integrated with {declared} "
           f"predicts gravity {math.degrees(miss[k] * tilt):.3g} deg from where it was "
           f"measured (median miss {median:.2g} of the tilt over {len(found)} pair(s), at "
           f"most {MAX_MISS:g} accepted){fit}")
    record["rows"] = [[int(a[0]), int(a[1])], [int(b[0]), int(b[1])]]
    return Finding(name, "failed", record, msg)


# -- the Earth's rate over static holds -------------------------------------------------------

#: the fitted Earth-rate scale must lie within this band
EARTH_BAND = (0.5, 2.0)
#: the check applies when the scale's standard error (from the holds' noise) is at most this
EARTH_MAX_SE = 0.1


def check_earth_rate(gyro: np.ndarray, static_rows: dict, schedule,
                     gyro_unit: Declared | None) -> Finding:
    """The ``earth-rate`` check: over a schedule's static holds in different attitudes the
    gyro's mean rate changes as the Earth's rate projected on the IMU axes does.

    Rule. With ``w_p = C_p^T W_ie`` the Earth's rate in the IMU axes of static position
    ``p`` (the schedule's attitude and site latitude) and ``m_p`` the hold's mean rate,
    fit ``m_p = b + s w_p`` (a common bias ``b``, one scale ``s``) by least squares: the
    bias cancels, and ``s`` is 1 for a gyro in the declared unit (rad/s read as deg/s gives
    1/57.3). Its standard error is taken from the holds' noise (per-sample σ over the root
    of the samples: white noise only). The check applies only when that error is at most
    :data:`EARTH_MAX_SE` (a gyro that sees the Earth's rate: navigation or tactical grade;
    a consumer MEMS gyro's 60 s hold mean scatters by degrees per hour, comparable with
    the 15 °/h it would have to resolve, so its unit stays unchecked here) and the schedule
    says the Earth's rate is known there (``site.earth_rate``: a placeholder latitude is
    not evidence); then ``s`` must lie within :data:`EARTH_BAND`.
    """
    name = "earth-rate"
    if gyro_unit is None:
        return Finding(name, "not applicable", {"reason": "raw gyro outputs (no unit to check)"})
    if schedule is None or not schedule.spec.site.earth_rate:
        return Finding(name, "not applicable", {
            "reason": "no schedule, or its site leaves the Earth's rate out (site.earth_rate)"})
    pos = [p for p in schedule.positions if p.kind == "static" and p.name in static_rows
           and len(static_rows[p.name]) >= 2]
    if len(pos) < 2:
        return Finding(name, "not applicable", {"reason": "fewer than 2 static holds"})
    w = np.stack([p.c0.T @ schedule.w_ie_ref for p in pos])            # (P, 3)
    m = np.stack([gyro[static_rows[p.name]].mean(axis=0) for p in pos])
    var = np.stack([gyro[static_rows[p.name]].var(axis=0) / len(static_rows[p.name])
                    for p in pos])
    wc = w - w.mean(axis=0)
    den = float((wc ** 2).sum())
    if den <= 0:
        return Finding(name, "not applicable",
                       {"reason": "the holds see the same Earth's rate (no change of attitude)"})
    s = float((wc * (m - m.mean(axis=0))).sum() / den)
    se = float(np.sqrt((wc ** 2 * var).sum()) / den)
    record = {"measured": s, "unit": "-", "standard_error": se, "band": list(EARTH_BAND),
              "holds": len(pos),
              "what": "scale of the Earth's rate in the holds' mean gyro rates (bias removed)"}
    if se > EARTH_MAX_SE:
        return Finding(name, "not applicable", {**record, "reason": (
            f"the holds' noise leaves the Earth-rate scale uncertain by {se:.3g} (at most "
            f"{EARTH_MAX_SE:g} needed): this gyro's unit is not checked against the Earth's "
            "rate")})
    lo, hi = EARTH_BAND
    if lo <= s <= hi:
        return Finding(name, "passed", record)
    scaled = {u: s * f / gyro_unit.factors[gyro_unit.unit]
              for u, f in gyro_unit.factors.items() if u != gyro_unit.unit}
    kind = gyro_unit.kinds.get(gyro_unit.unit)
    # of the units that fit, one of the declared kind (rate or increment), nearest 1
    fits = sorted((u for u, v in scaled.items() if lo <= v <= hi),
                  key=lambda u: (gyro_unit.kinds.get(u) != kind, abs(math.log(scaled[u]))))
    fit = (f"; {gyro_unit.key} {fits[0]!r} would give {scaled[fits[0]]:.3g}" if fits
           else "; no other gyro unit fits: check the columns and the schedule's site")
    lat = math.degrees(schedule.spec.site.latitude)
    msg = (f"the mean gyro rates of {len(pos)} static holds change {s:.3g} times as much as "
           f"the Earth's rate projected on the IMU axes (± {se:.2g}; latitude {lat:.4g} deg and "
           f"the holds' attitudes from the schedule) with {gyro_unit.says()}, outside "
           f"{lo:g} ... {hi:g}{fit}")
    return Finding(name, "failed", record, msg)


# -- the schedule's durations ---------------------------------------------------------------

#: median (recorded duration / the schedule's) of the sections accepted: hand-held holds
#: last 0.67 ... 1.2 times their nominal 6 s in the real Ferraris session; a sample rate
#: or time unit off by 10 or 1000 moves them out
DURATION_BAND = (1.0 / 3.0, 3.0)


def check_durations(rows: dict, schedule, dt: float, rate_key: str,
                    time: Declared | None) -> Finding:
    """The ``hold-durations`` check: a schedule's sections, as labelled in the recording,
    must last about as long as the schedule says. The figure is the median over the
    located positions with a ``duration_s`` of ``rows x dt / duration_s``; it must lie in
    :data:`DURATION_BAND`. Evidence for the declared rate that needs no motion at all (a
    six-position session whose moves were not recorded): a rate off by 10 (100 Hz data
    declared 1 kHz) or a time unit off by 1000 moves every hold by that factor."""
    name = "hold-durations"
    if schedule is None:
        return Finding(name, "not applicable", {"reason": "no schedule"})
    found = [(p.name, len(rows[p.name]), float(p.duration_s)) for p in schedule.positions
             if p.name in rows and p.duration_s and p.duration_s > 0]
    if not found:
        return Finding(name, "not applicable",
                       {"reason": "no labelled section with a duration in the schedule"})
    ratios = np.array([n * dt / d for _, n, d in found])
    median = float(np.median(ratios))
    lo, hi = DURATION_BAND
    record = {"measured": median, "unit": "-", "band": [lo, hi], "sections": len(found),
              "what": "median over the labelled sections of recorded / scheduled duration"}
    if lo <= median <= hi:
        return Finding(name, "passed", record)
    k = int(np.argsort(ratios)[len(ratios) // 2])
    sec, n, d = found[k]
    fit = f"; a sample rate of {median / dt:.4g} Hz would fit"
    if time is not None:
        alts = [u for u, f in time.factors.items() if u != time.unit
                and lo <= median * f / time.factors[time.unit] <= hi]
        if alts:
            fit = f"; {time.key} {alts[0]!r} would fit"
    msg = (f"the schedule's sections last {median:.3g} times their scheduled durations in the "
           f"recording (median of {len(found)}; section {sec!r}: {n} samples = {n * dt:.4g} s "
           f"at {1 / dt:.6g} Hz from the {rate_key}"
           + (f", {time.says()}" if time is not None else "")
           + f", where the schedule holds it {d:g} s){fit}")
    return Finding(name, "failed", record, msg)

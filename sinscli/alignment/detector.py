"""Static windows for `align`: the product's one detector (:mod:`sinscli.statics`) on the
record, the figures of a window, and their check.

The noise floor is measured on the whole record (the quietest tenth of its half-second
blocks, :func:`sinscli.statics.noise_floor`), the record is cut at gaps in its stamps,
and the runs of static samples of at least ``min_duration_s`` whose mean specific force is
normal gravity (within ``gravity_tolerance``: the units, and no constant acceleration)
are the candidates. A given window — and ``integrate --bias-window`` — is checked by
:func:`sinscli.statics.is_static` with the same floor: a window the detector finds is
never refused by the check.
"""

from __future__ import annotations

import numpy as np

from sinscli.alignment.config import DetectorConfig
from sinscli.errors import SinsError

#: figure -> (its name in a message, the config key of its threshold)
FIGURES = {"gyro_rate_deviation_sigma": ("gyro rate", "rate_factor"),
           "gyro_variance_ratio": ("gyro variance", "factor"),
           "accel_variance_ratio": ("accel variance", "factor"),
           "tilt_rad": ("tilt", "tilt_threshold_deg")}


class AlignmentError(SinsError):
    """The alignment cannot be done as asked (a window that moves, too short, a pole…)."""


def gaps(t: np.ndarray, dt: float) -> np.ndarray:
    """Indices ``i`` where the stamps jump, ``t[i + 1] - t[i] > 1.5 dt`` (no samples in
    between: a calibration session between positions, a dropped stretch)."""
    return np.flatnonzero(np.diff(t) > 1.5 * dt)


def record_floor(gyro, accel, fs, det: DetectorConfig, where: str = "record"):
    """The record's noise floor (:class:`sinscli.statics.NoiseFloor`), checked by
    :func:`check_floor`."""
    from sinscli.statics import noise_floor

    floor = noise_floor(gyro, accel, fs, detector=det.static_detector(), where=where)
    check_floor(floor, det, where)
    return floor


def check_floor(floor, det: DetectorConfig, where: str) -> None:
    """Refuse a record whose quietest stretches are noisier than a sensor at rest: it has
    no rest (a record moving throughout would else be judged against its own motion)."""
    for name, var, cap, unit, k in (("gyro", floor.gyro_var, det.gyro_noise_max, "°/s",
                                     180 / np.pi),
                                    ("accel", floor.accel_var, det.accel_noise_max, "m/s²", 1.0)):
        if var is None:
            continue
        sigma = np.sqrt(var)
        j = int(np.argmax(sigma))
        if sigma[j] > cap:
            key = f"{name}_noise_max" + ("_deg_s" if name == "gyro" else "")
            raise AlignmentError(f"{where}: no rest found: even the quietest tenth of the "
                                 f"record has a {name} scatter of {sigma[j] * k:.4g} {unit} "
                                 f"(1σ per sample, axis {'xyz'[j]}), above a sensor's noise "
                                 f"at rest, {cap * k:.4g} {unit} (key 'detector.{key}')")


def window_figures(gyro, accel, t, fs, det: DetectorConfig, gravity: float | None,
                   floor, offset: int = 0) -> dict:
    """The static figures of a window (rows of the arrays given, their stamps ``t``)
    against ``floor``: each ``{"value", "limit", "ok", "at_s"}`` and, with ``gravity``
    (m/s²), the gravity figure."""
    from sinscli.static_intervals import is_static

    _, figs = is_static(gyro, accel, fs, slice(0, len(gyro)), det.static_detector(), floor)
    out = {}
    for name in FIGURES:
        f = figs.get(name)
        if f is not None:
            out[name] = {"value": f["value"], "limit": f["limit"], "ok": f["ok"],
                         "at_s": float(t[min(f["row"], len(t) - 1)])}
    out["window_samples"] = w = figs["window_samples"]
    if accel is not None:
        a = np.asarray(accel, float)
        k = max(len(a) // w, 1)
        sub = a[:k * w].reshape(k, -1, 3).mean(axis=1) if k > 1 else a.mean(axis=0)[None]
        m = a.mean(axis=0)
        tilt = np.arctan2(np.linalg.norm(np.cross(sub, m), axis=1), sub @ m)
        i = int(np.argmax(tilt))
        out["tilt_rad"] = {"value": float(tilt[i]), "limit": det.tilt_threshold,
                           "ok": bool(tilt[i] <= det.tilt_threshold),
                           "at_s": float(t[min(i * w, len(t) - 1)])}
    if gravity is not None and accel is not None:
        norm = float(np.linalg.norm(np.asarray(accel).mean(axis=0)))
        out["gravity"] = {"specific_force_norm_m_s2": norm, "normal_gravity_m_s2": gravity,
                          "relative_difference": abs(norm - gravity) / gravity}
    return out


def check_static(figures: dict, det: DetectorConfig, where: str, floor=None) -> None:
    """Refuse a window whose figures exceed the thresholds (one line: figure, time,
    threshold and the config key)."""
    for name, (label, key) in FIGURES.items():
        f = figures.get(name)
        if f is None or f["ok"]:
            continue
        if name == "tilt_rad":
            raise AlignmentError(f"{where} is not static: tilt {np.degrees(f['value']):.4g}° of "
                                 f"the sub-window at {f['at_s']:.6g} s from the window's mean "
                                 f"specific force, above the threshold "
                                 f"{np.degrees(f['limit']):.4g}° (key 'detector.{key}')")
        unit = "noise σ" if name.startswith("gyro_rate") else "× the noise variance"
        raise AlignmentError(f"{where} is not static: {label} {f['value']:.4g} {unit} in the "
                             f"window at {f['at_s']:.6g} s, above the threshold "
                             f"{f['limit']:.4g} (key 'detector.{key}'; the noise measured on "
                             "the record's quietest stretches)")
    grav = figures.get("gravity")
    if grav is not None and grav["relative_difference"] > det.gravity_tolerance:
        raise AlignmentError(f"{where}: mean |specific force| {grav['specific_force_norm_m_s2']:.5g}"
                             f" m/s² differs from normal gravity {grav['normal_gravity_m_s2']:.5g}"
                             f" m/s² by {100 * grav['relative_difference']:.3g} %, above "
                             f"{100 * det.gravity_tolerance:.3g} % (key "
                             "'detector.gravity_tolerance'): not at rest, or accelerometers "
                             "not in m/s²")


def detect_static(gyro, accel, t, fs, det: DetectorConfig, gravity: float, floor,
                  where: str = "record") -> tuple[slice, dict]:
    """The static window the detector picks, and what it found.

    The static intervals of :func:`sinscli.statics.static_intervals` (never across a gap
    in the stamps) that pass :func:`check_static` (gravity, tilt; the detector's own
    figures pass by construction) are the candidates; of them the first (or the longest,
    ``choose``) is taken.

    Returns
    -------
    rows : slice of the samples of the window.
    found : ``{"candidates": [[t_start_s, t_end_s], ...], "static_fraction": …}``.

    Raises
    ------
    AlignmentError
        No window qualifies: names the longest static stretch and why it is rejected.
    """
    from sinscli.static_intervals import static_intervals

    sdet = det.static_detector()
    good, rejected, quiet = [], [], 0
    pieces = np.concatenate([[0], gaps(t, 1.0 / fs) + 1, [len(t)]])
    for p0, p1 in zip(pieces[:-1], pieces[1:]):
        if p1 - p0 < 2:
            continue
        for a, b in static_intervals(gyro[p0:p1], accel[p0:p1], fs, sdet, floor):
            a, b = p0 + a, p0 + b
            quiet += b - a
            figs = window_figures(gyro[a:b], accel[a:b], t[a:b], fs, det, gravity, floor)
            try:
                check_static(figs, det, "window")
            except AlignmentError as exc:
                rejected.append((a, b, str(exc)))
                continue
            good.append((a, b))
    found = {"candidates": [[float(t[a]), float(t[b - 1])] for a, b in good],
             "static_fraction": quiet / len(t) if len(t) else 0.0}
    if not good:
        if rejected:
            a, b, why = max(rejected, key=lambda r: r[1] - r[0])
            longest = (f"the longest static stretch, {t[a]:.6g}–{t[b - 1]:.6g} s "
                       f"({(b - a) / fs:.3g} s), is rejected: {why}")
        else:
            longest = (f"no stretch is static for {det.min_duration_s:g} s against the "
                       f"noise measured on the record's quietest tenth (factor "
                       f"{det.factor:g}, rate factor {det.rate_factor})")
        raise AlignmentError(f"{where}: no static window of at least {det.min_duration_s:g} s "
                             f"found; {longest} (give <<window>> T0:T1, or change the "
                             "'detector' keys)")
    a, b = max(good, key=lambda r: r[1] - r[0]) if det.choose == "longest" else good[0]
    return slice(int(a), int(b)), found


def window_rows(t, window, where) -> slice:
    """The rows of stamps ``t`` (s) inside ``window = (t0, t1)`` s; AlignmentError naming
    ``where`` when it reaches outside the record (by more than a sample) or holds < 2."""
    t0, t1 = window
    tol = 1e-9 * max(1.0, abs(t0), abs(t1))
    idx = np.flatnonzero((t >= t0 - tol) & (t <= t1 + tol))
    step = float(t[1] - t[0]) if len(t) > 1 else 0.0
    if len(t) and (t0 < t[0] - tol - step or t1 > t[-1] + tol + step):   # a sample's width
        how = "reaches outside" if len(idx) else "lies outside"
        raise AlignmentError(f"{where}: window {t0:g}:{t1:g} s {how} the record (time stamps "
                             f"{t[0]:g} to {t[-1]:g} s); give a window within them")
    if len(idx) < 2:
        raise AlignmentError(f"{where}: window {t0:g}:{t1:g} s holds {len(idx)} sample(s) "
                             f"(the record's time stamps run from {t[0]:g} to {t[-1]:g} s)")
    return slice(int(idx[0]), int(idx[-1]) + 1)

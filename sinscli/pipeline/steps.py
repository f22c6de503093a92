"""Steps of the integration pipeline resolved before the first pass
(:mod:`sinscli.pipeline.run`): the initial attitude, the reference frame's rate, the gyro
bias to remove, and whether rates are converted for the method.
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable

import numpy as np

from sinscli.errors import SinsError


def initial_attitude(spec, conv: str, mount: np.ndarray, t_start: float, h: float,
                     truth: Callable[[], np.ndarray], row: int, record_meta: dict | None = None):
    """(IMU initial DCM or None for the reference, source label, alignment or None).

    ``truth()`` gives the record's true attitude at the start (asked only for
    ``--initial truth``); ``row`` is the first row integrated; ``record_meta`` the
    record's metadata (for ``continue_from``).
    """
    from sinscli.pipeline.initial import alignment_attitude, given_attitude

    if spec.alignment is not None:
        a = alignment_attitude(spec.alignment, conv, t_start, h)
        return a.dcm, (f"alignment {alignment_name(spec)} (window {a.window.t_start_s:g}–"
                       f"{a.window.t_end_s:g} s, heading {a.heading})"), a
    if spec.continue_from is not None:
        from sinscli.pipeline.carry import carried_attitude

        c, source = carried_attitude(spec.continue_from, conv, t_start, record_meta)
        return c @ mount.T, source, None
    if any(v is not None for v in (spec.initial_euler_deg, spec.initial_quaternion,
                                   spec.initial_dcm)):
        c, source = given_attitude(conv, spec.initial_euler_deg, spec.initial_quaternion,
                                   spec.initial_dcm)
        return c @ mount.T, source, None
    if spec.initial == "truth":
        return truth(), \
            "truth (metadata 'truth_initial_q' of the record)" if row == 0 else \
            "truth (the record's truth at the start)", None
    if spec.initial == "reference":
        return None, "reference", None
    if spec.initial == "level":
        return np.eye(3), "level, zero yaw (--initial level)", None
    return np.eye(3), ("level, zero yaw (the default; --initial truth or --initial-euler-deg "
                       "to change)"), None


def alignment_name(spec) -> str:
    """The alignment as messages and metadata name it: its file, or "alignment (in
    memory)" for one given as an object that was never saved."""
    a = spec.alignment
    if isinstance(a, (str, Path)):
        return str(a)
    return str(a.path) if getattr(a, "path", None) is not None else "alignment (in memory)"


def frame_of(spec, alignment, conv: str):
    """(latitude deg or None, the reference frame's rate (3,) rad/s or None): the Earth's
    rate in reference axes with ``--earth-rate``, at the latitude given or the alignment's."""
    lat = spec.latitude_deg
    if alignment is not None:
        al_lat = float(np.degrees(alignment.latitude))
        if lat is not None and abs(lat - al_lat) > 1e-6:
            raise SinsError(f"but {alignment_name(spec)} was made at latitude {al_lat:.9g}°: give "
                            "one latitude (or none: the alignment's)", option="latitude_deg",
                            value=f"{lat:g}")
        if spec.earth_rate and lat is None:
            lat = al_lat
    frame_rate = None
    if spec.earth_rate:
        from sinscli.earth import earth_rate_reference

        if alignment is not None and not alignment.heading_known:
            raise SinsError("the alignment's heading is unknown, so the direction of the "
                            "Earth's horizontal rate is too: integrate relative to inertial "
                            "space (no <<earth_rate>>), or align with <<heading_deg>>",
                            file=alignment_name(spec))
        frame_rate = earth_rate_reference(np.radians(lat), conv)
    return lat, frame_rate


def gyro_bias(spec, alignment, window_data: Callable, h: float):
    """(bias rad/s (3,), info or None); info['needs_attitude'] when the Earth's rate must
    come out of a window's mean with the attitude integrated there.

    ``window_data(option, (t0, t1))`` gives the window's (rates (n, 3) rad/s, specific
    force (n, 3) m/s² or None, stamps (n,) s, rows slice), refusing a window outside the
    record.
    """
    from sinscli.pipeline.bias import alignment_bias, check_window_static, window_bias

    if spec.alignment_bias:
        b, note = alignment_bias(alignment, alignment_name(spec))
        return b, {"source": f"alignment {alignment_name(spec)}", "note": note,
                   "bias_rad_s": b.tolist(), "needs_attitude": False}
    if spec.bias_window is None:
        if spec.continue_from is not None:
            from sinscli.pipeline.carry import carried_bias

            carried = carried_bias(spec.continue_from)
            if carried is not None:
                return carried
        return np.zeros(3), None
    rate, accel, t, s = window_data("bias_window", spec.bias_window)
    from sinscli.earth import normal_gravity

    g = float(normal_gravity(np.radians(spec.latitude_deg or 45.0)))
    floor = getattr(window_data, "floor", None)
    figures = check_window_static(rate, accel, t, 1.0 / h, "bias_window", g,
                                  spec.bias_window, floor() if floor is not None else None)
    b, note = window_bias(rate, None, None)
    return b, {"source": f"--bias-window {spec.bias_window[0]:g}:{spec.bias_window[1]:g} s",
               "note": note, "bias_rad_s": b.tolist(), "window_rows": [s.start, s.stop],
               "static_figures": figures, "needs_attitude": bool(spec.earth_rate)}


def converts(spec, m, kind: str) -> bool:
    """Whether rate samples are turned into increments for method ``m`` (gyro data of
    ``kind``); SinsError when they must be and no rule is given, or a rule is given with
    nothing to convert."""
    if m.input == "increment" and kind == "rate":
        if spec.rate_to_increment is None:
            raise SinsError(f"method {m.name!r} takes gyro increments, the data are rates: "
                            "give <<rate_to_increment>> cubic (or trapezoid) to integrate the "
                            "rate samples over the actual intervals, or choose a method for "
                            "rates (`sinscli methods`)")
        return True
    if spec.rate_to_increment is not None:
        raise SinsError(f"the data are {kind}s and method {m.name!r} takes {m.input}s: "
                        "nothing to convert", option="rate_to_increment")
    return False


#: the record's mean specific force over the alignment's window may point at most this far
#: from the alignment's own (deg) before the alignment is refused as another record's: the
#: level the alignment found is off by that angle (its own expected tilt error counts too)
ALIGNMENT_TILT_REFUSE_DEG = 0.5
#: sample intervals agree to this relative tolerance (the alignment's is duration / samples)
ALIGNMENT_DT_TOLERANCE = 1e-3


def alignment_provenance(alignment, name: str, window_data: Callable, h: float) -> dict:
    """Was ``alignment`` made from this record? It must be, an alignment is one record's
    attitude at one time; judged on the data, not on the file name (a record may be moved
    or renamed, and a calibrated copy is the same record):

    - its sample interval (window duration / samples) must be the record's ``h`` within
      :data:`ALIGNMENT_DT_TOLERANCE` (another sample rate: another record);
    - the record's mean specific force over the alignment's window (calibrated as the
      integration calibrates it) must point within ``max(ALIGNMENT_TILT_REFUSE_DEG,
      5 x the alignment's expected roll/pitch 1σ)`` of the alignment's ``accel_mean``:
      farther, the level it gives is that far off for this record;
    - the mean gyro rate there is compared with the alignment's ``gyro_mean`` against the
      window's noise (σ of the mean, 5σ): a larger difference is reported as a warning
      (another run of the same sensor at rest gives the same level but another bias —
      ``--alignment-bias`` would remove the wrong one), not refused.

    Returns the figures (metadata ``alignment_check``) with ``warning`` when there is one.
    Raises SinsError naming the alignment, what it was made from and what was measured.
    """
    w = alignment.window
    made = f"{name} (made from {alignment.source or 'an unnamed record'})"
    dt_al = w.duration_s / w.samples if w.samples else float("nan")
    if not abs(dt_al / h - 1.0) <= ALIGNMENT_DT_TOLERANCE:
        raise SinsError(f"{made} was made at a sample interval of {dt_al:.6g} s "
                        f"({1 / dt_al:.6g} Hz: {w.samples} samples in {w.duration_s:g} s), "
                        f"this record's is {h:.6g} s ({1 / h:.6g} Hz): an alignment belongs to "
                        "the record it was made from; align this record")
    try:
        rate, accel, _, s = window_data("alignment", (w.t_start_s, w.t_end_s))
    except SinsError as exc:
        from sinscli.pipeline.rows import alignment_not_here

        raise alignment_not_here(made, w, exc) from None
    out = {"sample_interval_s": dt_al, "rows": [s.start, s.stop]}
    if accel is not None and len(accel):
        fa, fr = np.asarray(alignment.accel_mean, float), accel.mean(axis=0)
        ang = float(np.degrees(np.arctan2(np.linalg.norm(np.cross(fa, fr)), fa @ fr)))
        sig = [v for k, v in alignment.expected_accuracy.items()
               if k in ("roll", "pitch") and v is not None]
        limit = max(ALIGNMENT_TILT_REFUSE_DEG, 5 * float(np.degrees(max(sig))) if sig else 0.0)
        out.update(tilt_deg=ang, tilt_limit_deg=limit)
        if ang > limit:
            raise SinsError(
                f"{made}: over its window {w.t_start_s:g}–{w.t_end_s:g} s this record's mean "
                f"specific force points {ang:.3g}° from the alignment's ({limit:.3g}° at most): "
                "the alignment was made from another record (or before a calibration this "
                "integration applies); align this record")
    if len(rate) > 1:
        gm = np.asarray(alignment.gyro_mean, float)
        diff = rate.mean(axis=0) - gm
        sigma = np.maximum(rate.std(axis=0, ddof=1) / np.sqrt(len(rate)), 1e-15)
        z = float(np.max(np.abs(diff) / sigma))
        out.update(gyro_mean_difference_rad_s=diff.tolist(), gyro_mean_sigmas=z)
        if z > 5:
            out["warning"] = (
                f"warning: {made}: over its window this record's mean gyro rate differs from "
                f"the alignment's by {np.linalg.norm(diff) * 180 / np.pi * 3600:.3g} °/h "
                f"({z:.3g} σ of the window's mean): made from another record (of the same "
                "pose), or before a calibration this integration applies? its gyro bias is "
                "not this record's")
    return out

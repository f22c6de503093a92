"""Initial alignment on a static window: :func:`align` (numpy in) and :func:`align_table`
(an IMU table in), both returning an :class:`~sinscli.alignment.artefact.Alignment`.

The gyro bias and the circularity. The heading comes from the raw mean gyro rate (bias
included) and the bias is then the mean minus the Earth rate projected with the attitude
found: ``b = w_mean - C^T W_ie``. There is no iteration to make, because on one static
position the east component of the bias cannot be told from a heading error: the TRIAD
attitude puts the measured rate exactly in the estimated north–up plane, so ``b`` has no
east component (it is inside the heading error, ``dpsi = b_E / (Omega cos L)``), while
its north and up components are observed and do not move the heading (they change the
length, not the direction, of the horizontal rate). With a given heading all three
components are observed (its error leaks ``Omega cos L dpsi`` into the horizontal ones);
with an unknown heading only the vertical Earth rate ``Omega sin L`` can be removed and
the horizontal ``Omega cos L`` (direction unknown) stays in the bias — negligible beside
a MEMS gyro's bias, which is why such a user has no heading in the first place.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sinscli.alignment.accuracy import ANGLES, body_errors, expected_accuracy, residual
from sinscli.alignment.artefact import Alignment, Window
from sinscli.alignment.config import AlignmentConfig, DetectorConfig, GyrocompassConfig
from sinscli.alignment.detector import (AlignmentError, check_static, detect_static, gaps,
                                        record_floor, window_figures)
from sinscli.alignment.leveling import gyrocompass as triad_gyrocompass
from sinscli.alignment.leveling import level, local_axes, yaw_from_heading
from sinscli.alignment.detector import window_rows
from sinscli.alignment.provenance import calibration_provenance, check_latitude
from sinscli.earth import EARTH_RATE_RAD_S

_DEG_H = 180.0 / np.pi * 3600.0


#: a window must hold at least this many of the static detector's windows (one to judge
#: it static; with blocks of a quarter window, 8 block means to measure its noise)
MIN_WINDOWS = 2


def _measured_sigma(x: np.ndarray, nb: int) -> np.ndarray:
    """σ of the mean of ``x`` (N, 3) from the scatter of its block means."""
    k = len(x) // nb
    if k < 2:
        return x.std(axis=0) / np.sqrt(max(len(x) - 1, 1))
    blocks = x[:k * nb].reshape(k, nb, 3).mean(axis=1)
    return blocks.std(axis=0, ddof=1) / np.sqrt(k)


def gyrocompass_checks(f_mean, w_mean, latitude, gravity, accel_err, gyro_err, spec_known,
                       cfg: GyrocompassConfig, frame: str):
    """Is gyrocompassing well conditioned? Returns ``(checks, dcm or None, accuracy or None,
    reason of the first failure or None)``."""
    from sinscli.earth import earth_rate_reference

    checks = {"latitude": {"value_deg": float(np.degrees(latitude)),
                           "limit_deg": float(np.degrees(cfg.max_latitude)),
                           "ok": bool(abs(latitude) <= cfg.max_latitude)}}
    horiz = EARTH_RATE_RAD_S * np.cos(latitude)
    if not checks["latitude"]["ok"]:
        return checks, None, None, (
            f"latitude {np.degrees(latitude):.4g}° is within "
            f"{90 - np.degrees(cfg.max_latitude):.3g}° of a pole (key "
            f"'gyrocompass.max_latitude_deg' {np.degrees(cfg.max_latitude):.4g}°): the "
            f"horizontal Earth rate Ω cos L = {horiz * _DEG_H:.3g} °/h cannot give north")
    c = triad_gyrocompass(f_mean, w_mean, latitude, frame)
    acc = expected_accuracy(c, latitude, gravity, accel_err, gyro_err, frame)
    noise = acc["east_gyro_noise_rad_s"]
    snr = horiz / noise if noise > 0 else float("inf")
    checks["snr"] = {"value": float(snr), "min": cfg.min_snr, "ok": bool(snr >= cfg.min_snr),
                     "horizontal_earth_rate_rad_s": float(horiz),
                     "east_gyro_noise_rad_s": float(noise)}
    p = local_axes(frame)
    resid = p @ (c @ w_mean - earth_rate_reference(latitude, frame))
    ratio = float(np.hypot(resid[1], resid[2]) / horiz)
    checks["bias_seen"] = {"value": ratio, "max": cfg.max_bias_ratio,
                           "ok": bool(ratio <= cfg.max_bias_ratio),
                           "north_up_bias_rad_s": [float(resid[1]), float(resid[2])]}
    heading_sigma = acc["total"]["heading"]
    if spec_known:
        checks["expected_heading"] = {"value_deg": float(np.degrees(heading_sigma)),
                                      "max_deg": float(np.degrees(cfg.max_heading_error)),
                                      "ok": bool(heading_sigma <= cfg.max_heading_error)}
    reason = None
    if not checks["snr"]["ok"]:
        reason = (f"the horizontal Earth rate Ω cos L = {horiz * _DEG_H:.3g} °/h is only "
                  f"{snr:.3g} times the noise of the window's mean east gyro rate "
                  f"({noise * _DEG_H:.3g} °/h; at least {cfg.min_snr:g} needed, key "
                  "'gyrocompass.min_snr': a longer window or a better gyro)")
    elif not checks["bias_seen"]["ok"]:
        reason = (f"the gyro bias seen on the north and up axes, "
                  f"{np.hypot(resid[1], resid[2]) * _DEG_H:.3g} °/h, is {ratio:.3g} × Ω cos L "
                  f"(at most {cfg.max_bias_ratio:g}, key 'gyrocompass.max_bias_ratio'): a "
                  "bias that large on the unseen east axis hides north")
    elif spec_known and not checks["expected_heading"]["ok"]:
        reason = (f"the expected heading error from the sensor errors is "
                  f"{np.degrees(heading_sigma):.3g}° (1σ), above "
                  f"{np.degrees(cfg.max_heading_error):.3g}° (key "
                  "'gyrocompass.max_heading_error_deg')")
    return checks, c, acc, reason


def align(gyro, accel, t, sample_interval_s: float, latitude: float, *, height_m: float = 0.0,
          frame: str = "enu-rfu", window=None, detector: DetectorConfig | None = None,
          gyrocompass: GyrocompassConfig | None = None, heading: str = "auto",
          given_heading: float | None = None, gyro_errors=None, accel_errors=None,
          sensor_errors: str | None = None, source: str | None = None,
          residuals: dict | None = None, where: str = "record",
          check: bool = True) -> Alignment:
    """Initial attitude by leveling and gyrocompassing on a static window.

    Parameters
    ----------
    gyro : (N, 3) gyro rates, rad/s, body axes (increments divided by the sample interval).
    accel : (N, 3) specific force, m/s^2 (velocity increments divided likewise).
    t : (N,) time stamps, s, increasing.
    sample_interval_s : s.
    latitude : geodetic latitude, rad. height_m : m (normal gravity).
    frame : frame convention of the record (``enu-rfu``, ``ned-frd``).
    window : ``(t_start_s, t_end_s)`` — samples whose stamps lie in it — or None for the
        detector (:func:`~sinscli.alignment.detector.detect_static`).
    detector, gyrocompass : thresholds (defaults of the config classes).
    heading : ``auto`` | ``gyrocompass`` (refuse when ill-conditioned) | ``unknown``.
    given_heading : compass heading (rad, clockwise from north); skips gyrocompassing.
    gyro_errors, accel_errors : :class:`~sinscli.sensors.models.GyroSpec` /
        :class:`~sinscli.sensors.models.AccelSpec` error levels for the expected accuracy,
        or None (the noise measured on the window only).
    sensor_errors : label of where those levels come from (``config``, ``record``).
    residuals : for a triad without error levels, the residual biases to count:
        ``{"gyro" | "accel": (bias σ (3,), matrix σ (3, 3) or None, label)}`` in rad/s and
        m/s² (:func:`residual_biases`); None counts the noise only.
    check : refuse a window the detector does not find static (False: a simulated record
        that is static by construction, e.g. the accuracy study's, whose noiseless factor
        cases leave the detector no noise to judge by; the figures are still recorded).

    Returns
    -------
    Alignment

    Raises
    ------
    AlignmentError
        A window that moves (figure, time and threshold named), no static window found,
        a window with under two samples, a bad latitude, or — with
        ``heading="gyrocompass"`` — ill-conditioned gyrocompassing.
    """
    from sinscli.earth import earth_rate_reference, normal_gravity

    det = detector or DetectorConfig()
    gcfg = gyrocompass or GyrocompassConfig()
    gyro, accel, t = (np.asarray(gyro, float), np.asarray(accel, float), np.asarray(t, float))
    if not abs(latitude) <= np.pi / 2:
        raise AlignmentError(f"{where}: latitude {np.degrees(latitude):g}° is not in [-90, 90]")
    dt = float(sample_interval_s)
    fs = 1.0 / dt
    g = float(normal_gravity(latitude, height_m))
    floor = record_floor(gyro, accel, fs, det, where)
    if window is not None:
        rows = window_rows(t, window, where)
        label, found = f"{where}: window {window[0]:g}:{window[1]:g} s", {}
    else:
        rows, found = detect_static(gyro, accel, t, fs, det, g, floor, where)
        label = f"{where}: detected window"
    gw, aw, tw = gyro[rows], accel[rows], t[rows]
    jumps = gaps(tw, dt)
    if len(jumps):
        k = int(jumps[0])
        raise AlignmentError(f"{label} spans a gap in the time stamps: none from "
                             f"{tw[k]:.6g} to {tw[k + 1]:.6g} s (the IMU may have moved "
                             "there); align on one side of it")
    n = len(tw)
    if check:
        w = det.static_detector().window_samples(fs)
        need = MIN_WINDOWS * w
        if n < need:
            raise AlignmentError(
                f"{label} holds {n} samples ({n * dt:.3g} s): at least {need} ({need * dt:.3g} s) "
                f"are needed to align, {MIN_WINDOWS} of the static detector's windows of {w} "
                f"samples (key 'detector.window_s' {det.window_s:g} s at {fs:.6g} Hz): one to "
                f"judge the window static, and the scatter of {need // max(w // 4, 1)} block means "
                "to measure the noise the expected accuracy counts")
    figures = window_figures(gw, aw, tw, fs, det, g, floor)
    if check:
        check_static(figures, det, label)
    duration = n * dt
    wm, fm = gw.mean(axis=0), aw.mean(axis=0)
    nb = max(1, floor.window // 4)
    res = residuals or {}
    counts = {"noise": "measured on the window (scatter of its block means)"}
    res_var = {}
    for triad, spec_, mean in (("accel", accel_errors, fm), ("gyro", gyro_errors, wm)):
        if spec_ is not None:
            counts[triad] = f"{sensor_errors or 'config'} error levels (bias, scale factor, noise)"
        elif triad in res:
            b, m, what = res[triad]
            res_var[triad] = residual(mean, b, m)
            counts[triad + "_bias"] = what
        else:
            counts[triad + "_bias"] = "not counted"
    accel_err = body_errors(accel_errors, fm, duration, fs, _measured_sigma(aw, nb),
                            res_var.get("accel"))
    gyro_err = body_errors(gyro_errors, wm, duration, fs, _measured_sigma(gw, nb),
                           res_var.get("gyro"))
    checks = {}
    if given_heading is not None:
        c = level(fm, frame, yaw_from_heading(given_heading, frame))
        status, reason = "given", "given (compass heading, clockwise from north)"
    elif heading == "unknown":
        c = level(fm, frame)
        status, reason = "unknown", "leveling only was asked (heading: unknown); yaw set to 0"
    else:
        checks, c, _, why = gyrocompass_checks(fm, wm, latitude, g, accel_err, gyro_err,
                                               gyro_errors is not None, gcfg, frame)
        snr = checks.get("snr") or {}
        if why is not None and snr and not snr["ok"] and snr["value"] > 0:
            # white noise: the σ of the mean falls as 1/√T, so SNR ∝ √T
            t_min = duration * (gcfg.min_snr / snr["value"]) ** 2
            snr["min_window_s"] = float(t_min)
            why += (f"; at this noise gyrocompassing needs a window of at least {t_min:.3g} s: "
                    f"T ≥ T (min_snr / SNR)² = (min_snr σ_ω / (Ω cos L))² / fs, σ_ω the "
                    "per-sample east gyro noise")
        if why is None:
            status, reason = "gyrocompass", "gyrocompassing well conditioned (checks passed)"
        elif heading == "gyrocompass":
            raise AlignmentError(f"{label}: gyrocompassing is ill-conditioned: {why}")
        else:
            c = level(fm, frame)
            status = "unknown"
            reason = f"gyrocompassing ill-conditioned: {why}; yaw set to 0 (give --heading-deg)"
    acc = expected_accuracy(c, latitude, g, accel_err, gyro_err, frame)
    known = status == "gyrocompass"
    total = {k: (v if known or k != "heading" else None) for k, v in acc["total"].items()}
    terms = {term: {k: (v if known or k != "heading" else None) for k, v in d.items()}
             for term, d in acc["terms"].items()}
    w_ref = earth_rate_reference(latitude, frame)
    if status == "unknown":
        up = local_axes(frame)[2]
        bias = wm - c.T @ (up * (w_ref @ up))
        note = (f"mean gyro rate minus the vertical Earth rate Ω sin L only (heading "
                f"unknown): the horizontal Ω cos L = {EARTH_RATE_RAD_S * np.cos(latitude):.4g}"
                " rad/s, direction unknown, is left in")
    else:
        bias = wm - c.T @ w_ref
        note = ("mean gyro rate minus the Earth rate projected with the attitude found; "
                + ("its east component is zero by construction (an east bias cannot be told "
                   "from a heading error on one static position: it is in the heading "
                   "error)" if known else "all three components observed with the given "
                   "heading (its error leaks Ω cos L δψ into the horizontal ones)"))
    from sinscli.attitude import euler_from_dcm, quat_canonical, quat_from_dcm

    names = [k for k in ("gyro_rate_deviation_sigma", "gyro_variance_ratio",
                         "accel_variance_ratio", "tilt_rad") if k in figures]
    detector_doc = {
        "definition": "sinscli.statics: sliding variance and mean rate against the noise "
                      "measured on the record",
        "window_s": det.window_s, "window_samples": figures["window_samples"],
        "thresholds": {k: figures[k]["limit"] for k in names if figures[k]["limit"] is not None},
        "gravity_tolerance": det.gravity_tolerance,
        "min_duration_s": det.min_duration_s, "choose": det.choose,
        "floor_quantile": det.floor_quantile,
        "noise_floor": floor.as_dict(),
        "figures": {**{k: figures[k]["value"] for k in names},
                    **{k + "_at_s": figures[k]["at_s"] for k in names},
                    **figures["gravity"]},
        **({"found": found} if found else {}),
    }
    return Alignment(
        dcm=c, quaternion=quat_canonical(quat_from_dcm(c)), euler=euler_from_dcm(c, frame),
        frame=frame, latitude=float(latitude), height_m=float(height_m),
        window=Window(float(tw[0]), float(tw[-1]), n, duration,
                      "given" if window is not None else "detected"),
        gyro_bias=bias, gyro_mean=wm, accel_mean=fm, heading=status, heading_reason=reason,
        expected_accuracy={k: total[k] for k in ANGLES}, expected_accuracy_terms=terms,
        sensor_errors=sensor_errors or ("config" if gyro_errors is not None else "measured"),
        gyro_bias_note=note, detector=detector_doc, accuracy_counts=counts,
        gyrocompass={"checks": checks, **({"config": {
            "max_latitude_deg": float(np.degrees(gcfg.max_latitude)), "min_snr": gcfg.min_snr,
            "max_bias_ratio": gcfg.max_bias_ratio,
            "max_heading_error_deg": float(np.degrees(gcfg.max_heading_error))}}
            if checks else {})},
        source=source)


def align_table(table, cfg: AlignmentConfig, where: str = "record") -> Alignment:
    """:func:`align` on an IMU table: rates and specific force from its columns (increments
    divided by ``sample_interval_s``); latitude, height and sensor error levels from ``cfg``
    or else from the record's metadata (``latitude_rad``, ``height_m``, a calibration
    session's ``calibration_session.schedule.site``, ``stand_session.sensors``)."""
    from sinscli.config import build
    from sinscli.io.schemas import ACCEL, GYRO, T
    from sinscli.motion.stand import STAND_KEY
    from sinscli.sensors.models import AccelSpec, GyroSpec

    data, meta = table.data, table.meta
    for key in ("gyro_kind", "accel_kind"):
        if meta.get(key) == "raw":
            raise AlignmentError(f"{where}: {key} is 'raw' (uncalibrated counts): calibrate the "
                                 "record first")
    missing = [c for c in ACCEL if c not in data.columns]
    if missing:
        raise AlignmentError(f"{where}: no column {missing[0]!r}: leveling needs the "
                             "accelerometers")
    dt = float(meta["sample_interval_s"])
    gyro = data[list(GYRO)].to_numpy(dtype=float)
    accel = data[list(ACCEL)].to_numpy(dtype=float)
    if meta.get("gyro_kind") == "increment":
        gyro = gyro / dt
    if meta.get("accel_kind") == "increment":
        accel = accel / dt
    site = (((meta.get("calibration_session") or {}).get("schedule") or {}).get("site") or {})
    latitude = next((v for v in (cfg.latitude, meta.get("latitude_rad"), site.get("latitude"))
                     if v is not None), None)
    if latitude is None:
        raise AlignmentError("no latitude given (or key 'latitude_deg'), and the record's "
                             "metadata has no 'latitude_rad'", option="latitude_deg", file=where)
    if cfg.latitude is not None:
        check_latitude(cfg.latitude, meta, where)
    height = next((float(v) for v in (cfg.height_m, meta.get("height_m"), site.get("height_m"))
                   if v is not None), 0.0)
    gyro_spec, accel_spec, source = cfg.gyro, cfg.accel, "config"
    sensors = (meta.get(STAND_KEY) or {}).get("sensors")
    if gyro_spec is None and accel_spec is None and isinstance(sensors, dict):
        gyro_spec = build(GyroSpec, sensors["gyro"], f"{where}: metadata stand_session.sensors.gyro")
        accel_spec = build(AccelSpec, sensors["accel"],
                           f"{where}: metadata stand_session.sensors.accel")
        source = "record"
    if gyro_spec is None and accel_spec is None:
        source = "measured"
    elif gyro_spec is None or accel_spec is None:
        source = "config (one triad; the other's noise measured)"
    calibration_provenance(cfg, meta, where)
    residuals = residual_biases(cfg, meta, where)
    return align(gyro, accel, data[T].to_numpy(dtype=float), dt, float(latitude),
                 height_m=height, frame=meta.get("frame") or "enu-rfu", window=cfg.window,
                 detector=cfg.detector, gyrocompass=cfg.gyrocompass, heading=cfg.heading,
                 given_heading=cfg.given_heading, gyro_errors=gyro_spec,
                 accel_errors=accel_spec, sensor_errors=source, source=where,
                 residuals=residuals, where=where)


def residual_biases(cfg: AlignmentConfig, meta: dict, where: str) -> dict:
    """The residual biases an alignment counts (``residuals`` of :func:`align`): the
    standard errors of the calibration's coefficients (``cfg.calibration``, else the
    record's metadata ``calibration``: a file name or the calibration's body), else the
    stated biases of ``cfg`` ("if the bias is as stated")."""
    from sinscli.alignment.config import STATED_SOURCE
    from sinscli.errors import SinsError
    from sinscli.io import read_yaml_artefact

    body, name, missing = None, None, None
    given = cfg.calibration or meta.get("calibration")
    if isinstance(given, dict) and isinstance(given.get("file"), str):
        given = given["file"]
        if not Path(given).is_file():             # calibrated in memory, or moved since
            given, missing = None, given
    if isinstance(given, str):
        try:
            body, name = read_yaml_artefact(given, "calibration"), given
        except SinsError as exc:
            raise exc.located(given)
    elif isinstance(given, dict) and (isinstance(given.get("gyro"), dict)
                                      or isinstance(given.get("accel"), dict)):
        body, name = given, "the record's metadata 'calibration'"
    stated = {"accel": (cfg.accel_bias, 1e3 / 9.80665, "mg"),
              "gyro": (cfg.gyro_bias, np.degrees(1.0) * 3600, "°/h")}
    out = {}
    for triad, (b, k, unit) in stated.items():
        t = body.get(triad) if body is not None else None
        if isinstance(t, dict) and t.get("bias_se") is not None:
            # U = B + K x: an output error dB is an input error K^-1 dB (counts -> SI for a
            # raw calibration; K ≈ I for an SI one)
            scale = np.abs(np.diag(np.asarray(t["matrix"], float)))
            bse = np.asarray(t["bias_se"], float) / scale
            mse = (None if t.get("matrix_se") is None
                   else np.asarray(t["matrix_se"], float) / scale[:, None])
            out[triad] = (bse, mse, f"calibration {name}: standard errors of {triad} bias "
                          f"({', '.join(f'{v * k:.3g}' for v in bse)} {unit})"
                          + (" and matrix" if mse is not None else ""))
        else:
            why = (f"no {triad} standard errors in calibration {name}" if body is not None
                   else f"the record's calibration file {missing} is not readable"
                   if missing else "no calibration given")
            out[triad] = (np.full(3, b), None, f"stated {triad} bias {b * k:.4g} {unit} 1σ "
                          f"per axis ({why}; key '{triad}_bias_"
                          f"{'mg' if triad == 'accel' else 'deg_h'}', default "
                          f"{STATED_SOURCE}): the accuracy if the bias is as stated")
    return out

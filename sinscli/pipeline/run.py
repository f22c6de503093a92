"""The integration pipeline behind ``sinscli integrate``: a record's gyro outputs to an
attitude history, in the thesis's order (calibrate → initial attitude → integrate →
Euler–Krylov angles).

For the span integrated (the whole record, a ``section`` or a time window):

1. the time base is checked (:mod:`sinscli.pipeline.timebase`);
2. a calibration is applied to the outputs (:mod:`sinscli.pipeline.calibration`);
3. a gyro bias is removed — the alignment's, or a static window's
   (:mod:`sinscli.pipeline.bias`);
4. rate samples feeding an increment method are turned into increments over the actual
   intervals when asked (:mod:`sinscli.pipeline.conversion`);
5. the method integrates the IMU's attitude from the initial one
   (:mod:`sinscli.pipeline.initial`), relative to inertial space or, with the Earth's rate
   removed, to the geographic frame (the frame's turn is an exact left factor,
   :func:`sinscli.integrators.integrate.frame_step`);
6. a mounting rotation ``M`` (given, or estimated by least squares against a reference
   attitude, :mod:`sinscli.pipeline.mounting`) gives the body's attitude ``C M``;
7. against the truth of a simulated record and the reference attitude of a real one
   (``ref_q`` columns), the Euler–Krylov and rotation-angle errors are written per update.

Each update is stamped with the record's own time stamp of its end.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sinscli.errors import SinsError


@dataclass(frozen=True)
class PipelineSpec:
    """What to do with a record (CLI options, SI angles in degrees where the name says)."""

    method: str = "SAKS3h4"
    initial: str | None = None              # truth | level | reference
    initial_euler_deg: tuple | None = None
    initial_quaternion: tuple | None = None
    initial_dcm: tuple | None = None
    alignment: Path | str | None = None
    alignment_bias: bool = False
    calibration: Path | str | None = None
    bias_window: tuple | None = None
    mounting_euler_deg: tuple | None = None
    estimate_mounting: tuple | None = None
    earth_rate: bool = False
    latitude_deg: float | None = None
    rate_to_increment: str | None = None
    section: str | None = None
    window: tuple | None = None
    dcm: bool = False                       # also the raw DCM elements (--columns dcm)
    coning_compensation: str | None = None  # "law" or a sweep-coning fits YAML (model 13)
    coning_window_s: float | None = 1.0     # sliding window of the coning estimate (s)


@dataclass
class _Span:
    a: int                      # first row
    b: int                      # one past the last row
    label: dict


def _span(data, spec: PipelineSpec, where: str) -> _Span:
    from sinscli.io.schemas import SECTION, T
    from sinscli.pipeline.bias import window_rows

    n = len(data)
    if spec.section is not None:
        if SECTION not in data.columns:
            raise SinsError(f"--section {spec.section}: {where} has no 'section' column")
        labels = data[SECTION].astype(str).to_numpy()
        idx = np.flatnonzero(labels == spec.section)
        if not len(idx):
            known = sorted(set(labels) - {""})
            raise SinsError(f"--section {spec.section}: no such section in {where} (it has "
                            f"{', '.join(known) or 'none'})")
        if idx[-1] - idx[0] + 1 != len(idx):
            raise SinsError(f"--section {spec.section}: its rows are not contiguous in {where}")
        return _Span(int(idx[0]), int(idx[-1]) + 1, {"section": spec.section})
    if spec.window is not None:
        s = window_rows(data[T].to_numpy(float), spec.window, "--window", where)
        return _Span(s.start, s.stop, {"window_s": list(spec.window)})
    return _Span(0, n, {"whole": True})


def _stamp_rows(kind: str, converted: bool, span: int, a: int, updates: int) -> np.ndarray:
    """Row index of each update instant (−1: the instant before the record's first row)."""
    j = np.arange(updates)
    if kind == "increment" and not converted:
        return np.where(j == 0, a - 1, a + j * span - 1)
    return a + j * span


def run_pipeline(table, spec: PipelineSpec, where: str = "record"):
    """Integrate an IMU table as ``spec`` says.

    Returns
    -------
    df : pandas.DataFrame, the ``attitude`` schema (:mod:`sinscli.integrators.record`).
    units : dict. meta : dict (method, frame, update interval, span, time base,
        calibration, bias, mounting, conversion, reference errors, initial attitude).
    lines : list of str, the summary lines (the initial attitude first).
    """
    import pandas as pd

    from sinscli.attitude import dcm_from_euler, dcm_from_quat, euler_from_dcm, quat_from_dcm
    from sinscli.integrators import get_method, integrate
    from sinscli.integrators.record import ATTITUDE, attitude_columns
    from sinscli.io.schemas import ACCEL, GYRO, REF_Q, T
    from sinscli.pipeline import calibration as cal
    from sinscli.pipeline.bias import window_rows
    from sinscli.pipeline.initial import truth_at
    from sinscli.pipeline.steps import converts, frame_of, gyro_bias, initial_attitude
    from sinscli.pipeline.timebase import check_time_base

    m = get_method(spec.method)
    data, meta = table.data, table.meta
    conv = meta.get("frame") or "enu-rfu"
    h = float(meta["sample_interval_s"])
    t_all = data[T].to_numpy(dtype=float)
    sp = _span(data, spec, where)
    # the span's stamps only: a gap outside it (between a session's positions) is no concern
    out_meta = {"time_base": check_time_base(t_all[sp.a:sp.b], h, meta, first_row=sp.a)}
    lines: list[str] = []
    kind, akind = meta["gyro_kind"], meta.get("accel_kind")
    step = np.concatenate([[h], np.diff(t_all)])               # each row's interval
    gyro = data[list(GYRO)].to_numpy(dtype=float)
    accel = data[list(ACCEL)].to_numpy(dtype=float) if all(c in data.columns for c in ACCEL) else None
    if spec.calibration is not None:
        doc = cal.load_calibration(spec.calibration)
        info = cal.check_compatible(doc, spec.calibration, meta, where)
        if isinstance(doc.get("gyro"), dict):
            gyro, kind = cal.calibrate_outputs(doc, "gyro", gyro, kind, step)
        if accel is not None and isinstance(doc.get("accel"), dict):
            accel, akind = cal.calibrate_outputs(doc, "accel", accel, akind, step)
        out_meta["calibration"] = info
        lines.append(cal.applied_line(spec.calibration, info))
    cal.refuse_raw(kind)
    increments = kind == "increment"
    rate_all = gyro / step[:, None] if increments else gyro
    if accel is not None and akind == "increment":
        accel = accel / step[:, None]
    if sp.b - sp.a < 2:
        raise SinsError(f"the record has {sp.b - sp.a} sample(s): nothing to integrate")
    t_start = (t_all[sp.a - 1] if sp.a > 0 else t_all[0] - h) if increments else t_all[sp.a]
    mount = np.eye(3)
    if spec.mounting_euler_deg is not None:
        mount = dcm_from_euler(np.radians(np.asarray(spec.mounting_euler_deg, float)), conv)
    c0, source, alignment = initial_attitude(
        spec, conv, mount, t_start, h, lambda: truth_at(table, sp.a, increments), sp.a, where)
    lat, frame_rate = frame_of(spec, alignment, conv)
    out_meta["latitude_deg"] = lat
    # --- the data the method integrates (before the bias) -------------------------------
    converted = converts(spec, m, kind)
    def window_data(option, span):
        s = window_rows(t_all, span, option, where)
        return rate_all[s], None if accel is None else accel[s], t_all[s], s

    bias, bias_info = gyro_bias(spec, alignment, window_data, h)

    def integrate_span(b, c_init, rate_of_frame):
        rates = rate_all[sp.a:sp.b] - b
        if converted:
            from sinscli.pipeline.conversion import rates_to_increments

            v, k_in = rates_to_increments(rates, t_all[sp.a:sp.b], spec.rate_to_increment), "increment"
        elif increments:
            v, k_in = rates * step[sp.a:sp.b, None], "increment"
        else:
            v, k_in = rates, kind
        hist = integrate(v, h, m, k_in, initial_dcm=c_init, frame_rate=rate_of_frame)
        return hist, _stamp_rows(kind, converted, m.span, sp.a, len(hist.t))

    reference = spec.initial == "reference"
    c_init = np.eye(3) if reference else c0
    if bias_info is not None and bias_info.pop("needs_attitude"):
        # the attitude on the window, integrated without the bias and then with the first
        # estimate (the second pass leaves an error of second order in the first's)
        bias = np.zeros(3)
        for _ in range(2):
            hist, rows = integrate_span(bias, c_init, frame_rate)
            bias = _window_bias_geographic(spec, hist, rows, rate_all, t_all, frame_rate, where)
        bias_info.update(bias_rad_s=bias.tolist(), passes=3)
    hist, rows = integrate_span(bias, c_init, None if reference else frame_rate)
    if converted:
        from sinscli.pipeline.conversion import leading_error_estimate

        out_meta["rate_to_increment"] = leading_error_estimate(
            rate_all[sp.a:sp.b] - bias, t_all[sp.a:sp.b], spec.rate_to_increment)
    # a rate method that holds its last sample through a step ends one step past the last
    # stamp: that instant is the nominal one, and it has no truth or reference row
    n_all = len(t_all)
    inside = np.clip(rows, 0, n_all - 1)
    t_upd = np.where(rows < 0, t_all[0] - h,
                     np.where(rows < n_all, t_all[inside], t_all[-1] + (rows - n_all + 1) * h))
    c_imu = hist.dcm
    if spec.coning_compensation is not None:
        c_imu = _coning_compensation(spec, m, t_upd, c_imu, t_all[sp.a:sp.b],
                                     rate_all[sp.a:sp.b] - bias, increments, h, out_meta,
                                     lines)
    ref = None
    if all(c in data.columns for c in REF_Q):
        q = data[list(REF_Q)].to_numpy(dtype=float)[inside]
        q[(rows < 0) | (rows >= n_all)] = np.nan
        fix = np.all(np.isfinite(q), axis=1)
        ref = np.full((len(rows), 3, 3), np.nan)
        ref[fix] = dcm_from_quat(q[fix] / np.linalg.norm(q[fix], axis=1)[:, None])
    elif reference or spec.estimate_mounting is not None:
        what = "--initial reference" if reference else "--estimate-mounting"
        raise SinsError(f"{what}: {where} has no reference attitude (columns "
                        f"{', '.join(REF_Q)})")
    from sinscli.pipeline.reference import carry_reference, estimate_mounting

    c0_fit = None
    if spec.estimate_mounting is not None:
        mount, c0_fit, est = estimate_mounting(spec, hist, c_imu, t_upd, ref, frame_rate,
                                               reference, conv, where)
        out_meta["mounting"] = est
        lines.append(est["summary"])
    elif spec.mounting_euler_deg is not None:
        from sinscli.pipeline.mounting import describe

        out_meta["mounting"] = {"given": True, **describe(mount, conv)}
    if reference:
        c_imu, c0, anchor = carry_reference(hist, t_upd, ref, mount, frame_rate, where, c0_fit)
        w = spec.estimate_mounting
        source = (f"reference (ref_q at its first fix, t = {anchor:g} s, through the gyros)"
                  if anchor is not None else
                  f"reference (fitted with the mounting over {w[0]:g}–{w[1]:g} s, through the "
                  "gyros)")
    body = c_imu @ mount
    cols = attitude_columns(t_upd, body, conv, hist.quat if (hist.quat is not None and not reference
                                                             and spec.coning_compensation is None
                                                             and spec.mounting_euler_deg is None
                                                             and spec.estimate_mounting is None)
                            else None, dcm=spec.dcm)
    from sinscli.pipeline.reference import reference_errors, truth_errors

    cols, keep = truth_errors(cols, table, rows, mount, conv, increments)
    if ref is not None:
        err_cols, ref_info = reference_errors(cols, ref[keep], conv)
        cols.update(err_cols)
        out_meta["reference"] = ref_info
        lines.append(ref_info["summary"])
    if bias_info is not None:
        out_meta["gyro_bias"] = bias_info
        lines.append(f"gyro bias removed: [{', '.join(f'{v:.4g}' for v in bias)}] rad/s "
                     f"({bias_info['source']})")
    b0 = c0 @ mount
    euler_deg = [float(v) + 0.0 for v in np.degrees(euler_from_dcm(b0, conv))]
    out_meta.update({
        "method": m.name, "frame": conv, "update_interval_s": m.span * h,
        "span": {**sp.label, "rows": [sp.a, sp.b], "t_start_s": float(t_start),
                 "t_end_s": float(t_upd[-1])},
        "initial_attitude": {"source": source, "frame": conv, "euler_deg": euler_deg,
                             "q": [float(v) for v in quat_from_dcm(b0)]}})
    lines.insert(0, f"initial attitude: {source}: yaw {euler_deg[0]:.6g}, pitch "
                    f"{euler_deg[1]:.6g}, roll {euler_deg[2]:.6g} deg ({conv})")
    return pd.DataFrame(cols), ATTITUDE.units(), out_meta, lines


def _window_bias_geographic(spec, hist, rows, rate_all, t_all, frame_rate, where):
    """A window's bias less the Earth's rate projected with the first pass's attitude."""
    from sinscli.attitude import orthonormalize
    from sinscli.pipeline.bias import window_bias, window_rows

    s = window_rows(t_all, spec.bias_window, "--bias-window", where)
    inside = (rows >= s.start) & (rows < s.stop)
    if not inside.any():
        raise SinsError(f"--bias-window {spec.bias_window[0]:g}:{spec.bias_window[1]:g} s: with "
                        "--earth-rate the window must lie in the span integrated (its "
                        "attitude is needed to take the Earth's rate out)")
    c_w = orthonormalize(hist.dcm[inside].mean(axis=0))
    b, _ = window_bias(rate_all[s], c_w, frame_rate)
    return b


def _coning_compensation(spec, m, t_upd, c_imu, t_gyro, rate, increments, h, out_meta, lines):
    """The attitude with the coning drift subtracted (:mod:`sinscli.drift.compensation`);
    what was estimated and subtracted goes to ``out_meta['coning_compensation']``."""
    from sinscli.drift.compensation import compensate, resolve_model, summary_line

    if spec.initial == "reference" or spec.estimate_mounting is not None:
        what = "--initial reference" if spec.initial == "reference" else "--estimate-mounting"
        raise SinsError(f"--coning-compensation: not with {what} (the attitude is refitted "
                        "to the reference after the integration)")
    model = resolve_model(spec.coning_compensation, m.name)
    c, info, _ = compensate(t_upd, c_imu, t_gyro, rate, "increment" if increments else "rate",
                            h, m, model, window_s=spec.coning_window_s)
    out_meta["coning_compensation"] = info
    lines.append(summary_line(info))
    return c

"""Calibrate a session table: the library function behind ``sinscli calibrate``.

Returns the body of the ``calibration`` YAML artefact: the method, the model, units, per
triad the bias, the 3x3 matrix, their standard errors, the residual of every position, the
residual RMS per position before and after calibration, an independent cross-check on
continuous recordings, and, for simulated sessions, the comparison with the truth.
"""

from __future__ import annotations

import numpy as np

from sinscli.calibration.estimators import CalibrationError, Design, get_method
from sinscli.calibration.schedules import Schedule
from sinscli.calibration.session import SESSION_KEY, session_observations, session_schedule, \
    signals
from sinscli.errors import SinsError

MODEL = "U = bias + matrix @ x (x: true input, IMU axes); calibrated x = inv(matrix) @ (U - bias)"
MODEL_G = (MODEL + "; gyro: U = bias + matrix @ w + g_sensitivity @ f (f: calibrated specific "
           "force, m/s^2)")


def _t95(dof):
    if dof is None or dof <= 0:
        return None
    from scipy.stats import t

    return float(t.ppf(0.975, dof))


def axes_of(matrix: np.ndarray) -> dict:
    """Ferraris et al. (1995)'s factorisation ``S = K R`` of a triad's matrix: per sensor
    ``i`` its scale ``k_i = |S_i|`` (output per SI unit of input) and the unit vector
    ``r_i = S_i / k_i`` of its sensitive axis in the calibrated axes, with the angles
    between the sensitive axes (90° for an orthogonal triad)."""
    k = np.linalg.norm(matrix, axis=1)
    r = matrix / k[:, None]
    pairs = {"xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}
    angles = {p: float(np.degrees(np.arccos(np.clip(r[i] @ r[j], -1.0, 1.0))))
              for p, (i, j) in pairs.items()}
    return {"scale": k.tolist(), "axis_directions": r.tolist(),
            "axis_angles_deg": angles}


def _triad_body(te, names, unit):
    res = {n: te.residuals[p].tolist() for p, n in enumerate(names) if te.used[p]}
    r = te.residuals[te.used]
    se_dof = te.dof if te.se_source == "residuals" else None
    return {
        "bias": te.bias.tolist(),
        "matrix": te.matrix.tolist(),
        **(axes_of(te.matrix) if te.matrix_estimated else {}),
        "bias_se": None if te.bias_se is None else te.bias_se.tolist(),
        "matrix_se": None if te.matrix_se is None else te.matrix_se.tolist(),
        "se_source": te.se_source,
        "dof": te.dof,
        # 95 % interval half-width in standard errors: Student's t for residual-based
        # standard errors with few degrees of freedom, 1.96 for scatter-based ones
        "coverage_factor_95": _t95(se_dof) if te.se_source == "residuals" else 1.96,
        "matrix_estimated": te.matrix_estimated,
        "units": {"bias": unit, "matrix": "-", "residuals": unit},
        "residuals": res,
        "residual_rms": float(np.sqrt(np.mean(r ** 2))),
        "notes": list(te.notes),
        **({"residual_se": {"bias_se": te.residual_se[0].tolist(),
                            "matrix_se": te.residual_se[1].tolist()}}
           if te.residual_se is not None else {}),
    }


def _quality(arrays, sections, design: Design, est, kinds):
    """Per position: RMS over samples and axes of (signal - nominal input), raw and
    calibrated (static positions), and |mean(signal) - nominal| for every position."""
    out = {}
    for p, name in enumerate(design.names):
        a, b = sections.ranges[name]
        row = {"kind": kinds[p], "samples": int(b - a), "duration_s": float(design.duration_s[p])}
        for triad, te in est.triads().items():
            u = arrays[triad]
            if u is None:
                continue
            x_nom = (design.f_nom if triad == "accel" else design.w_nom)[p]
            seg = u[a:b]
            before = seg - x_nom
            after = te.calibrated(seg) - x_nom
            q = {"mean_error_before": float(np.linalg.norm(before.mean(axis=0))),
                 "mean_error_after": float(np.linalg.norm(after.mean(axis=0)))}
            if kinds[p] == "static":
                q["rms_before"] = float(np.sqrt(np.mean(before ** 2)))
                q["rms_after"] = float(np.sqrt(np.mean(after ** 2)))
                if triad == "accel":
                    q["norm_error_m_s2"] = float(np.linalg.norm(te.calibrated(seg).mean(axis=0))
                                                 - design.gravity_m_s2)
            row[triad] = q
        out[name] = row
    return out


def _over(err: np.ndarray, se: np.ndarray):
    """err / se, None where the standard error is zero (a noiseless simulation)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        z = np.where(se > 0, err / np.where(se > 0, se, 1.0), np.nan)
    return np.where(np.isnan(z), None, z).tolist()


def _fit_frame(truth: dict) -> dict:
    """The truth of a simulated session in the multipose method's calibrated axes (its
    accelerometer matrix upper triangular): ``S_a = R Q`` (RQ decomposition), so the
    accelerometer's truth is ``R`` and the gyro's ``S_g Qᵀ`` (``G Qᵀ``)."""
    from scipy.linalg import rq

    r, q = rq(np.asarray(truth["accel"]["matrix_platform"], dtype=float))
    sign = np.sign(np.diag(r))
    r, q = r * sign, (q.T * sign).T
    out = {k: dict(v) if isinstance(v, dict) else v for k, v in truth.items()}
    out["accel"]["matrix_platform"] = r
    out["gyro"]["matrix_platform"] = np.asarray(truth["gyro"]["matrix_platform"]) @ q.T
    return out


def _truth(meta, est):
    truth = (meta.get(SESSION_KEY) or {}).get("truth")
    if not isinstance(truth, dict):
        return None
    if est.multipose is not None and "accel" in truth and "gyro" in truth:
        truth = _fit_frame(truth)
    out = {}
    for triad, te in est.triads().items():
        t = truth.get(triad)
        if not t:
            continue
        db = te.bias - np.asarray(t["bias"])
        entry = {"bias_error": db.tolist()}
        if te.bias_se is not None:
            entry["bias_error_over_se"] = _over(db, te.bias_se)
        if te.matrix_estimated:
            dm = te.matrix - np.asarray(t["matrix_platform"])
            entry["matrix_error"] = dm.tolist()
            if te.matrix_se is not None:
                entry["matrix_error_over_se"] = _over(dm, te.matrix_se)
        out[triad] = entry
    out["note"] = "estimates minus truth; the matrix truth is matrix_platform (mounting included)"
    if est.multipose is not None:
        out["note"] += "; multipose: the truth taken into the calibrated axes (frame)"
    return out


def calibrate_table(table, where: str, method: str | None = None,
                    schedule: Schedule | None = None, check_static: bool = True,
                    do_crosscheck: bool = True, no_check=(), g_sensitivity: bool = False):
    """Calibrate an IMU-schema session table.

    The recording's plausibility (:mod:`sinscli.plausibility`: sample rate, gravity at
    rest, the schedule's turns and their directions) is checked before the estimation, the
    estimated scale factors after it (:mod:`sinscli.calibration.sanity`); the first failed
    check not in ``no_check`` is refused.

    Parameters
    ----------
    table : :class:`sinscli.io.Table` (IMU schema with ``section`` labels)
    where : the file name, for messages
    method : estimator name; default the schedule's
    schedule : default the one in the session's metadata
    check_static : refuse static holds whose scatter is far above the noise
    do_crosscheck : run the independent checks when the recording is continuous
    no_check : names of checks to override (``"all"``: every one), recorded in the body
    g_sensitivity : estimate the gyro's g-sensitivity from the static holds
        (:mod:`sinscli.calibration.g_sensitivity`); it replaces the gyro bias

    Returns
    -------
    body : dict, the ``calibration`` artefact body (``plausibility``: every check's status
        and measured figures)
    estimate : :class:`~sinscli.calibration.estimators.Estimate`

    Raises
    ------
    sinscli.plausibility.base.ImplausibleError, CalibrationError
        A failed check (one line with the measured figure and the likely cause).
    """
    from sinscli.calibration.sanity import scale_factor_check, session_plausibility
    from sinscli.plausibility.base import enforce, located

    try:
        if schedule is None:
            schedule = session_schedule(table.meta)
        name = method or schedule.method
        m = get_method(name)
        if (name == "multipose") != (schedule.method == "multipose"):
            raise CalibrationError(
                f"method {name} on schedule {schedule.spec.name} (method "
                f"{schedule.method}): the multipose method finds its own poses and takes a "
                "multipose schedule, which no other method can use")
        if name == "multipose":
            return _calibrate_multipose(table, where, schedule, m, no_check, g_sensitivity)
        plausibility = session_plausibility(table, schedule, where, no_check)
        obs, sections = session_observations(table, schedule, check_static)
    except SinsError as exc:
        raise exc.located(where)
    try:
        design = Design.from_schedule(schedule, obs.duration_s, where, name)
        est = m.estimate(obs, design)
        if g_sensitivity:
            _hold_g_sensitivity(est, obs, design, where)
        plausibility.update(enforce(located([scale_factor_check(est, table.meta)], where),
                                    no_check))
    except SinsError as exc:
        if method is not None and method != schedule.method:
            # the method asked for is not the schedule's: say so beside what failed
            exc.message += (f" [with <<method>> {method} on schedule {schedule.spec.name}, "
                            f"whose method is {schedule.method}]")
            exc.args = (exc.message,)
        raise
    units = table.units
    gyro, accel, dt = signals(table)
    arrays = {"gyro": gyro, "accel": accel}
    body = _body(name, schedule, units, list(design.names), plausibility, est,
                 bool(schedule.spec.site.earth_rate))
    body["positions"] = _quality(arrays, sections, design, est, schedule.kinds)
    if "accel" in body:
        norm = [row["accel"]["norm_error_m_s2"] for row in body["positions"].values()
                if "norm_error_m_s2" in row.get("accel", {})]
        if norm:
            body["accel"]["hold_norm_error"] = {
                "rms_m_s2": float(np.sqrt(np.mean(np.square(norm)))),
                "max_abs_m_s2": float(np.max(np.abs(norm))),
                "what": "|calibrated mean specific force| - g over the static holds"}
    truth = _truth(table.meta, est)
    if truth is not None:
        body["truth_comparison"] = truth
    if do_crosscheck and est.accel is not None and est.gyro is not None and accel is not None:
        t = table.data["t"].to_numpy(dtype=float)
        steps = np.diff(t)
        static = [n for n, k in zip(design.names, schedule.kinds) if k == "static"]
        if steps.size and steps.max() < 1.5 * dt and est.gyro.matrix_estimated:
            from sinscli.calibration.crosscheck import crosscheck

            idx = [design.names.index(n) for n in static]
            body["crosscheck"] = crosscheck(gyro, accel, dt, sections.ranges, static, est.accel,
                                            est.gyro, schedule.gravity_m_s2, obs.gyro_std[idx])
        else:
            body["crosscheck"] = {"skipped": "the recording has time gaps between sections "
                                             "(a simulated session) or no gyro matrix"}
    return body, est


def _nominal_scales(meta: dict) -> tuple[float | None, float | None]:
    """Counts per m/s² and per rad/s of a raw record's nominal sensitivities (metadata
    ``raw``), None where not given or the outputs are not raw."""
    from sinscli.sensors.counts import nominal_scale

    return nominal_scale(meta, "accel"), nominal_scale(meta, "gyro")


def _hold_g_sensitivity(est, obs, design: Design, where: str) -> None:
    """Replace the gyro bias by the joint fit of bias and g-sensitivity over the static
    holds (:func:`~sinscli.calibration.g_sensitivity.fit_g_sensitivity`); a Ferraris gyro
    matrix is then re-estimated from the turns less ``G f`` over each turn."""
    from sinscli.calibration.g_sensitivity import fit_g_sensitivity

    g, a = est.gyro, est.accel
    if g is None or a is None:
        raise CalibrationError(f"{where}: the gyro g-sensitivity needs both triads "
                               "calibrated", option="g_sensitivity")
    static = design.index("static")
    f = a.calibrated(obs.accel)                                        # (P, 3)
    known = obs.gyro - np.einsum("ij,pj->pi", g.matrix, design.w_nom)
    bias, gs, bias_se, g_se, _ = fit_g_sensitivity(known[static], f[static], where)
    g.bias, g.bias_se, g.g_sensitivity, g.g_sensitivity_se = bias, bias_se, gs, g_se
    turns = design.index("turn")
    if est.method == "ferraris" and turns.size:
        theta = design.w_nom[turns] * design.duration_s[turns, None]
        pinv = theta @ np.linalg.inv(theta.T @ theta)
        phi = (obs.gyro[turns] - bias - f[turns] @ gs.T) * design.duration_s[turns, None]
        g.matrix = np.einsum("mi,mj->ij", phi, pinv)
    g.residuals = np.where(g.used[:, None], obs.gyro - bias - f @ gs.T
                           - np.einsum("ij,pj->pi", g.matrix, design.w_nom), np.nan)
    g.notes.append("bias and g-sensitivity fitted together over the static holds")


def _body(method: str, schedule, units: dict, names: list, plausibility: dict, est,
          earth_rate: bool) -> dict:
    """The calibration artefact's head and one entry per estimated triad."""
    body = {
        "method": method,
        "schedule": schedule.spec.name,
        "model": MODEL,
        "units": {"accel": units.get("accel_x"), "gyro": units.get("gyro_x")},
        "gravity_m_s2": schedule.gravity_m_s2,
        "earth_rate_in_model": earth_rate,
        "latitude_rad": schedule.spec.site.latitude,
        "positions_used": names,
        "plausibility": plausibility,
    }
    for triad, te in est.triads().items():
        body[triad] = _triad_body(te, names, units.get(f"{triad}_x"))
    _g_body(body, est)
    return body


def _g_body(body: dict, est) -> None:
    te = est.gyro
    gs = getattr(te, "g_sensitivity", None) if te is not None else None
    if gs is None:
        return
    se = te.g_sensitivity_se
    unit = body["gyro"]["units"]["bias"]
    body["gyro"]["g_sensitivity"] = np.asarray(gs).tolist()
    body["gyro"]["g_sensitivity_se"] = None if se is None else np.asarray(se).tolist()
    body["gyro"]["units"]["g_sensitivity"] = f"{unit} per m/s^2"
    body["model"] = MODEL_G


def _calibrate_multipose(table, where, schedule, method, no_check, g_sensitivity=False):
    """The multipose method: poses found in the samples, not read from section labels."""
    from sinscli.calibration.estimators.base import Observations
    from sinscli.calibration.sanity import scale_factor_check, session_plausibility
    from sinscli.plausibility.base import enforce, located

    gyro, accel, dt = signals(table)
    if accel is None:
        raise CalibrationError(f"{where}: no accel columns: the multipose method calibrates "
                               "the accelerometers first and the gyros against them")
    a0, g0 = _nominal_scales(table.meta)
    plausibility = session_plausibility(table, schedule, where, no_check)
    obs = Observations(names=(), duration_s=np.zeros(0),
                       samples={"gyro": gyro, "accel": accel, "fs": 1.0 / dt,
                                "accel_scale0": a0, "gyro_scale0": g0,
                                "g_sensitivity": g_sensitivity})
    design = Design("multipose", (), (), (), np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0),
                    schedule.gravity_m_s2, tuple(schedule.spec.triads), where,
                    schedule.spec.initial_rest_s)
    try:
        est = method.estimate(obs, design)
    except SinsError as exc:
        raise exc.located(where)
    fit = est.multipose
    plausibility.update(enforce(located([scale_factor_check(est, table.meta)], where),
                                no_check))
    names = ["rest"] + [f"pose_{i:02d}" for i in range(1, len(fit.poses))]
    units = table.units
    body = _body("multipose", schedule, units, names, plausibility, est, False)
    body["accel"]["units"]["residuals"] = "m/s^2"
    body["gyro"]["units"]["residuals"] = "rad"
    body["gyro"]["residuals"] = {n: float(a) for n, a in zip(names[1:], fit.direction_after)}
    body["gyro"]["residual_rms"] = float(np.sqrt(np.mean(fit.direction_after ** 2)))
    body["multipose"] = {
        "initial_rest_s": float(schedule.spec.initial_rest_s),
        "poses_found": len(fit.poses) - 1,
        "threshold_factor": fit.threshold_factor,
        "threshold_scan": fit.scan,
        "norm_error_rms_m_s2": float(np.sqrt(np.mean(fit.norm_error ** 2))),
        "norm_error_max_m_s2": float(np.max(np.abs(fit.norm_error))),
        "gravity_direction_residual_rms_rad": {
            "before": float(np.sqrt(np.mean(fit.direction_before ** 2))),
            "after": float(np.sqrt(np.mean(fit.direction_after ** 2))),
            "note": "angle between the gravity direction carried through each hand motion by "
                    "the integrated gyro and the one measured at the next pose; before: the "
                    "gyro outputs at their nominal (or scanned) scale, bias removed",
        },
        "frame": "calibrated axes: z along the accelerometer's z sensitive axis, y in the "
                 "plane of its y and z axes (accelerometer matrix upper triangular)",
    }
    body["positions"] = {
        n: {"kind": "static", "rows": [int(a), int(b)], "samples": int(b - a),
            "t_start_s": float(a * dt), "duration_s": float((b - a) * dt),
            "accel": {"norm_error_m_s2": float(e)}}
        for n, (a, b), e in zip(names, fit.poses, fit.norm_error)}
    truth = _truth(table.meta, est)
    if truth is not None:
        body["truth_comparison"] = truth
    return body, est

"""The Python API of sinscli: what the command line does, as functions that take and
return numpy / pandas objects and the typed artefacts of :mod:`sinscli.artefacts`.

    import sinscli
    session = sinscli.import_recording("configs/real/example_ferraris_session.csv",
                                       "configs/real/ferraris_mapping.yaml")
    cal = sinscli.calibrate(session)                 # -> Calibration
    rec = cal.apply(session)                         # -> Record, calibrated
    al = sinscli.align(rec, latitude_deg=49.6)       # -> Alignment
    att = sinscli.integrate(rec, alignment=al, rate_to_increment="cubic",
                            window=(al.window.t_start_s, rec.t[-1]))   # -> Attitude

Every function writes nothing: save what you want with the artefacts' ``save``. Errors are
:class:`sinscli.errors.SinsError` with the fields at fault — ``option`` (the keyword of the
function), ``key``, ``file``, ``column``, ``value`` — so that a caller can tell what to fix;
the command line maps ``option`` to its flag (``bias_window`` -> ``--bias-window``).
Simulations and sweeps: :mod:`sinscli.api_simulate` (re-exported here and by ``sinscli``).
Units are SI (s, rad, rad/s, m/s²) except where a name says ``_deg``.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from sinscli.alignment.artefact import Alignment
from sinscli.api_simulate import (CalibrationSession, load_settings, simulate_calibration,
                                  simulate_motion, simulate_stand, sweep_coning)
from sinscli.artefacts import Attitude, Calibration, Record
from sinscli.errors import SinsError

__all__ = ["Alignment", "Attitude", "Calibration", "CalibrationSession", "Record", "align",
           "calibrate", "import_recording", "integrate", "load_settings", "noise", "noise_terms",
           "simulate_calibration", "simulate_motion", "simulate_stand", "sweep_coning"]


def import_recording(path, mapping=None, *, no_check=(), sort: bool = False,
                     split_gaps: bool = False, fill_gaps: int | None = None,
                     topic: str | None = None):
    """Read a recording (CSV in any dialect, a NumPy ``.npz``, or a ROS bag) through a YAML
    mapping.

    Parameters
    ----------
    path : str or Path, the recording; None for a mapping that names one file per
        sensor (``files``, :mod:`sinscli.recordings`).
    mapping : str or Path, its mapping (columns or arrays, units, sample rate or time
        column, sections, schedule; ``configs/real/*_mapping.yaml``); optional for a ROS
        bag (a ``.bag``, ``.db3`` or ``.mcap`` file or a ROS 2 bag folder: its
        ``sensor_msgs/Imu`` topic, :mod:`sinscli.recordings.rosbag`).
    no_check : iterable of str, plausibility checks to override (``"all"``: every one).
    sort : sort rows by time instead of refusing rows out of order.
    split_gaps : split the record at gaps in its time stamps instead of refusing them.
    fill_gaps : fill gaps of at most this many missing samples by linear interpolation,
        the rows flagged 1 in column ``filled`` and listed in metadata
        ``time_base.filled`` [default: the mapping's ``time_base.fill_gaps``, 0].
    topic : str, a ROS bag's IMU topic (default: its only ``sensor_msgs/Imu`` topic).

    Returns
    -------
    Record, or list of Record
        The record in SI (gyro rad/s or rad, accelerometers m/s² or m/s) with its time
        base fitted; a list, one per segment, when it is split at gaps (``split_gaps`` or
        the mapping's ``time_base.gaps: split``).

    Raises
    ------
    SinsError
        Naming the file and the column, array or key at fault with the measured figure.
    """
    from sinscli.calibration.session import import_schedule
    from sinscli.recordings.importer import import_recording as _import

    if fill_gaps is not None and (isinstance(fill_gaps, bool) or not isinstance(fill_gaps, int)
                                  or fill_gaps < 0):
        raise SinsError(f"must be a whole number of samples >= 0, got {fill_gaps!r}",
                        option="fill_gaps")
    tables = _import(path, mapping, no_check, sort=sort, split=split_gaps,
                     resolve_schedule=import_schedule, fill_gaps=fill_gaps, topic=topic)
    records = [Record(t.data, {**t.meta, "units": t.units}) for t in tables]
    split = split_gaps or tables[0].meta["mapping_config"]["time_base"]["gaps"] == "split"
    return records if split else records[0]


def calibrate(record, *, method: str | None = None, schedule=None,
              check_static: bool = True, no_check=(), g_sensitivity: bool = False
              ) -> Calibration:
    """Estimate calibration coefficients from a calibration session.

    Parameters
    ----------
    record : Record or path of an IMU Parquet, a session with ``section`` labels and its
        schedule in the metadata (``simulate_calibration``, or ``import_recording`` with a
        mapping that names the schedule).
    method : estimator name (``sinscli.calibration.names.METHOD_NAMES``) [default: the
        schedule's].
    schedule : path of a schedule YAML, or a ``Schedule``, instead of the session's.
    check_static : refuse static holds far noisier than the noise.
    no_check : plausibility checks to override (``"all"``: every one; ``"scale-factor"``).
    g_sensitivity : also estimate the gyro's g-sensitivity (3 × 3, output per m/s²) from
        the static holds; applied wherever the calibration is.

    Returns
    -------
    Calibration
        Per triad the bias B (3,) (rad/s, m/s², or counts) and the matrix K (3, 3) of
        ``U = B + K x``, their standard errors, residuals per position and the checks.
    """
    from sinscli.calibration.calibrate import calibrate_table
    from sinscli.pipeline.calibration import layout

    rec = Record.of(record)
    where = str(rec.path) if rec.path is not None else "session"
    if isinstance(schedule, (str, Path)):
        from sinscli.calibration.schedules import load_schedule

        schedule = load_schedule(schedule)
    body, _ = calibrate_table(rec.table, where, method, schedule, check_static=check_static,
                              no_check=tuple(no_check), g_sensitivity=g_sensitivity)
    session = None if rec.path is None else str(rec.path)
    return Calibration.from_body(body, session=session, layout=layout(rec.meta))


def align(record, *, latitude_deg: float | None = None, window=None,
          heading: str | None = None, heading_deg: float | None = None, config=None,
          overrides: dict | None = None) -> Alignment:
    """Initial attitude on a static window: leveling, then gyrocompassing.

    Parameters
    ----------
    record : Record or path of an IMU Parquet; raw counts only with a calibration (the
        config's ``calibration``, applied before leveling unless the record is calibrated).
    latitude_deg : site latitude, degrees [default: the config's, else the record's].
    window : (t0, t1) s of the record's stamps [default: the static window detected].
    heading : ``"auto"`` (gyrocompass when well conditioned, else heading unknown),
        ``"gyrocompass"`` (refuse instead) or ``"unknown"`` (level only).
    heading_deg : a known compass heading (deg, clockwise from north) instead.
    config : an ``AlignmentConfig``, a dict or the path of a YAML
        (``configs/alignment/*.yaml``: detector, gyrocompass, sensor errors).
    overrides : dict of config keys over ``config`` (dotted paths as nested dicts).

    Returns
    -------
    Alignment
        ``dcm`` (3, 3) body -> reference, ``quaternion`` (4,), ``euler`` (3,) rad
        ``[yaw, pitch, roll]``, ``heading`` (gyrocompass | given | unknown; yaw 0 when
        unknown), ``gyro_bias`` (3,) rad/s, ``window``, ``expected_accuracy`` (rad, 1σ).
    """
    from sinscli.alignment import AlignmentConfig, align_table

    given = {k: v for k, v in (("latitude_deg", latitude_deg),
                               ("window", None if window is None else list(window)),
                               ("given_heading_deg", heading_deg), ("heading", heading))
             if v is not None}
    cfg = load_settings(AlignmentConfig, config, overrides, given)
    rec = Record.of(record)
    where = str(rec.path) if rec.path is not None else "record"
    rec, applied = _calibrated_for_alignment(rec, cfg.calibration, where)
    result = align_table(rec.table, cfg, where)
    return dataclasses.replace(result, calibration=applied)


def _calibrated_for_alignment(rec: Record, calibration, where: str):
    """(record, ``{file, digest}`` or None): the record corrected by ``calibration`` (a
    path) unless it already is. Leveling on uncorrected accelerometers would tilt the
    attitude by bias/g (0.5 m/s² of a MEMS triad: 3°), and the gyro bias measured there
    would be the raw one, which a calibrated integration removes a second time."""
    from sinscli.pipeline.calibration import calibration_digest, load_calibration

    meta = rec.meta
    if meta.get("calibrated") is True:
        done = dict(meta.get("calibration") or {})
        if done.get("digest") is None and done.get("file") and Path(done["file"]).is_file():
            try:                         # calibrated before digests were recorded
                done["digest"] = calibration_digest(load_calibration(done["file"]))
            except SinsError:
                pass
        if calibration is not None and done.get("digest") is not None:
            digest = calibration_digest(load_calibration(calibration))
            if digest != done["digest"]:
                raise SinsError(f"{where} is calibrated by {done.get('file')}, whose "
                                f"coefficients differ from {calibration}'s: give the "
                                "calibration the record was corrected by, or the raw record",
                                option="calibration", value=str(calibration))
        return rec, {"file": done.get("file"), "digest": done.get("digest")}
    if calibration is None:
        return rec, None
    rec = Calibration.load(calibration).apply(rec, where)
    info = rec.meta["calibration"]
    return rec, {"file": info["file"], "digest": info["digest"]}


def noise(record, *, window=None, sections=None, detect: bool = False, config=None,
          overrides: dict | None = None):
    """Overlapping Allan deviation of every axis of a static record and its noise terms.

    Parameters
    ----------
    record : Record or path of an IMU Parquet (a path is read in chunks: any length).
    window : (t0, t1) s; sections : labels to pool; detect : the longest static stretch
        (at most one of the three; default the whole record).
    config : a ``NoiseConfig``, a dict or a YAML path (``configs/noise/*.yaml``).
    overrides : dict of config keys over ``config``.

    Returns
    -------
    sinscli.noise.analysis.NoiseResult
        ``curve`` (DataFrame: τ s, Allan deviation per axis with its interval), ``units``,
        ``meta`` and ``body`` (the terms: angle / velocity random walk, bias instability,
        … each with value, std, unit and τ range; ``body['gyro']['x']['arw']``).
    """
    from sinscli.noise.analysis import NoiseConfig, analyse

    given = {k: v for k, v in (("window", None if window is None else list(window)),
                               ("sections", list(sections) if sections else None),
                               ("detect", detect or None)) if v is not None}
    cfg = load_settings(NoiseConfig, config, overrides, given)
    if isinstance(record, (str, Path)):
        return analyse(record, cfg)
    rec = Record.of(record)
    if rec.path is not None and Path(rec.path).is_file():
        return analyse(rec.path, cfg)
    import tempfile

    with tempfile.TemporaryDirectory(prefix="sinscli-noise-") as tmp:
        return analyse(Record(rec.data, rec.meta).save(Path(tmp) / "record.parquet"), cfg)


#: :func:`noise` under the name ``sinscli`` gives it: ``sinscli.noise`` is the package of the
#: Allan-variance code, which an import of any of its modules binds on ``sinscli``
noise_terms = noise


def _given(obj, cls, name: str):
    """A calibration or alignment as the pipeline takes it: the file it was read from or
    saved to (so messages name it), else the object itself (a calibration: its document,
    with its session's sensor layout when it was made in memory)."""
    if obj is None or isinstance(obj, (str, Path)):
        return obj
    if not isinstance(obj, cls):
        raise SinsError(f"expected a {cls.__name__} or a path, got {type(obj).__name__}",
                        option=name)
    if obj.path is not None and Path(obj.path).is_file():
        return obj.path
    if isinstance(obj, Calibration):
        return obj.body if obj.layout is None or isinstance(obj.body.get("layout"), dict) \
            else {**obj.body, "layout": obj.layout}
    return obj


def integrate(record, method: str = "SAKS3h4", *, calibration=None, alignment=None,
              alignment_bias: bool = False, initial: str | None = None,
              initial_euler_deg=None, initial_quaternion=None, initial_dcm=None,
              bias_window=None, mounting_euler_deg=None, estimate_mounting=None,
              earth_rate: bool = False, latitude_deg: float | None = None,
              rate_to_increment: str | None = None, section: str | None = None, window=None,
              columns=None, every: int = 1, coning_compensation: str | None = None,
              coning_window_s: float = 1.0) -> Attitude:
    """Attitude from a record's gyro outputs by an integration method: the pipeline of
    ``sinscli integrate`` (the same loop and results) on a record in memory.

    Parameters
    ----------
    record : Record or path of an IMU Parquet.
    method : a method of the registry (``sinscli methods``), e.g. ``"SAKS3h4"``.
    calibration : Calibration or path of a calibration YAML, applied first.
    alignment : Alignment or path: the initial attitude (the integration must start on
        its window: give ``window`` from its start).
    alignment_bias : remove the alignment's gyro bias (rad/s) from the gyros.
    initial : ``"truth"``, ``"level"`` or ``"reference"`` [default: level, zero yaw].
    initial_euler_deg : (3,) yaw, pitch, roll, degrees; initial_quaternion : (4,) scalar
        first; initial_dcm : (9,) or (3, 3) body -> reference — the body's attitude.
    bias_window : (t0, t1) s, a static window whose mean gyro rate is removed as a bias.
    mounting_euler_deg : (3,) degrees, the body's attitude relative to the IMU.
    estimate_mounting : (t0, t1) s, estimate the mounting against the reference attitude.
    earth_rate : integrate relative to the geographic frame (needs ``latitude_deg`` or an
        alignment); latitude_deg : degrees.
    rate_to_increment : ``"cubic"`` or ``"trapezoid"``: rate samples into increments for
        an increment method.
    section : a section label, or window : (t0, t1) s — integrate only that span.
    columns : iterable of column names or groups (time, quaternion, euler, dcm, errors,
        ref_errors) [default: time, quaternion, euler and the errors available].
    every : keep every K-th update (the initial attitude is update 0).
    coning_compensation : ``"law"`` or the path of a ``sweep_coning`` fits YAML.
    coning_window_s : sliding window of the coning estimate, s.

    Returns
    -------
    Attitude
        (n,) instants ``t`` s; ``quaternion`` (n, 4); ``euler`` (n, 3) rad and
        ``euler_deg``; errors against truth or reference (rad) where the record has one;
        ``meta`` (method, frame, initial attitude, calibration, bias…); ``lines`` (what
        ``sinscli integrate`` prints).
    """
    import numpy as np

    from sinscli.integrators.attitude_table import columns_named
    from sinscli.pipeline import PipelineSpec, run_pipeline

    want = None if columns is None else columns_named([columns] if isinstance(columns, str)
                                                      else columns)
    rec = Record.of(record)
    where = str(rec.path) if rec.path is not None else "record"

    def flat(v):
        return None if v is None else tuple(np.asarray(v, dtype=float).ravel())

    spec = PipelineSpec(
        method=method, initial=initial, initial_euler_deg=flat(initial_euler_deg),
        initial_quaternion=flat(initial_quaternion), initial_dcm=flat(initial_dcm),
        alignment=_given(alignment, Alignment, "alignment"), alignment_bias=alignment_bias,
        calibration=_given(calibration, Calibration, "calibration"),
        bias_window=None if bias_window is None else tuple(bias_window),
        mounting_euler_deg=flat(mounting_euler_deg),
        estimate_mounting=None if estimate_mounting is None else tuple(estimate_mounting),
        earth_rate=earth_rate, latitude_deg=latitude_deg, rate_to_increment=rate_to_increment,
        section=section, window=None if window is None else tuple(float(v) for v in window),
        coning_compensation=coning_compensation, coning_window_s=coning_window_s,
        columns=want, every=every)
    df, units, meta, lines = run_pipeline(rec.table, spec, where)
    meta.update({"source": where, "earth_rate": earth_rate,
                 "units": {c: units[c] for c in df.columns if c in units}})
    return Attitude(df, meta, lines)

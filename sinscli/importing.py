"""CSV recordings -> the IMU Parquet schema, through a small YAML mapping.

A mapping says which CSV columns hold the gyro and accelerometer outputs, in which units,
how time is given (a sample rate, or a time column and its unit), where the section labels
come from (a column, or a JSON file ``{label: {start, end}}`` of row ranges, 0-based, end
exclusive), and optionally the calibration schedule the recording followed. Paths in a
mapping are relative to the mapping file. Example (``configs/real/ferraris_mapping.yaml``)::

    columns: {gyro: [gyr_x, gyr_y, gyr_z], accel: [acc_x, acc_y, acc_z]}
    gyro_unit: deg/s
    accel_unit: m/s^2
    sample_rate_hz: 102.4
    sections_json: example_ferraris_session_list.json
    schedule: ../calibration/ferraris.yaml

Units: gyro ``rad/s``, ``deg/s`` (rates), ``rad``, ``deg`` (angle increments per sample) or
``raw``; accelerometer ``m/s^2``, ``g``, ``mg`` (of standard gravity,
:data:`sinscli.earth.STANDARD_GRAVITY_M_S2`) (specific force), ``m/s`` (velocity increments) or ``raw``. Everything is stored in SI.

The declared units must fit the data (:mod:`sinscli.plausibility`): an IMU-like sample
rate, the local gravity at rest, the schedule's turns in size and direction. A recording
that fails a check is refused before anything is written, naming the measured figure and
the unit that would fit, unless the check is overridden; every check's figures go into the
metadata under ``plausibility``.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sinscli.config import load_config, spec, to_dict
from sinscli.earth import STANDARD_GRAVITY_M_S2 as G_N
from sinscli.errors import ArtefactError, ConfigError
from sinscli.io.atomic import require_file
from sinscli.io.schemas import ACCEL, ACCEL_KIND_UNITS, GYRO, GYRO_KIND_UNITS, SECTION, T

#: a CSV's gyro unit (mapping ``gyro_unit``) -> (gyro kind, factor to the kind's SI unit);
#: the SI unit of each kind is :data:`sinscli.io.schemas.GYRO_KIND_UNITS`
CSV_GYRO_UNITS = {"rad/s": ("rate", 1.0), "deg/s": ("rate", math.pi / 180.0),
                  "rad": ("increment", 1.0), "deg": ("increment", math.pi / 180.0),
                  "raw": ("raw", 1.0)}
#: a CSV's accelerometer unit (mapping ``accel_unit``) -> (accelerometer kind, factor to
#: the kind's SI unit, :data:`sinscli.io.schemas.ACCEL_KIND_UNITS`)
CSV_ACCEL_UNITS = {"m/s^2": ("specific_force", 1.0), "g": ("specific_force", G_N),
                   "mg": ("specific_force", 1e-3 * G_N), "m/s": ("increment", 1.0),
                   "raw": ("raw", 1.0)}
#: a CSV's time unit (mapping ``time_unit``) -> factor to s
TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "ns": 1e-9}


@dataclass(frozen=True)
class ColumnMap:
    gyro: tuple[str, ...] = spec()
    accel: tuple[str, ...] | None = None
    time: str | None = None
    section: str | None = None


@dataclass(frozen=True)
class Mapping:
    columns: ColumnMap = spec()
    gyro_unit: str = spec(choices=tuple(CSV_GYRO_UNITS))
    accel_unit: str = spec("m/s^2", choices=tuple(CSV_ACCEL_UNITS))
    sample_rate_hz: float | None = spec(None, gt=0.0)
    time_unit: str = spec("s", choices=tuple(TIME_UNITS))
    sections_json: str | None = None
    schedule: str | None = None
    schedule_overrides: dict = field(default_factory=dict)
    static_factor: float | None = spec(None, gt=1.0,
                                       doc="a static hold's sample std may be at most this "
                                           "times the quietest hold's")
    description: str = ""
    source: str = ""

    def __post_init__(self):
        if len(self.columns.gyro) != 3:
            raise ValueError("columns.gyro needs 3 column names")
        if self.columns.accel is not None and len(self.columns.accel) != 3:
            raise ValueError("columns.accel needs 3 column names")
        if (self.sample_rate_hz is None) == (self.columns.time is None):
            raise ValueError("give exactly one of sample_rate_hz and columns.time")
        if self.sections_json is not None and self.columns.section is not None:
            raise ValueError("give sections_json or columns.section, not both")


def load_mapping(path: Path | str) -> Mapping:
    return load_config(path, Mapping)


def read_sections_json(path: Path, n_rows: int) -> np.ndarray:
    """Section labels per row from ``{label: {start, end}}`` (end exclusive); refuses ranges
    outside the recording and ranges that overlap."""
    if not path.exists():
        raise ArtefactError(f"{path}: no such file (sections_json of the mapping)")
    if path.is_dir():
        raise ArtefactError(f"{path}: is a folder (sections_json of the mapping must be a file)")
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ArtefactError(f"{path}: not valid JSON ({exc})") from None
    if not isinstance(doc, dict):
        raise ArtefactError(f"{path}: expected an object {{label: {{start, end}}}}")
    ranges = []
    for label, r in doc.items():
        if not (isinstance(r, dict) and isinstance(r.get("start"), int)
                and isinstance(r.get("end"), int)):
            raise ArtefactError(f"{path}: section {label!r} needs integer 'start' and 'end'")
        a, b = r["start"], r["end"]
        if not 0 <= a < b <= n_rows:
            raise ArtefactError(f"{path}: section {label!r} [{a}, {b}) is not within the "
                                f"recording's {n_rows} rows")
        ranges.append((a, b, str(label)))
    ranges.sort()
    for (a1, b1, l1), (a2, b2, l2) in zip(ranges[:-1], ranges[1:]):
        if a2 < b1:
            raise ArtefactError(f"{path}: sections {l1!r} [{a1}, {b1}) and {l2!r} [{a2}, {b2}) "
                                "overlap")
    labels = np.full(n_rows, "", dtype=object)
    for a, b, label in ranges:
        labels[a:b] = label
    return labels


def _numeric(df, name: str, where: str) -> np.ndarray:
    import pandas as pd

    col = pd.to_numeric(df[name], errors="coerce").to_numpy(dtype=float)
    bad = ~np.isfinite(col)
    if bad.any():
        row = int(np.argmax(bad))
        raise ArtefactError(f"{where}: column {name!r} has {int(bad.sum())} missing or "
                            f"non-numeric value(s), first at data row {row} "
                            f"({df[name].iloc[row]!r})")
    return col


def import_csv(csv_path: Path | str, mapping_path: Path | str, no_check=()):
    """Read a CSV recording through a mapping, refusing one whose declared units do not
    fit its data (:mod:`sinscli.plausibility`).

    Parameters
    ----------
    csv_path, mapping_path : the recording and its YAML mapping
    no_check : names of plausibility checks to override (``"all"`` for every one); a
        check that fails anyway is recorded as overridden

    Returns
    -------
    data : pandas.DataFrame (IMU schema)
    units : dict column -> unit
    meta : dict (gyro_kind, accel_kind, sample_interval_s, source, ``plausibility``: each
        check's status and measured figures, and ``calibration_session`` when the mapping
        names a schedule)

    Raises
    ------
    sinscli.plausibility.base.ImplausibleError
        A check failed and was not overridden (one line: the measured figure, the key that
        declared the unit, the unit that would fit).
    """
    import pandas as pd

    csv_path, mapping_path = Path(csv_path), Path(mapping_path)
    mapping = load_mapping(mapping_path)
    base = mapping_path.parent
    require_file(csv_path, "a CSV file")
    try:
        df = pd.read_csv(csv_path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise ArtefactError(f"{csv_path}: not a readable CSV ({str(exc).splitlines()[0]})") from None
    cols = mapping.columns
    wanted = [("columns.gyro", c) for c in cols.gyro]
    wanted += [("columns.accel", c) for c in cols.accel or ()]
    wanted += [("columns.time", cols.time)] if cols.time else []
    wanted += [("columns.section", cols.section)] if cols.section else []
    for key, name in wanted:
        if name not in df.columns:
            raise ArtefactError(f"{csv_path}: no column {name!r} (mapping {mapping_path} {key}); "
                                f"the CSV has {', '.join(map(str, df.columns))}")
    n = len(df)
    if n < 2:
        raise ArtefactError(f"{csv_path}: {n} data row(s), need at least 2")
    source = f"mapping {mapping_path}"
    if cols.time:
        t = _numeric(df, cols.time, str(csv_path)) * TIME_UNITS[mapping.time_unit]
        steps = np.diff(t)
        if (steps <= 0).any():
            row = int(np.argmax(steps <= 0)) + 1
            raise ArtefactError(f"{csv_path}: time column {cols.time!r} is not strictly "
                                f"increasing (at data row {row})")
        dt = float(np.median(steps))
        t = t - t[0]
    else:
        dt = 1.0 / mapping.sample_rate_hz
        t = np.arange(n) * dt
    g_kind, g_factor = CSV_GYRO_UNITS[mapping.gyro_unit]
    data = pd.DataFrame({T: t})
    for target, name in zip(GYRO, cols.gyro):
        data[target] = _numeric(df, name, str(csv_path)) * g_factor
    units = {T: "s", **{c: GYRO_KIND_UNITS[g_kind] for c in GYRO}}
    meta = {"gyro_kind": g_kind, "sample_interval_s": dt, "frame": "enu-rfu",
            "calibrated": False, "source": str(csv_path), "mapping": str(mapping_path),
            "mapping_config": to_dict(mapping)}
    a_kind = "specific_force"
    if cols.accel:
        a_kind, a_factor = CSV_ACCEL_UNITS[mapping.accel_unit]
        for target, name in zip(ACCEL, cols.accel):
            data[target] = _numeric(df, name, str(csv_path)) * a_factor
        units.update({c: ACCEL_KIND_UNITS[a_kind] for c in ACCEL})
    meta["accel_kind"] = a_kind
    if mapping.sections_json is not None:
        data[SECTION] = read_sections_json(base / mapping.sections_json, n)
        units[SECTION] = "-"
    elif cols.section is not None:
        lab = df[cols.section]
        data[SECTION] = np.where(lab.isna(), "", lab.astype(str)).astype(object)
        units[SECTION] = "-"
    schedule = None
    if mapping.schedule is not None:
        from sinscli.calibration.schedules import ScheduleSpec, resolve
        from sinscli.calibration.session import SESSION_KEY

        path = base / mapping.schedule
        if not path.exists():
            raise ConfigError(f"{mapping_path}: schedule {mapping.schedule!r}: no such file {path}")
        sched_spec = load_config(path, ScheduleSpec, mapping.schedule_overrides)
        schedule = resolve(sched_spec, str(path))    # validate now, not at calibration time
        session = {"schedule": to_dict(sched_spec)}
        if mapping.static_factor is not None:
            session["static_factor"] = mapping.static_factor
        meta[SESSION_KEY] = session
    meta["plausibility"] = _plausibility(csv_path, mapping, source, data, dt, g_kind, a_kind,
                                         schedule, no_check)
    return data, units, meta


def _plausibility(csv_path, mapping: Mapping, source: str, data, dt: float, g_kind: str,
                  a_kind: str, schedule, no_check) -> dict:
    """Run every plausibility check on the imported (SI) data; see :func:`import_csv`."""
    from sinscli.plausibility.base import Declared, enforce
    from sinscli.plausibility.recording import Recording, check_recording

    cols = mapping.columns
    if cols.time:
        rate_key = f"time column {cols.time!r}"
        time = Declared(mapping.time_unit, "time_unit", source, dict(TIME_UNITS))
    else:
        rate_key, time = f"sample_rate_hz ({source})", None
    gyro = data[list(GYRO)].to_numpy(dtype=float)
    gyro = gyro / dt if g_kind == "increment" else gyro
    accel = None
    if cols.accel:
        accel = data[list(ACCEL)].to_numpy(dtype=float)
        accel = accel / dt if a_kind == "increment" else accel
    rec = Recording(
        where=str(csv_path), dt=dt, rate_key=rate_key, time=time, gyro=gyro,
        gyro_unit=Declared.from_table(mapping.gyro_unit, "gyro_unit", source, CSV_GYRO_UNITS,
                                      dt),
        accel=accel,
        accel_unit=Declared.from_table(mapping.accel_unit, "accel_unit", source,
                                       CSV_ACCEL_UNITS, dt),
        labels=data[SECTION].to_numpy() if SECTION in data else None, schedule=schedule)
    return enforce(check_recording(rec), no_check)

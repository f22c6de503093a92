"""Table schemas: column names, dtypes, allowed units, and cross-checks on the metadata.

Each schema is declared once, completely, beside the code that produces it: the IMU
record here (simulation, import and calibration sessions all write it), the others in
the modules of :data:`SCHEMA_MODULES`, which register theirs when imported. A table may
hold only its schema's columns.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

from sinscli.errors import ArtefactError

T = "t"
GYRO = ("gyro_x", "gyro_y", "gyro_z")
ACCEL = ("accel_x", "accel_y", "accel_z")
SECTION = "section"
#: truth attitude of simulated records: quaternion body -> reference, scalar first
TRUTH_Q = ("truth_q0", "truth_q1", "truth_q2", "truth_q3")
#: true angular rate (rad/s) and specific force (m/s^2) of simulated calibration sessions,
#: IMU axes
TRUTH_GYRO = ("truth_gyro_x", "truth_gyro_y", "truth_gyro_z")
TRUTH_ACCEL = ("truth_accel_x", "truth_accel_y", "truth_accel_z")
#: the true section of a simulated hand-made session (``rest``, ``pose_01``, ...; empty
#: during the moves): truth the estimators must not read
TRUTH_SECTION = "truth_section"
#: reference attitude from another system (e.g. motion capture) of a real recording:
#: quaternion of the reference system's body -> reference, scalar first, in the record's
#: frame convention; NaN where the reference had no fix
REF_Q = ("ref_q0", "ref_q1", "ref_q2", "ref_q3")

#: gyro kind (metadata ``gyro_kind``) -> unit of the gyro columns; the units a CSV may
#: hold are :data:`sinscli.units.CSV_GYRO_UNITS`
GYRO_KIND_UNITS = {"rate": "rad/s", "increment": "rad", "raw": "raw"}
#: accelerometer kind (metadata ``accel_kind``) -> unit of the accelerometer columns
ACCEL_KIND_UNITS = {"specific_force": "m/s^2", "increment": "m/s", "raw": "raw"}


@dataclass(frozen=True)
class Column:
    name: str
    units: tuple[str, ...]          # allowed unit strings; "-" is dimensionless
    required: bool = True
    kind: str = "float"             # "float", "int" or "str"


@dataclass(frozen=True)
class Schema:
    """A table layout. ``time_column`` must be finite and strictly increasing."""

    name: str
    version: int
    columns: tuple[Column, ...]
    time_column: str | None = None
    nan_ok: tuple[str, ...] = ()             # columns where NaN means "not available"
    check: Callable[[dict, str], None] | None = field(default=None, compare=False)

    def units(self) -> dict[str, str]:
        """Column -> unit for the columns that admit exactly one unit."""
        return {c.name: c.units[0] for c in self.columns if len(c.units) == 1}


def _check_imu(meta: dict, where: str) -> None:
    units = meta.get("units", {})
    for key, columns, table in (("gyro_kind", GYRO, GYRO_KIND_UNITS),
                                ("accel_kind", ACCEL, ACCEL_KIND_UNITS)):
        kind = meta.get(key)
        if kind not in table:
            raise ArtefactError(f"{where}: metadata {key!r} is {kind!r}, expected one of "
                                f"{sorted(table)}")
        for col in columns:
            if col in units and units[col] != table[kind]:
                raise ArtefactError(f"{where}: column {col!r} has units {units[col]!r} but "
                                    f"{key} {kind!r} needs {table[kind]!r}")
    dt = meta.get("sample_interval_s")
    if isinstance(dt, bool) or not isinstance(dt, (int, float)) or not dt > 0 \
            or dt != dt or dt == float("inf"):
        raise ArtefactError(f"{where}: metadata 'sample_interval_s' must be a positive number")
    _check_time_base(meta, dt, where)


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and v == v \
        and abs(v) != float("inf")


def _check_time_base(meta: dict, dt: float, where: str) -> None:
    """An imported record's time metadata (:mod:`sinscli.recordings.time_base`): ``t0_s``
    a finite number; ``time_base`` with the record's own interval, a finite intercept, a
    positive tolerance and a list of gaps."""
    if "t0_s" in meta and not _finite(meta["t0_s"]):
        raise ArtefactError(f"{where}: metadata 't0_s' must be a finite number of seconds "
                            f"(got {meta['t0_s']!r})")
    tb = meta.get("time_base")
    if tb is None:
        return
    if not isinstance(tb, dict):
        raise ArtefactError(f"{where}: metadata 'time_base' must be a mapping")
    if tb.get("sample_interval_s") != dt:
        raise ArtefactError(f"{where}: metadata 'time_base.sample_interval_s' is "
                            f"{tb.get('sample_interval_s')!r} but 'sample_interval_s' {dt!r}")
    for key in ("fit_intercept_s", "jitter_tolerance_s", "residual_max_s"):
        if not _finite(tb.get(key)) or (key != "fit_intercept_s" and tb[key] < 0):
            raise ArtefactError(f"{where}: metadata 'time_base.{key}' must be a finite "
                                f"{'number' if key == 'fit_intercept_s' else 'number >= 0'} "
                                f"(got {tb.get(key)!r})")
    if not isinstance(tb.get("gaps"), list):
        raise ArtefactError(f"{where}: metadata 'time_base.gaps' must be a list")


IMU = Schema(
    name="imu",
    version=1,
    columns=(Column(T, ("s",)),
             *(Column(c, ("rad/s", "rad", "raw")) for c in GYRO),
             *(Column(c, ("m/s^2", "m/s", "raw"), required=False) for c in ACCEL),
             Column(SECTION, ("-",), required=False, kind="str"),
             Column(TRUTH_SECTION, ("-",), required=False, kind="str"),
             *(Column(c, ("-",), required=False) for c in TRUTH_Q),
             *(Column(c, ("rad/s",), required=False) for c in TRUTH_GYRO),
             *(Column(c, ("m/s^2",), required=False) for c in TRUTH_ACCEL),
             *(Column(c, ("-",), required=False) for c in REF_Q),
             # 1 on a row interpolated into a gap on request (recordings.gap_fill), else 0
             Column("filled", ("-",), required=False, kind="int")),
    time_column=T,
    nan_ok=REF_Q,
    check=_check_imu,
)

SCHEMAS: dict[str, Schema] = {IMU.name: IMU}


def register_schema(schema: Schema) -> Schema:
    """Add a schema (called by the module that produces the table); a name registered
    twice is refused."""
    if schema.name in SCHEMAS and SCHEMAS[schema.name] != schema:
        raise ValueError(f"table schema {schema.name!r} is already registered")
    SCHEMAS[schema.name] = schema
    return schema


#: modules that register further schemas when imported (read lazily: they pull numpy)
SCHEMA_MODULES = ("sinscli.calibration.tables", "sinscli.drift.sweep",
                  "sinscli.integrators.attitude_table", "sinscli.noise.curve",
                  "sinscli.advise.report")

#: the module whose ``CONVENTIONS`` names the frames a table's metadata ``frame`` may give:
#: the attitude conventions, a layer above this one, so read by name when a table is
#: checked (like :data:`SCHEMA_MODULES`), not imported
FRAMES_MODULE = "sinscli.attitude.conventions"


def get_schema(name: str) -> Schema:
    if name not in SCHEMAS:
        import importlib

        for module in SCHEMA_MODULES:
            importlib.import_module(module)
    try:
        return SCHEMAS[name]
    except KeyError:
        raise ArtefactError(f"unknown schema {name!r}; known: {sorted(SCHEMAS)}") from None

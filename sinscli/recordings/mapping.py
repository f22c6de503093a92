"""The YAML mapping of a recording: where each quantity is, in which unit and layout.

Every key is described in :mod:`sinscli.recordings`; the classes here hold them as frozen
dataclasses (:func:`sinscli.config.spec`) and refuse contradictory combinations.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from sinscli.attitude.conventions import CONVENTIONS
from sinscli.config import build, spec
from sinscli.errors import ConfigError
from sinscli.sensors.counts import RawSpec
from sinscli.units import ANGLE_UNITS, CSV_ACCEL_UNITS, CSV_GYRO_UNITS, TIME_UNITS

#: ``time_unit`` of a time column of ISO 8601 date-times (text; datetime64 in an archive)
DATETIME = "datetime"
#: CSV delimiters the sniffer tries, in order of preference (see :mod:`.csv_dialect`)
DELIMITERS = ("\t", ";", "|", ",", "whitespace")
#: spellings of a delimiter a mapping may use besides :data:`DELIMITERS`
DELIMITER_ALIASES = {"tab": "\t", " ": "whitespace"}
FORMATS = ("auto", "csv", "npz", "rosbag")


@dataclass(frozen=True)
class ColumnMap:
    """Names of the columns (CSV) or arrays (``.npz``) holding each quantity.

    ``gyro``/``accel``: three names (one per axis: CSV columns or 1-D arrays) or, in an
    archive, one name of an (N, 3) array. ``time``, ``section``: one name each. ``gyro``
    is required except in the accelerometer's file of a multi-file mapping.
    """

    gyro: tuple[str, ...] | None = None
    accel: tuple[str, ...] | None = None
    time: str | None = None
    section: str | None = None

    def __post_init__(self):
        for key, names in (("gyro", self.gyro), ("accel", self.accel)):
            if names is not None and len(names) not in (1, 3):
                raise ValueError(f"columns.{key} needs 3 column names (or one array name "
                                 f"of an .npz), got {len(names)}")
        seen: dict[str, str] = {}
        for key in ("gyro", "accel", "time", "section"):
            names = getattr(self, key)
            for k, name in enumerate((names,) if isinstance(names, str) else names or ()):
                where = f"columns.{key}" + (f"[{k}]" if not isinstance(names, str) else "")
                if name in seen:
                    raise ValueError(f"{where} names {name!r}, which {seen[name]} names "
                                     "already: each quantity needs its own column")
                seen[name] = where


@dataclass(frozen=True)
class CsvDialect:
    """How the text is laid out; a key left out is sniffed (:mod:`.csv_dialect`)."""

    delimiter: str | None = spec(None, choices=(*DELIMITERS, *DELIMITER_ALIASES),
                                 doc="field separator; 'whitespace' (or ' ') = runs of "
                                     "blanks, 'tab' = a tab")
    header_rows: int | None = spec(None, ge=0, doc="rows of column names after skip_rows")
    name_row: int | None = spec(None, ge=0, doc="the header row (0-based) that names the "
                                                "columns; default: the rows joined by '.'")
    comment: str | None = spec(None, doc="a line starting with this (after blanks) is skipped")
    skip_rows: int = spec(0, ge=0, doc="lines skipped at the top before anything else")
    decimal: str | None = spec(None, choices=(".", ","))
    encoding: str = spec("utf-8", doc="text encoding of the file, e.g. latin-1 or cp1252 "
                                      "for a logger that writes 'µs' or '°' in them")

    def __post_init__(self):
        import codecs

        try:
            codecs.lookup(self.encoding)
        except LookupError:
            raise ValueError(f"csv.encoding {self.encoding!r} is not an encoding Python "
                             "knows (e.g. utf-8, latin-1, cp1252)") from None
        if self.comment is not None and not self.comment.strip():
            raise ValueError("csv.comment must not be empty or blank")
        if self.name_row is not None and self.header_rows is not None \
                and self.name_row >= self.header_rows:
            raise ValueError(f"csv.name_row {self.name_row} is not one of the "
                             f"{self.header_rows} header row(s) (0-based)")
        if self.decimal == "," and self.delimiter == ",":
            raise ValueError("csv.decimal ',' needs a delimiter other than ','")


@dataclass(frozen=True)
class ReferenceMap:
    """Attitude of another system (e.g. motion capture) in the same rows.

    ``columns``: 4 quaternion components in ``order``, or 3 Euler angles in the order of
    ``sequence`` (or one archive array of 4 or 3 columns). ``convention``: the frames of
    that system (a key of :data:`sinscli.attitude.conventions.CONVENTIONS`; default: the
    record's ``frame``). ``direction``: whether its attitude maps its body to its
    reference (``body_to_reference``, as sinscli's) or back.
    """

    columns: tuple[str, ...] = spec()
    kind: str = spec("quaternion", choices=("quaternion", "euler"))
    order: str | None = spec(None, choices=("scalar_first", "scalar_last"))
    sequence: str | None = spec(None, doc="Euler axes, e.g. 'ZYX' (intrinsic, uppercase) or "
                                          "'xyz' (extrinsic, lowercase); default the "
                                          "convention's Euler-Krylov sequence")
    angle_unit: str | None = spec(None, choices=tuple(ANGLE_UNITS))
    direction: str = spec("body_to_reference", choices=("body_to_reference",
                                                        "reference_to_body"))
    convention: str | None = spec(None, choices=tuple(CONVENTIONS))

    def __post_init__(self):
        quat = self.kind == "quaternion"
        width = 4 if quat else 3
        if len(self.columns) not in (1, width):
            raise ValueError(f"reference.columns needs {width} names for kind {self.kind!r} "
                             f"(or one array name of an .npz), got {len(self.columns)}")
        if quat and self.order is None:
            raise ValueError("reference.order is needed for a quaternion: scalar_first or "
                             "scalar_last")
        if quat and (self.sequence is not None or self.angle_unit is not None):
            raise ValueError("reference.sequence and reference.angle_unit are for kind euler")
        if not quat and self.order is not None:
            raise ValueError("reference.order is for kind quaternion")
        if not quat and self.angle_unit is None:
            raise ValueError("reference.angle_unit is needed for Euler angles: rad or deg")
        if self.sequence is not None:
            s = self.sequence
            if len(s) != 3 or not (s.isupper() or s.islower()) \
                    or any(c not in "xyzXYZ" for c in s) or s[0] == s[1] or s[1] == s[2]:
                raise ValueError(f"reference.sequence {s!r}: three axes of x, y, z, all "
                                 "uppercase (intrinsic) or all lowercase (extrinsic), no "
                                 "axis twice in a row")


@dataclass(frozen=True)
class TimeBaseSpec:
    """Tolerances of the time base (:mod:`.time_base`)."""

    jitter_tolerance: float = spec(0.25, gt=0.0, lt=0.5,
                                   doc="largest |stamp - fitted uniform grid| accepted, "
                                       "as a fraction of the sample interval")
    gaps: str = spec("refuse", choices=("refuse", "split"),
                     doc="a step longer than (1 + 2 jitter_tolerance) intervals is a gap: "
                         "refuse the recording, or split it into segments")
    sensor: str | None = spec(None, choices=("gyro", "accel"),
                              doc="multi-file mapping: whose stamps are the record's time "
                                  "base (default gyro)")
    fill_gaps: int = spec(0, ge=0, le=1000,
                          doc="fill gaps of up to this many missing samples by linear "
                              "interpolation, the rows flagged in column 'filled' "
                              "(:mod:`.gap_fill`); 0: fill none")


@dataclass(frozen=True)
class Mapping:
    """A recording's mapping (every key: :mod:`sinscli.recordings`)."""

    columns: ColumnMap = spec()
    gyro_unit: str = spec(choices=tuple(CSV_GYRO_UNITS))
    accel_unit: str = spec("m/s^2", choices=tuple(CSV_ACCEL_UNITS))
    format: str = spec("auto", choices=FORMATS, doc="auto: .npz by the file name, a ROS bag "
                                                    "by its name or folder, else CSV")
    topic: str | None = spec(None, doc="a ROS bag's sensor_msgs/Imu topic (default: its only "
                                       "one)")
    csv: CsvDialect = spec(factory=CsvDialect)
    sample_rate_hz: float | None = spec(None, gt=0.0)
    sample_rate_key: str | None = spec(None, doc="the archive array holding the rate, Hz")
    time_unit: str = spec("s", choices=(*TIME_UNITS, DATETIME),
                          doc="unit of a numeric time column, or 'datetime': ISO 8601 text "
                              "(an archive: datetime64); without a zone, UTC")
    time_base: TimeBaseSpec = spec(factory=TimeBaseSpec)
    sort: bool = spec(False, doc="sort rows by time instead of refusing rows out of order")
    frame: str = spec("enu-rfu", choices=tuple(CONVENTIONS))
    reference: ReferenceMap | None = None
    raw: RawSpec | None = spec(None, doc="raw counts: encoding, bits, nominal sensitivities "
                                         "(sinscli.sensors.counts)")
    gyro_range: float | None = spec(None, unit="rad/s", gt=0.0,
                                    doc="full-scale range (gyro_range_deg_s)")
    accel_range_g: float | None = spec(None, gt=0.0, doc="full-scale range, g (9.80665)")
    saturation: str = spec("refuse", choices=("refuse", "flag"))
    saturation_fraction: float = spec(0.99, gt=0.5, le=1.0,
                                      doc="a sample at or above this fraction of the range "
                                          "is at the rail")
    sections_json: str | None = None
    schedule: str | None = None
    schedule_overrides: dict = spec(factory=dict)
    static_factor: float | None = spec(None, gt=1.0,
                                       doc="a static hold's sample std may be at most this "
                                           "times the quietest hold's")
    description: str = ""
    source: str = ""

    def __post_init__(self):
        given = [k for k, v in (("sample_rate_hz", self.sample_rate_hz),
                                ("sample_rate_key", self.sample_rate_key),
                                ("columns.time", self.columns.time)) if v is not None]
        if len(given) != 1:
            raise ValueError("give exactly one of sample_rate_hz and columns.time (or, for "
                             "an .npz, sample_rate_key)" + (f"; got {', '.join(given)}"
                                                            if given else ""))
        if self.sections_json is not None and self.columns.section is not None:
            raise ValueError("give sections_json or columns.section, not both")
        if self.format == "csv" and self.sample_rate_key is not None:
            raise ValueError("sample_rate_key names an .npz array; a CSV gives "
                             "sample_rate_hz or columns.time")
        if self.topic is not None and self.format != "rosbag":
            raise ValueError("topic names a ROS bag's topic: it needs format: rosbag")
        if self.raw is not None and "raw" not in (self.gyro_unit, self.accel_unit):
            raise ValueError("raw describes raw counts: set gyro_unit or accel_unit to raw")
        if self.gyro_range is not None and self.gyro_unit == "raw":
            raise ValueError("gyro_range needs a gyro_unit other than raw")
        if self.accel_range_g is not None and (self.accel_unit == "raw"
                                               or self.columns.accel is None):
            raise ValueError("accel_range_g needs accelerometer columns in a unit other "
                             "than raw")


def load_mapping(path: Path | str) -> Mapping:
    """Read and validate a single-file mapping (:class:`sinscli.errors.ConfigError` naming
    the file and key); a multi-file one (``files``) is read by
    :func:`.multifile_mapping.load_any`."""
    from sinscli.io.yaml_io import read_yaml
    from sinscli.io.yaml_kinds import refuse_wrong_kind

    raw = read_yaml(path)
    try:
        return single_mapping(raw, str(path))
    except ConfigError:
        refuse_wrong_kind(path, raw, "mapping")        # another kind of file: say which
        raise


def single_mapping(raw: dict, where: str) -> Mapping:
    """A single-file mapping from its parsed YAML (``where``: the file, for messages)."""
    mapping = build(Mapping, raw, where)
    if mapping.columns.gyro is None:
        raise ConfigError(f"{where}: missing key 'columns.gyro'")
    if mapping.time_base.sensor is not None:
        raise ConfigError(f"{where}: key 'time_base.sensor' is for a multi-file mapping "
                          "(one with files)")
    return mapping


def is_bag(path: Path | None) -> bool:
    """Whether ``path`` is named or laid out as a ROS bag (:mod:`.rosbag`): a ``.bag``,
    ``.db3`` or ``.mcap`` file, or a folder with ``metadata.yaml`` (ROS 2)."""
    if path is None:
        return False
    path = Path(path)
    if path.is_dir():
        return (path / "metadata.yaml").is_file()
    return path.suffix.lower() in (".bag", ".db3", ".mcap")


def file_format(mapping: Mapping, recording: Path) -> str:
    """``csv``, ``npz`` or ``rosbag``: the mapping's ``format``, or by the file name (a
    bag: :func:`is_bag`) when ``auto``."""
    if mapping.format != "auto":
        return mapping.format
    if is_bag(recording):
        return "rosbag"
    return "npz" if recording.name.lower().endswith(".npz") else "csv"

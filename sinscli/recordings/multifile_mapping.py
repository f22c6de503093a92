"""The mapping of a recording kept in two files, one per sensor (``files``; every key is
described in :mod:`sinscli.recordings`).

Each file gets a full single-file :class:`~.mapping.Mapping`: the top-level keys, then the
file's own keys over them (``csv``, ``time_unit``, ``format``, units, ranges ...), so that
each file is read by the single-file reader. Keys of the record as a whole (a reference,
sections, the schedule, the frame) are given at the top level only and belong to the rows
of the base file (``time_base.sensor``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

from sinscli.config import build, merge, spec
from sinscli.errors import ConfigError
from sinscli.recordings.mapping import ColumnMap, Mapping, single_mapping

SENSORS = ("gyro", "accel")
#: keys of the record as a whole: top level only, applied to the base file
RECORD_KEYS = ("reference", "sections_json", "schedule", "schedule_overrides",
               "static_factor", "frame", "description")
#: a file's stamps must cover at least this fraction of the other's span (and its own)
MIN_OVERLAP = 0.5


@dataclass(frozen=True)
class MergeSpec:
    """How the other sensor is brought onto the base sensor's stamps."""

    interpolation: str = spec("linear", choices=("linear", "nearest"))
    skew: str = spec("report", choices=("report", "apply"),
                     doc="the lag measured between the sensors: reported only, or removed "
                         "from the other sensor's stamps before interpolating")


@dataclass(frozen=True)
class MultiMapping:
    """A two-file mapping: each sensor's file mapping, the base sensor, the merge."""

    files: dict                 # sensor -> Mapping (its ``source``: the file, relative)
    sensor: str                 # whose stamps are the record's time base
    merge: MergeSpec

    @property
    def other(self) -> str:
        return "accel" if self.sensor == "gyro" else "gyro"

    def record(self) -> Mapping:
        """The record's mapping: the base file's, with each sensor's columns, unit and
        range from its own file."""
        g, a = self.files["gyro"], self.files["accel"]
        base = self.files[self.sensor]
        columns = ColumnMap(gyro=g.columns.gyro, accel=a.columns.accel,
                            time=base.columns.time, section=base.columns.section)
        return dataclasses.replace(base, columns=columns, gyro_unit=g.gyro_unit,
                                   gyro_range=g.gyro_range, accel_unit=a.accel_unit,
                                   accel_range_g=a.accel_range_g, source="")

    def config(self) -> dict:
        """The resolved mapping as plain data (``mapping_config`` of the record)."""
        return {**dataclasses.asdict(self.record()),
                "files": {s: dataclasses.asdict(m) for s, m in self.files.items()},
                "time_base_sensor": self.sensor, **dataclasses.asdict(self.merge)}


def build_multi(raw: dict, where: str) -> MultiMapping:
    """The :class:`MultiMapping` of a parsed mapping with ``files`` (``where``: the mapping
    file, for messages).

    Raises
    ------
    ConfigError
        Naming the mapping and the key: ``files`` without exactly a ``gyro`` and an
        ``accel`` entry, a file without ``source`` or ``columns.time``, a file's columns
        holding the other sensor, a record-level key inside a file, ``columns`` or a
        sample rate at the top level, or any single-file key's own error.
    """
    files = raw["files"]
    if not isinstance(files, dict) or sorted(files) != sorted(SENSORS):
        got = ", ".join(map(str, files)) if isinstance(files, dict) else repr(files)
        raise ConfigError(f"{where}: key 'files' needs exactly the entries gyro and accel "
                          f"(the sensor each file holds), got {got or 'none'}")
    for key in ("columns", "sample_rate_hz", "sample_rate_key"):
        if key in raw:
            raise ConfigError(f"{where}: key {key!r} is per file in a multi-file mapping "
                              "(files.<sensor>.columns, each with its own time column)")
    top = {k: v for k, v in raw.items() if k not in ("files", "interpolation", "skew")}
    tb = top.get("time_base")
    sensor = "gyro"
    if isinstance(tb, dict) and "sensor" in tb:
        sensor = tb["sensor"]
        if sensor not in SENSORS:
            raise ConfigError(f"{where}: key 'time_base.sensor' is {sensor!r}; choose one of "
                              "gyro, accel")
        top["time_base"] = {k: v for k, v in tb.items() if k != "sensor"}
    shared = {k: v for k, v in top.items() if k not in RECORD_KEYS}
    out = {}
    for name in SENSORS:
        entry, key = files[name], f"files.{name}"
        if not isinstance(entry, dict):
            raise ConfigError(f"{where}: key {key!r} must be a mapping (source, columns ...)")
        for k in entry:
            if k in RECORD_KEYS:
                raise ConfigError(f"{where}: key '{key}.{k}' is not per file: give it at the "
                                  "top level (it applies to the base file's rows)")
            if k in ("sample_rate_hz", "sample_rate_key"):
                raise ConfigError(f"{where}: key '{key}.{k}': each file of a multi-file "
                                  "mapping needs its own time column (columns.time)")
        if isinstance(entry.get("time_base"), dict) and "sensor" in entry["time_base"]:
            raise ConfigError(f"{where}: key '{key}.time_base.sensor' is for the top level")
        if not isinstance(entry.get("source"), str) or not entry["source"]:
            raise ConfigError(f"{where}: missing key '{key}.source' (the file, relative to "
                              "the mapping)")
        cols = entry.get("columns")
        if not isinstance(cols, dict) or not cols.get("time"):
            raise ConfigError(f"{where}: missing key '{key}.columns.time' (each file of a "
                              "multi-file mapping has its own time column)")
        if name not in cols:
            raise ConfigError(f"{where}: missing key '{key}.columns.{name}'")
        other = "accel" if name == "gyro" else "gyro"
        if other in cols:
            raise ConfigError(f"{where}: key '{key}.columns.{other}': the {name} file holds "
                              f"the {name} only (the {other} is files.{other})")
        if name != sensor and "section" in cols:
            raise ConfigError(f"{where}: key '{key}.columns.section': sections belong to the "
                              f"base file (time_base.sensor: {sensor})")
        merged = merge(top if name == sensor else shared, entry)
        out[name] = build(Mapping, merged, where, prefix=f"{key}.")
    spec_raw = {k: raw[k] for k in ("interpolation", "skew") if k in raw}
    return MultiMapping(out, sensor, build(MergeSpec, spec_raw, where))


def load_any(path: Path | str):
    """The mapping file at ``path``: a :class:`~.mapping.Mapping`, or a
    :class:`MultiMapping` when it has ``files``."""
    from sinscli.io.yaml_io import read_yaml

    from sinscli.errors import ConfigError
    from sinscli.io.yaml_kinds import refuse_wrong_kind

    raw = read_yaml(path)
    try:
        if isinstance(raw, dict) and "files" in raw:
            return build_multi(raw, str(path))
        return single_mapping(raw, str(path))
    except ConfigError:
        refuse_wrong_kind(path, raw, "mapping")        # another kind of file: say which
        raise

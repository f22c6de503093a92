"""A recording and its mapping -> IMU tables (one, or one per segment); see
:mod:`sinscli.recordings` for the mapping and :mod:`.time_base` for the time axis."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path


from sinscli.config import to_dict
from sinscli.errors import ConfigError, SinsError
from sinscli.io.schemas import (ACCEL, ACCEL_KIND_UNITS, GYRO, GYRO_KIND_UNITS, REF_Q,
                                SECTION, T)
from sinscli.sensors import counts as raw_counts
from sinscli.recordings import saturation, time_base
from sinscli.recordings.mapping import DATETIME, Mapping, is_bag
from sinscli.recordings.multifile_mapping import load_any
from sinscli.recordings.reader import FileData, read_file
from sinscli.units import CSV_ACCEL_UNITS, CSV_GYRO_UNITS, TIME_UNITS


@dataclass
class Imported:
    """One IMU table: the data (pandas), units per column, and the metadata."""

    data: object
    units: dict
    meta: dict


def import_recording(path: Path | str | None, mapping_path: Path | str | None, no_check=(),
                     sort: bool = False, split: bool = False,
                     resolve_schedule=None, fill_gaps: int | None = None,
                     topic: str | None = None) -> list[Imported]:
    """Read a recording (CSV in any dialect, ``.npz``, or a ROS bag) through its mapping.

    Parameters
    ----------
    path, mapping_path : the recording and its YAML mapping; ``path`` None (or the
        mapping's own files) for a multi-file mapping (``files``, :mod:`.multifile`); a
        ROS bag (:mod:`.rosbag`) needs no mapping (``mapping_path`` None)
    no_check : plausibility checks to override (``"all"`` for every one)
    sort : sort rows by time (also mapping ``sort: true``) instead of refusing rows out of
        order
    split : write one table per segment when the time base has gaps (also mapping
        ``time_base.gaps: split``) instead of refusing
    resolve_schedule : ``(path, overrides, static_factor) -> (schedule, metadata)``, the
        calibration's reading of the schedule a mapping names
        (:func:`sinscli.calibration.session.import_schedule`); passed in, so that the
        importer does not depend on the calibration. A mapping that names a schedule
        needs it.
    fill_gaps : fill gaps of at most this many missing samples by interpolation
        (:mod:`.gap_fill`; rows flagged in column ``filled``) [default: mapping
        ``time_base.fill_gaps``, 0]

    Returns
    -------
    list of Imported
        One per segment (one without gaps); each with the IMU schema's columns in SI, and
        metadata ``sample_interval_s`` (s, fitted), ``t0_s`` (s), ``time_base``,
        ``plausibility`` and, where the mapping gives them, ``reference``, ``saturation``,
        ``calibration_session``, ``segment`` (see :mod:`sinscli.recordings`); a multi-file
        record also ``files``, ``interpolation``, ``skew`` and ``overlap``.

    Raises
    ------
    sinscli.errors.SinsError
        One line naming the file and the column, array or key at fault, with the measured
        figure: a missing column or array, a value that is not a number, rows out of order
        or repeated, gaps or jitter beyond the tolerance, samples at the rail, a reference
        quaternion that is not a unit one, a plausibility check that fails.
    """
    from sinscli.recordings import rosbag

    if path is not None and not is_bag(Path(path)) and rosbag.says_rosbag(mapping_path):
        raise ConfigError(f"{mapping_path}: format rosbag, but {path} is not named as a bag "
                          "(a .bag, .db3 or .mcap file, or a ROS 2 bag folder with "
                          "metadata.yaml)", key="format")
    if path is not None and is_bag(Path(path)):
        mapping, mp = rosbag.load_bag_mapping(mapping_path, topic)
        f, split = _read_checked(Path(path), mapping, mp, sort, split, fill_gaps)
        return assemble(f, mapping, mp, split, no_check, resolve_schedule,
                        extra={"rosbag": f.source.info})
    if mapping_path is None:
        raise ConfigError(f"{path}: give its mapping; only a ROS bag has defaults")
    if topic is not None:
        raise ConfigError(f"{path or mapping_path}: <<topic>> is for a ROS bag (a .bag, .db3 "
                          "or .mcap file, or a ROS 2 bag folder)")
    mapping_path = Path(mapping_path)
    mapping = load_any(mapping_path)
    mp = str(mapping_path)
    if not isinstance(mapping, Mapping):
        from sinscli.recordings.multifile import read_files

        f, extra = read_files(path, mapping, mapping_path, sort, split, fill_gaps)
        return assemble(f, mapping.record(), mp, split, no_check, resolve_schedule,
                        config=mapping.config(), extra=extra)
    if path is None:
        raise ConfigError(f"{mp}: names no files (files: ...); give the recording")
    f, split = _read_checked(Path(path), mapping, mp, sort, split, fill_gaps)
    return assemble(f, mapping, mp, split, no_check, resolve_schedule)


def _read_checked(path: Path, mapping: Mapping, mp: str, sort: bool, split: bool,
                  fill_gaps: int | None) -> tuple[FileData, bool]:
    """One file read, its short gaps filled on request, its time base enforced; and
    whether it is split at the gaps left."""
    f = read_file(path, mapping, mp, sort)
    split = split or mapping.time_base.gaps == "split"
    fill = mapping.time_base.fill_gaps if fill_gaps is None else fill_gaps
    f = f.fill_gaps(fill)
    f.enforce(split, mp, fill)
    return f, split


def assemble(f: FileData, mapping: Mapping, mp: str, split: bool, no_check=(),
             resolve_schedule=None, config: dict | None = None,
             extra: dict | None = None) -> list[Imported]:
    """The IMU table(s) of a file read and checked (:func:`read_file`), in SI: units,
    reference, saturation, schedule, plausibility, segments. ``mapping`` gives the units
    and ranges (a multi-file record's: :meth:`.MultiMapping.record`), ``config`` the
    ``mapping_config`` (default: ``mapping``'s), ``extra`` more metadata."""
    import pandas as pd

    path, tb, t, t0, row = f.path, f.tb, f.t, f.t0, f.row
    split = split or mapping.time_base.gaps == "split"
    g_kind, g_factor = CSV_GYRO_UNITS[mapping.gyro_unit]
    gyro = f.gyro * g_factor
    data = {T: t, **{c: gyro[:, j] for j, c in enumerate(GYRO)}}
    units = {T: "s", **{c: GYRO_KIND_UNITS[g_kind] for c in GYRO}}
    a_kind, accel = "specific_force", f.accel
    if accel is not None:
        a_kind, a_factor = CSV_ACCEL_UNITS[mapping.accel_unit]
        accel = accel * a_factor
        data.update({c: accel[:, j] for j, c in enumerate(ACCEL)})
        units.update({c: ACCEL_KIND_UNITS[a_kind] for c in ACCEL})
    if f.labels is not None:
        data[SECTION] = f.labels
        units[SECTION] = "-"
    if f.filled is not None:
        from sinscli.recordings.gap_fill import FILLED

        data[FILLED] = f.filled["flags"]
        units[FILLED] = "-"
    meta = {"gyro_kind": g_kind, "accel_kind": a_kind, "sample_interval_s": tb.h,
            "frame": mapping.frame, "calibrated": False, "source": str(path), "mapping": mp,
            "mapping_config": config if config is not None else to_dict(mapping),
            "format": f.fmt, "t0_s": t0}
    if getattr(mapping, "raw", None) is not None:
        meta[raw_counts.META_KEY] = raw_counts.record(mapping.raw)
    if f.t0_meta:
        meta["t0"] = f.t0_meta
    if f.fmt == "csv":
        meta["csv_dialect"] = f.source.dialect.record()
    meta["time_base"] = {**time_base.record(tb, t, row, t0), "order": f.order_info}
    if f.filled is not None:
        meta["time_base"]["filled"] = {k: v for k, v in f.filled.items() if k != "flags"}
    meta.update(extra or {})
    ref = mapping.reference
    if ref is not None:
        from sinscli.recordings.reference import convert

        try:
            q, meta["reference"] = convert(f.ref_values, ref, mapping.frame, f.ref_labels,
                                           row)
        except SinsError as exc:
            raise exc.located(path)
        data.update({c: q[:, j] for j, c in enumerate(REF_Q)})
        units.update({c: "-" for c in REF_Q})
    try:
        sat = _saturation(mapping, gyro, g_kind, f.g_labels, accel, a_kind, f.a_labels, tb.h,
                          t, row, mp)
    except SinsError as exc:
        raise exc.located(path)
    if sat:
        meta["saturation"] = sat
    schedule = _schedule(mapping, Path(mp).parent, mp, meta, resolve_schedule)
    frame = pd.DataFrame(data)
    meta["plausibility"] = _plausibility(path, mapping, mp, frame, tb.h, g_kind, a_kind,
                                         schedule, no_check)
    if not split:
        return [Imported(frame, units, meta)]
    out = []
    count = len(tb.starts)
    for k, (a, b) in enumerate(zip(tb.starts, tb.stops)):
        seg_meta = {**meta, "time_base": {**time_base.record(tb, t, row, t0, k),
                                          "order": f.order_info},
                    "segment": {"index": k + 1, "count": count, "first_row": row(int(a)),
                                "last_row": row(int(b) - 1), "rows": int(b - a),
                                "t_start_s": float(t[a]), "t_end_s": float(t[b - 1])}}
        if f.filled is not None:
            flags = f.filled["flags"][int(a):int(b)]
            gaps = [g for g in f.filled["gaps"] if t[a] <= g["t_s"] < t[b - 1]]
            seg_meta["time_base"]["filled"] = {"max_samples": f.filled["max_samples"],
                                               "gaps": gaps, "rows": int(flags.sum())}
        out.append(Imported(frame.iloc[int(a):int(b)].reset_index(drop=True), units, seg_meta))
    return out


def _saturation(mapping, gyro, g_kind, g_labels, accel, a_kind, a_labels, h, t, row, mp):
    g_rate = gyro / h if g_kind == "increment" else gyro
    # raw counts of a known word length: the rails are the words' ends
    raw = getattr(mapping, "raw", None)
    rail = 2.0 ** (raw.bits - 1) if raw is not None else None
    if g_kind == "raw":
        g_unit, g_f, g_full, g_key = "counts", 1.0, rail, "raw.bits"
    else:
        g_unit, g_f = saturation.gyro_display(mapping.gyro_unit)
        g_full, g_key = mapping.gyro_range, "gyro_range"
    sensors = [("gyro", g_rate, g_labels, g_full, g_unit, g_f, g_key)]
    if accel is not None:
        a_rate = accel / h if a_kind == "increment" else accel
        if a_kind == "raw":
            a_unit, a_f, full, a_key = "counts", 1.0, rail, "raw.bits"
        else:
            a_unit, a_f = saturation.accel_display()
            full = mapping.accel_range_g / a_f if mapping.accel_range_g is not None else None
            a_key = "accel_range_g"
        sensors.append(("accel", a_rate, a_labels, full, a_unit, a_f, a_key))
    return saturation.check(sensors, mapping.saturation_fraction, mapping.saturation, t, row,
                            mp)


def _schedule(mapping: Mapping, base: Path, mp: str, meta: dict, resolve_schedule):
    """The calibration schedule the mapping names, resolved now (not at calibration) by the
    caller's ``resolve_schedule(path, overrides, static_factor) -> (schedule, metadata)``;
    the metadata (the session record) is added to ``meta``."""
    if mapping.schedule is None:
        return None
    path = base / mapping.schedule
    if not path.exists():
        raise ConfigError(f"{mp}: schedule {mapping.schedule!r}: no such file {path}")
    if resolve_schedule is None:
        raise ConfigError(f"{mp}: schedule {mapping.schedule!r}: this import resolves no "
                          "calibration schedules (pass resolve_schedule)")
    schedule, session_meta = resolve_schedule(path, mapping.schedule_overrides,
                                              mapping.static_factor)
    meta.update(session_meta)
    return schedule


def _plausibility(path, mapping: Mapping, mp: str, data, dt: float, g_kind: str, a_kind: str,
                  schedule, no_check) -> dict:
    """Every plausibility check on the imported (SI) data (:mod:`sinscli.plausibility`)."""
    from sinscli.plausibility.base import Declared, enforce
    from sinscli.plausibility.recording import Recording, check_recording

    cols, source = mapping.columns, f"mapping {mp}"
    if cols.time:
        rate_key = f"time column {cols.time!r}"
        time = (Declared(mapping.time_unit, "time_unit", source, dict(TIME_UNITS))
                if mapping.time_unit != DATETIME else None)
    elif mapping.sample_rate_hz is not None:
        rate_key, time = f"sample_rate_hz ({source})", None
    else:
        rate_key, time = f"array {mapping.sample_rate_key!r} (sample_rate_key, {source})", None
    gyro = data[list(GYRO)].to_numpy(dtype=float)
    gyro = gyro / dt if g_kind == "increment" else gyro
    accel = None
    if cols.accel:
        accel = data[list(ACCEL)].to_numpy(dtype=float)
        accel = accel / dt if a_kind == "increment" else accel
    raw = raw_counts.record(mapping.raw) if getattr(mapping, "raw", None) is not None else {}
    gyro, g_declared = raw_counts.declared(gyro, mapping.gyro_unit, "gyro", raw, source, dt)
    accel, a_declared = raw_counts.declared(accel, mapping.accel_unit, "accel", raw, source, dt)
    rec = Recording(
        where=str(path), dt=dt, rate_key=rate_key, time=time, gyro=gyro,
        gyro_unit=g_declared, accel=accel, accel_unit=a_declared,
        labels=data[SECTION].to_numpy() if SECTION in data else None, schedule=schedule)
    return enforce(check_recording(rec), no_check)


def import_csv(csv_path: Path | str, mapping_path: Path | str, no_check=(),
               resolve_schedule=None):
    """One table from a recording without gaps: ``(data, units, meta)`` of
    :func:`import_recording` (kept for the callers of the CSV-only importer)."""
    (one,) = import_recording(csv_path, mapping_path, no_check,
                              resolve_schedule=resolve_schedule)
    return one.data, one.units, one.meta


def recording_files(path: Path | None, mapping_path: Path) -> list[Path]:
    """The files an import reads besides the mapping: ``path``, or a multi-file mapping's
    files (relative to it; a mapping that does not parse yet: ``path`` alone, the import
    then says what is wrong)."""
    if path is not None:
        return [Path(path)]
    if mapping_path is None:
        return []
    try:
        mapping = load_any(mapping_path)
    except SinsError:
        return []
    if isinstance(mapping, Mapping):
        return []
    return [Path(mapping_path).parent / m.source for m in mapping.files.values()]


#: peak import memory per byte of an archive's uncompressed arrays (measured 5.5 on the VQF
#: record's float32 arrays, which double to float64; 8 used)
NPZ_BYTES_PER_ARRAY_BYTE = 8.0


#: bytes of text per byte of a bzip2 / xz / zstd file, for the memory estimate (numeric
#: CSV compresses 3-10x; the upper end keeps a refusal on the safe side)
COMPRESSED_TEXT_RATIO = 10


def memory_needed(path: Path) -> tuple[float, str]:
    """Peak memory of importing ``path`` (bytes) and what it was estimated from: the CSV's
    size (:func:`sinscli.memory.import_bytes`; measured 2.1 MB for the 1 MB Ferraris CSV),
    or an archive's uncompressed arrays (:data:`NPZ_BYTES_PER_ARRAY_BYTE`), or a ROS bag's
    IMU messages (:func:`.rosbag.memory_needed`)."""
    import zipfile

    from sinscli.memory import import_bytes
    from sinscli.recordings import rosbag

    if is_bag(path):
        return rosbag.memory_needed(path)

    if zipfile.is_zipfile(path):
        with zipfile.ZipFile(path) as z:
            size = sum(i.file_size for i in z.infolist())
        return size * NPZ_BYTES_PER_ARRAY_BYTE, f"{size / 1e6:.4g} MB of arrays (uncompressed)"
    from sinscli.recordings.csv_dialect import compression_of

    size = path.stat().st_size
    comp = compression_of(path)
    if comp == "gzip":                 # ISIZE: the text's length mod 2^32 (RFC 1952)
        with open(path, "rb") as f:
            f.seek(-4, 2)
            text = int.from_bytes(f.read(4), "little")
        text = max(text, size)
        return import_bytes(text), f"{text / 1e6:.4g} MB of CSV text (gzip)"
    if comp is not None:               # no length stored: text compresses 3-10x
        text = COMPRESSED_TEXT_RATIO * size
        return import_bytes(text), (f"~{text / 1e6:.4g} MB of CSV text ({comp}, "
                                    f"{COMPRESSED_TEXT_RATIO}x its {size / 1e6:.4g} MB)")
    return import_bytes(size), f"{size / 1e6:.4g} MB of CSV text"

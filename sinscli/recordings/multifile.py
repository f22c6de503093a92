"""A recording in two files, one per sensor, read as one record (mapping with ``files``,
:mod:`.multifile_mapping`).

Each file is read and its time base checked exactly as a single-file recording is
(:func:`.importer.read_file`: order, fitted interval, jitter, gaps). The base sensor's
stamps (``time_base.sensor``, default the gyro) become the record's rows; the other
sensor is interpolated onto them (:mod:`.skew`), on the one clock both files' stamps
are in (their offset is the difference of their first stamps, exact for integer stamps).
The record keeps only the base rows inside the other sensor's span (the overlap); an
overlap under :data:`.multifile_mapping.MIN_OVERLAP` of either file's span is refused.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from sinscli.errors import ArtefactError, ConfigError
from sinscli.recordings import skew
from sinscli.recordings.reader import FileData, read_file
from sinscli.recordings.multifile_mapping import MIN_OVERLAP, MultiMapping
from sinscli.units import CSV_ACCEL_UNITS, CSV_GYRO_UNITS


def _offset(other: FileData, base: FileData) -> float:
    """The other file's first stamp minus the base file's, s (exact for integer stamps
    of one unit)."""
    if other.epoch is not None and base.epoch is not None and other.epoch[1] == base.epoch[1]:
        factor = base.epoch[1]
        ticks = other.epoch[0] - base.epoch[0]
        return ticks / round(1.0 / factor) if factor < 1.0 else ticks * factor
    return other.t0 - base.t0


def _file_record(f: FileData) -> dict:
    tb = f.tb
    r = tb.residual
    out = {"source": str(f.path), "format": f.fmt, "rows": len(f.t),
           "sample_rate_hz": 1.0 / tb.h, "sample_interval_s": tb.h,
           "jitter_rms_s": float(np.sqrt(np.mean(r * r))),
           "jitter_max_s": float(np.max(np.abs(r))), "span_s": float(f.t[-1]),
           "t0_s": f.t0, "t0": f.t0_meta}
    if f.fmt == "csv":
        out["csv_dialect"] = f.source.dialect.record()
    return out


def _si(f: FileData, sensor: str, values: np.ndarray) -> np.ndarray:
    table = CSV_GYRO_UNITS if sensor == "gyro" else CSV_ACCEL_UNITS
    unit = f.mapping.gyro_unit if sensor == "gyro" else f.mapping.accel_unit
    return values * table[unit][1]


def read_files(path, mm: MultiMapping, mapping_path: Path, sort: bool = False,
               split: bool = False, fill_gaps: int | None = None) -> tuple[FileData, dict]:
    """Both files read, checked and merged onto the base sensor's stamps.

    Parameters
    ----------
    path : must be None (the mapping names its files)
    mm : the mapping; mapping_path : its file (the files' paths are relative to it)
    sort : sort each file's rows by time; split : split the base file at gaps (the other
        file's gaps are refused: nothing to interpolate from there)

    Returns
    -------
    FileData, dict
        The base file's rows inside the overlap with both sensors (as written, the other
        interpolated), and the metadata ``files`` (per sensor: rate, jitter, span),
        ``interpolation``, ``overlap`` and ``skew`` (first-stamp offset, rate ratio, the
        measured lag and whether it was applied).

    Raises
    ------
    SinsError
        A missing file (naming ``files.<sensor>.source``), any single-file error of a file
        (naming it), increments for the interpolated sensor, no overlap or one under
        :data:`MIN_OVERLAP` of either file's span (naming the other file).
    """
    mp = str(mapping_path)
    if path is not None:
        raise ConfigError(f"{mp}: names its files (files.gyro.source, files.accel.source); "
                          f"give no recording (got {path})")
    reads = {}
    for sensor, m in mm.files.items():
        p = mapping_path.parent / m.source
        if not p.exists():
            raise ArtefactError(f"{p}: no such file (mapping {mp} files.{sensor}.source)")
        reads[sensor] = read_file(p, m, mp, sort, prefix=f"files.{sensor}.")
    s_b, s_o = mm.sensor, mm.other
    b, o = reads[s_b], reads[s_o]
    split = split or b.mapping.time_base.gaps == "split"
    fill = {s: (reads[s].mapping.time_base.fill_gaps if fill_gaps is None else fill_gaps)
            for s in (s_b, s_o)}
    b, o = b.fill_gaps(fill[s_b]), o.fill_gaps(fill[s_o])
    b.enforce(split, mp, fill[s_b])
    o.enforce(False, mp, fill[s_o])
    unit = o.mapping.gyro_unit if s_o == "gyro" else o.mapping.accel_unit
    kind = (CSV_GYRO_UNITS if s_o == "gyro" else CSV_ACCEL_UNITS)[unit][0]
    if kind == "increment":
        raise ConfigError(f"{mp}: files.{s_o} {s_o}_unit {unit}: increments (integrals over "
                          "each sample interval) cannot be interpolated onto another "
                          "sensor's stamps; give rates, or make it the base "
                          f"(time_base.sensor: {s_o})")

    offset = _offset(o, b)
    t_o = o.t + offset                                 # the other's stamps on the base axis
    values_o = o.gyro if s_o == "gyro" else o.accel
    g_f, a_f = (b, o) if s_b == "gyro" else (o, b)
    t_g, t_a = (b.t, t_o) if s_b == "gyro" else (t_o, b.t)
    lo, hi = max(b.t[0], t_o[0]), min(b.t[-1], t_o[-1])
    if hi <= lo:
        raise ArtefactError(f"{o.path}: no overlap with {b.path}: its stamps span "
                            f"{t_o[0]:.6g} ... {t_o[-1]:.6g} s on the {s_b} file's clock "
                            f"(from its first stamp), the {s_b} file 0 ... {b.t[-1]:.6g} s")
    est = skew.lag(t_g, _si(g_f, "gyro", g_f.gyro if s_b == "gyro" else values_o), t_a,
                   _si(a_f, "accel", a_f.accel if s_b == "accel" else values_o),
                   b.tb.h, lo, hi)
    applied = mm.merge.skew == "apply" and est["lag_s"] is not None
    if applied:      # lag = accel stamp - gyro stamp of one instant
        t_o = t_o - est["lag_s"] if s_o == "accel" else t_o + est["lag_s"]
        lo, hi = max(b.t[0], t_o[0]), min(b.t[-1], t_o[-1])
    span_b, span_o = float(b.t[-1]), float(t_o[-1] - t_o[0])
    cover = (hi - lo) / span_b, (hi - lo) / span_o
    if hi <= lo or min(cover) < MIN_OVERLAP:
        raise ArtefactError(
            f"{o.path}: overlaps {b.path} over {max(hi - lo, 0.0):.6g} s only, "
            f"{cover[0]:.0%} of the {s_b} file's {span_b:.6g} s and {cover[1]:.0%} of its "
            f"own {span_o:.6g} s (at least {MIN_OVERLAP:.0%} of each is needed; the files' "
            "stamps must be on one clock)")
    a = int(np.searchsorted(b.t, lo, "left"))
    z = int(np.searchsorted(b.t, hi, "right"))
    inside = b.t[a:z]
    moved = skew.interpolate(t_o, values_o, inside, mm.merge.interpolation)
    record = {"files": {s_b: _file_record(b), s_o: _file_record(o)}}
    merged = b.rows_between(a, z) if (a, z) != (0, len(b.t)) else b
    labels = o.g_labels if s_o == "gyro" else o.a_labels
    merged = dataclasses.replace(merged, **{s_o: moved, s_o[0] + "_labels": labels})
    if (a, z) != (0, len(b.t)):
        merged.enforce(split, mp, fill[s_b])
    for sensor, f in ((s_b, b), (s_o, o)):
        if f.filled is not None:
            record["files"][sensor]["filled"] = {k: v for k, v in f.filled.items()
                                                 if k != "flags"}
    rate_b, rate_o = 1.0 / b.tb.h, 1.0 / o.tb.h
    record["interpolation"] = {
        "method": mm.merge.interpolation, "onto": s_b, "interpolated": s_o,
        "source_interval_s": o.tb.h,
        "note": ("linear: error at most h^2 max|x''|/8 (A (2 pi f)^2 h^2 / 8 for a sinusoid), "
                 "gain sinc^2(f h) (0.41 at the source's Nyquist frequency)"
                 if mm.merge.interpolation == "linear" else
                 "nearest: time error up to h/2")}
    record["overlap"] = {                    # t: from the base file's first stamp
        "t_start_s": float(lo), "t_end_s": float(hi), "duration_s": float(hi - lo),
        f"fraction_of_{s_b}": cover[0], f"fraction_of_{s_o}": cover[1],
        "trimmed": (a, z) != (0, len(b.t)), "rows_dropped_start": a,
        "rows_dropped_end": len(b.t) - z, "rows": z - a}
    record["skew"] = {
        "first_stamp_offset_s": offset, "first_stamp_offset_of": f"{s_o} - {s_b}",
        "rate_ratio": rate_o / rate_b, "rate_ratio_of": f"{s_o} / {s_b}",
        "lag": est, "lag_of": "accel stamp - gyro stamp of one instant",
        "mode": mm.merge.skew, "applied": applied}
    return merged, record

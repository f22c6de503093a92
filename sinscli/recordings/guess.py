"""A proposed mapping for a recording nobody has described yet (``sinscli import --guess``).

The CSV is read by the import's own sniffer (:func:`.csv_dialect.read_csv_columns`), so
the dialect proposed is the one the import will use. Then, in order:

1. Column roles from the names (:mod:`.guess_names`): gyro, accelerometer, time, a
   sample counter (left out), other quantities (left out). A header the sniffer took as
   a comment (EuRoC's ``#timestamp [ns],w_RS_S_x [rad s^-1],...``) is read for its names,
   and the columns keep the names the import gives them (``col1`` ...).
2. Columns the names do not place: a strictly increasing column that is not a counter
   ``0, 1, 2 ...`` is the time; the rest, in groups of three, are triads. The
   accelerometer is the triad that stays far from zero against its noise in every still
   stretch (gravity: |mean| / spread in the hundreds; a gyro at rest: its bias, a few):
   :func:`_steady_ratio`, split at :data:`GRAVITY_RATIO`. A lone gyro that never rests
   (a steady turn all along) looks like an accelerometer to this rule.
3. Units from the names when they give one, else from the data (:mod:`.guess_units`,
   every threshold stated there).

Whatever cannot be inferred is left as a placeholder (``FILL_IN``) that the import
refuses naming the key, with a comment saying why.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sinscli.errors import ArtefactError
from sinscli.recordings import guess_units as gu
from sinscli.recordings.guess_names import hint
from sinscli.recordings.guess_proposal import FILL_IN, FILL_IN_HZ, Proposal  # noqa: F401
from sinscli.recordings.guess_read import read_csv, read_npz

#: rows of a still-stretch window: a fiftieth of the record, within these bounds
WINDOW_ROWS = (8, 200)
#: |mean| / spread over the still stretches above which a lone triad is an accelerometer
GRAVITY_RATIO = 30.0
#: data rows a recording needs for a guess
MIN_ROWS = 3


def guess_mapping(path: Path | str) -> Proposal:
    """Propose a mapping for the recording at ``path`` (CSV or ``.npz``).

    Returns
    -------
    Proposal

    Raises
    ------
    ArtefactError
        Not a readable recording (naming the file): no such file, not CSV text or an
        archive, no line of numbers, fewer than three numeric columns or three rows.
    """
    from sinscli.io.atomic import require_file

    path = require_file(path, "a recording (CSV or .npz)")
    with open(path, "rb") as fh:
        npz = fh.read(4) == b"PK\x03\x04" or path.name.lower().endswith(".npz")
    prop = Proposal(head=[f"mapping proposed by `sinscli import --guess {path}`: check each",
                          "line (the comments say what each was inferred from), fill in any",
                          f"{FILL_IN}, then: sinscli import {path} --map THIS.yaml -o OUT.parquet"])
    prop.put("source", path.name)
    columns, n = (read_npz(path, prop) if npz else read_csv(path, prop))
    if n < MIN_ROWS:
        raise ArtefactError(f"{path}: not a recording: {n} data row(s); a guess needs at "
                            f"least {MIN_ROWS}")
    _infer(columns, n, prop)
    return prop


def _infer(columns: dict, n: int, prop: Proposal):
    hints = {k: hint(shown) for k, (shown, _, _) in columns.items()}
    cols, notes, time = _roles(columns, hints, prop)
    prop.put("columns", {s: cols[s] for s in ("gyro", "accel") if s in cols})
    for sensor in prop.mapping["columns"]:
        prop.notes[f"columns.{sensor}"] = notes[sensor]
    if "gyro" not in cols:
        prop.mapping["columns"]["gyro"] = FILL_IN
        prop.unknown.append("columns.gyro")
        prop.notes["columns.gyro"] = "no gyro triad found: UNKNOWN, name its 3 columns" + (
            " (an accelerometer-only file: with the gyro in a file of its own, write a "
            "files: mapping, docs/mapping.md example d)" if "accel" in cols else "")
    if time is not None:
        prop.mapping["columns"]["time"] = time
        prop.notes["columns.time"] = "by name" if hints[time].sensor == "time" else \
            "by data: strictly increasing"
    _units(columns, hints, cols, _window(columns, time, n), prop)
    _rate(columns, time, hints, prop)


def _roles(columns: dict, hints: dict, prop: Proposal):
    """({sensor: column(s)}, {sensor: how it was found}, the time column or None)."""
    cols: dict = {}
    notes: dict = {}
    for sensor in ("gyro", "accel"):
        named = [k for k in columns if hints[k].sensor == sensor]
        whole = [k for k in named if columns[k][1] is not None and columns[k][1].ndim == 2]
        axes: dict = {}
        for k in named:
            axes.setdefault(hints[k].axis, k)
        if whole:
            cols[sensor] = whole[0]
        elif all(a in axes for a in "xyz"):
            cols[sensor] = [axes[a] for a in "xyz"]
        else:
            continue
        notes[sensor] = "by name"
    left = [k for k in columns if hints[k].sensor is None]
    time = _time_column(columns, hints, left, prop)
    left = [k for k in left if k != time and not _counter(columns[k][1])]
    missing = [s for s in ("gyro", "accel") if s not in cols]
    if missing:
        _by_data(columns, left, missing, cols, notes, hints)
    return cols, notes, time


def _units(columns: dict, hints: dict, cols: dict, window: int, prop: Proposal):
    """gyro_unit, accel_unit (and a raw block for counts) into ``prop``; the accelerometer
    first, since counts there make integer gyro words counts too."""
    values = {s: _values(columns, c) for s, c in cols.items()}
    for sensor, v in values.items():
        total = len(columns[_names(cols[sensor])[0]][1])
        if len(v) < total:
            prop.head.append(f"{total - len(v)} {sensor} row(s) with a missing or non-numeric "
                             "value: the import refuses them (the guess used the others)")
    values = {s: v for s, v in values.items() if len(v) >= MIN_ROWS}
    units = {}
    for sensor in ("accel", "gyro"):
        if sensor not in values:
            continue
        v = values[sensor]
        quiet = gu.quietest(values.get("accel", v), window)
        if sensor == "accel":
            unit, why = gu.accel_unit(v, quiet)
        else:
            unit, why = gu.gyro_unit(v, quiet, units.get("accel") == "raw")
        named = {hints[c].unit for c in _names(cols[sensor])} - {None}
        if len(named) == 1:
            name_unit = named.pop()
            if unit == name_unit:
                agree = "; the data agree"
            elif unit is None or "assumed" in why:
                agree = f"; the data alone cannot tell ({why})"
            else:
                agree = f"; but the data say: {why}: check"
            unit, why = name_unit, f"unit from the column names{agree}"
        units[sensor] = unit
        units[sensor + "_why"] = why
    for sensor in ("gyro", "accel"):
        if sensor in values:
            unit = units[sensor]
            prop.put(f"{sensor}_unit", unit or FILL_IN, units[sensor + "_why"],
                     unknown=unit is None)
        elif sensor == "gyro" and "gyro" not in cols:
            prop.put("gyro_unit", FILL_IN, "UNKNOWN: no gyro columns", unknown=True)
    for sensor in ("gyro", "accel"):
        if sensor in cols and sensor not in values:
            prop.put(f"{sensor}_unit", FILL_IN, f"UNKNOWN: fewer than {MIN_ROWS} complete "
                     "rows", unknown=True)
    raw = [s for s in values if units[s] == "raw"]
    if raw:
        bits = 16 if all(np.abs(values[s]).max() <= 32768 for s in raw) else FILL_IN
        prop.put("raw", {"encoding": "signed", "bits": bits})
        prop.notes["raw.bits"] = ("counts within ±32768: signed 16-bit words assumed"
                                  if bits == 16 else "UNKNOWN word length: give raw.bits")
        if bits != 16:
            prop.unknown.append("raw.bits")


def _names(c) -> list:
    return [c] if isinstance(c, str) else list(c)


def _values(columns: dict, c) -> np.ndarray:
    """The (N, 3) values of a triad, its rows with a missing value left out (the import
    refuses those rows; the inferences use the others)."""
    v = columns[c][1] if isinstance(c, str) else np.stack([columns[k][1] for k in c], axis=1)
    return v[np.isfinite(v).all(axis=1)]


def _increasing(v) -> bool:
    return v is not None and v.ndim == 1 and len(v) > 1 and bool(np.all(np.diff(v) > 0))


def _counter(v) -> bool:
    """A sample counter: consecutive integers (0, 1, 2 ... or 1, 2, 3 ...)."""
    return v is not None and v.ndim == 1 and len(v) > 1 and bool(np.all(np.diff(v) == 1))


def _time_column(columns: dict, hints: dict, left: list, prop: Proposal):
    named = [k for k in columns if hints[k].sensor == "time"
             and (columns[k][1] is None or _increasing(columns[k][1]))]
    for k in columns:
        if hints[k].sensor == "time" and k not in named:
            prop.head.append(f"column {k!r} is named as a time but does not increase from "
                             "row to row (unsorted, repeated or missing stamps): not used; "
                             "if it is the time, give columns.time (and sort: true)")
    if named:
        return named[0]
    by_data = [k for k in left if _increasing(columns[k][1]) and not _counter(columns[k][1])]
    return by_data[0] if by_data else None


def _by_data(columns, left, missing, cols, notes, hints):
    """Triads among the unplaced numeric columns, in groups of three (ordered x, y, z when
    the names give the axes), the accelerometer the one most steadily far from zero."""
    singles = [k for k in left if columns[k][1] is not None and columns[k][1].ndim == 1]
    triads = [columns[k][1] is not None and columns[k][1].ndim == 2 and k for k in left]
    groups = [[k] for k in triads if k] + [singles[i:i + 3] for i in
                                           range(0, len(singles) - len(singles) % 3, 3)]
    scored = []
    for g in groups:
        if len(g) == 3 and all(hints[k].axis for k in g):
            g = sorted(g, key=lambda k: hints[k].axis)
        c = g[0] if len(g) == 1 else g
        v = _values(columns, c)
        if len(v) < MIN_ROWS:
            continue
        scored.append((_steady_ratio(v, max(WINDOW_ROWS[0], min(WINDOW_ROWS[1],
                                                                 len(v) // 50))), c))
    # gravity against its noise: hundreds; a gyro's bias against its noise: a few
    scored.sort(key=lambda rc: rc[0], reverse=True)
    if len(missing) == 2 and len(scored) >= 2:
        (ra, a), (rg, g) = scored[0], scored[-1]
        cols["accel"], cols["gyro"] = a, g
        notes["accel"] = f"by data: |mean|/spread at rest {_ratio(ra)} (gravity)"
        notes["gyro"] = f"by data: |mean|/spread at rest {_ratio(rg)}"
    elif len(scored) >= 1:
        for sensor in missing:
            r, c = scored[0] if sensor == "accel" else scored[-1]
            if (sensor == "accel") == (r > GRAVITY_RATIO):
                cols[sensor] = c
                notes[sensor] = f"by data: |mean|/spread at rest {_ratio(r)}" + (
                    " (gravity)" if sensor == "accel" else " (no gravity in it)")


def _ratio(r: float) -> str:
    return f"{r:.3g}" if r < 1e6 else "unbounded (no noise: identical samples)"


def _steady_ratio(v: np.ndarray, window: int) -> float:
    """The least |mean| / spread over the quietest quarter of the windows of ``window``
    rows: gravity keeps an accelerometer's high in every still window, while a gyro's
    falls to its bias/noise wherever it is at rest (a turn at a steady rate is as quiet
    as a rest, hence not the single quietest window)."""
    n = max(1, len(v) // window)
    parts = [v[k * window:(k + 1) * window] for k in range(n)]
    spread = np.array([float(np.median(p.std(axis=0))) for p in parts])
    floor = 1e-12 * (1.0 + float(np.abs(v).max()))
    ratio = np.array([float(np.linalg.norm(p.mean(axis=0))) for p in parts]) / (spread + floor)
    quiet = np.argsort(spread)[:max(1, n // 4)]
    return float(ratio[quiet].min())


def _window(columns, time, n) -> int:
    v = columns[time][1] if time is not None else None
    if v is not None and len(v) > 2:
        step = float(np.median(np.diff(v)))
        span = (v[-1] - v[0]) / step if step > 0 else n
        # rows in a fiftieth of the record, as without stamps: the unit is not known yet
        return int(max(WINDOW_ROWS[0], min(WINDOW_ROWS[1], span // 50)))
    return int(max(WINDOW_ROWS[0], min(WINDOW_ROWS[1], n // 50)))


def _rate(columns, time, hints, prop: Proposal):
    if time is not None:
        shown, v, ints = columns[time]
        if v is None:
            prop.put("time_unit", "datetime", "ISO 8601 date-times in the column")
            return
        steps = np.diff(ints) if ints is not None else np.diff(v)
        unit, why = gu.time_unit(float(v[0]), steps.astype(float), hints[time].unit)
        prop.put("time_unit", unit or FILL_IN, why + ("; the import fits the interval to the "
                                                      "stamps" if unit else ""),
                 unknown=unit is None)
        return
    key = prop.notes.pop("_rate_key", None)
    if key is not None:
        prop.put("sample_rate_key", key, "a scalar array named as a rate (Hz)")
        return
    prop.put("sample_rate_hz", FILL_IN_HZ, "UNKNOWN: no time column and no rate in the "
             "file; give the logger's rate in Hz", unknown=True)

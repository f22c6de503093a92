"""A proposed mapping for a recording nobody has described yet (``sinscli import --guess``).

The CSV is read by the import's own sniffer (:func:`.csv_dialect.read_csv_columns`), so
the dialect proposed is the one the import will use. Then, in order:

1. Column roles from the names (:mod:`.guess_names`): gyro, accelerometer, time, a
   sample counter (left out), other quantities (left out). A header the sniffer took as
   a comment (EuRoC's ``#timestamp [ns],w_RS_S_x [rad s^-1],...``) is read for its names,
   and the columns keep the names the import gives them (``col1`` ...).
2. Columns the names do not place: a strictly increasing column that is not a counter
   ``0, 1, 2 ...`` is the time; the rest, in groups of three, are triads, and the triad
   whose mean over its quietest stretch is largest against its spread there is the
   accelerometer (gravity: a ratio in the hundreds; a gyro's bias: a few).
3. Units from the names when they give one, else from the data (:mod:`.guess_units`,
   every threshold stated there).

Whatever cannot be inferred is left as a placeholder (``FILL_IN``) that the import
refuses naming the key, with a comment saying why.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sinscli.errors import ArtefactError
from sinscli.recordings import guess_units as gu
from sinscli.recordings.guess_names import hint, tokens

#: placeholder of a key the guess cannot fill (the import refuses it naming the key)
FILL_IN = "FILL_IN"
FILL_IN_HZ = "FILL_IN_HZ"
#: names of an archive's scalar holding the sample rate
RATE_WORDS = ("rate", "fs", "freq", "frequency", "hz", "sampling", "samplerate")
#: data rows of a CSV the guess reads at most (its inferences need a still stretch and a
#: few turns, not a whole day's log)
GUESS_ROWS = 200_000
#: rows of the quiet-stretch window when the rate is unknown: a fiftieth of the record,
#: within these bounds (with a time column: half a second of rows)
WINDOW_ROWS = (8, 200)


@dataclass
class Proposal:
    """A proposed mapping: its keys (``mapping``, as YAML would give them), a comment per
    key, the header lines, and the keys left as placeholders."""

    mapping: dict = field(default_factory=dict)
    notes: dict = field(default_factory=dict)
    head: list = field(default_factory=list)
    unknown: list = field(default_factory=list)

    def put(self, key: str, value, note: str = "", unknown: bool = False):
        self.mapping[key] = value
        if note:
            self.notes[key] = note
        if unknown:
            self.unknown.append(key)

    def text(self) -> str:
        """The proposal as YAML with comments."""
        out = [f"# {h}" for h in self.head]
        for key, value in self.mapping.items():
            if isinstance(value, dict):
                out.append(f"{key}:")
                for k, v in value.items():
                    out.append(_line(f"  {k}: {_yaml(v)}", self.notes.get(f"{key}.{k}")))
            else:
                out.append(_line(f"{key}: {_yaml(value)}", self.notes.get(key)))
        return "\n".join(out) + "\n"


def _yaml(value) -> str:
    if isinstance(value, str):
        bare = re.fullmatch(r"[A-Za-z_][A-Za-z0-9_./^-]*", value) and value.lower() not in \
            ("true", "false", "yes", "no", "on", "off", "null", "y", "n")
        return value if bare else json.dumps(value, ensure_ascii=False)  # JSON is YAML
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_yaml(v) for v in value) + "]"
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def _line(text: str, note: str | None) -> str:
    return f"{text}    # {note}" if note else text


def guess_mapping(path: Path | str) -> Proposal:
    """Propose a mapping for the recording at ``path`` (CSV or ``.npz``).

    Returns
    -------
    Proposal

    Raises
    ------
    ArtefactError
        Not a readable recording (naming the file): not CSV text, no line of numbers, or
        fewer than three numeric columns.
    """
    path = Path(path)
    with open(path, "rb") as fh:
        npz = fh.read(4) == b"PK\x03\x04" or path.name.lower().endswith(".npz")
    prop = Proposal(head=[f"mapping proposed by `sinscli import --guess {path}`: check each",
                          "line (the comments say what each was inferred from), fill in any",
                          f"{FILL_IN}, then: sinscli import {path} --map THIS.yaml -o OUT.parquet"])
    prop.put("source", path.name)
    columns, n = (_npz(path, prop) if npz else _csv(path, prop))
    _infer(columns, n, prop, path)
    return prop


def _csv(path: Path, prop: Proposal):
    import pandas as pd

    from sinscli.recordings.csv_dialect import read_csv_columns
    from sinscli.recordings.mapping import CsvDialect

    try:
        df, _, resolved = read_csv_columns(path, CsvDialect(), max_rows=GUESS_ROWS)
    except ArtefactError as exc:
        why = exc.message.removeprefix(f"{path}: ")
        raise ArtefactError(f"{path}: not a recording --guess can read ({why})") from None
    prop.head.append(f"{resolved.text()} (sniffed; written out below to confirm)")
    if len(df) == GUESS_ROWS:
        prop.head.append(f"the data inferences use the first {GUESS_ROWS} rows")
    delim = {"\t": "tab"}.get(resolved.delimiter, resolved.delimiter)
    prop.put("csv", {"delimiter": delim, "header_rows": resolved.header_rows,
                     "decimal": resolved.decimal})
    aliases = _commented_header(path, resolved, df.shape[1])
    if aliases:
        prop.notes["csv.header_rows"] = (f"the names are on a comment line ({', '.join(aliases)}): "
                                         "the columns are col1, col2 ...")
    columns = {}
    for j, name in enumerate(df.columns):
        col = df[name]
        if col.ndim != 1:
            continue
        shown = aliases[j] if aliases else str(name)
        if pd.api.types.is_numeric_dtype(col):
            ints = col.to_numpy(np.int64) if pd.api.types.is_integer_dtype(col) else None
            columns[str(name)] = (shown, col.to_numpy(float), ints)
        elif hint(shown).sensor == "time" and _is_datetime(col):
            columns[str(name)] = (shown, None, None)
    if sum(v[1] is not None for v in columns.values()) < 3:
        raise ArtefactError(f"{path}: not a recording: fewer than three numeric columns "
                            f"({resolved.text()}; columns {', '.join(map(str, df.columns))})")
    return columns, len(df)


def _is_datetime(col) -> bool:
    import pandas as pd

    head = col.dropna().astype(str).head(5)
    return bool(len(head)) and not pd.to_datetime(head, format="ISO8601", errors="coerce",
                                                  utc=True).isna().any()


def _commented_header(path: Path, resolved, width: int) -> list[str] | None:
    """The names of a header written as a comment line just before the data (EuRoC's
    ``#timestamp [ns],...``), when the sniffer found no header row; else None."""
    from sinscli.recordings.csv_dialect import _split
    import itertools

    if resolved.header_rows or not resolved.comment:
        return None
    with open(path, encoding="utf-8", errors="replace") as fh:
        lines = [s.strip() for s in itertools.islice(fh, 200)]
    before = None
    for s in lines:
        if not s:
            continue
        prefix = next((p for p in resolved.comment if s.startswith(p)), None)
        if prefix is None:
            break
        before = s[len(prefix):]
    if before is None:
        return None
    names = _split(before, resolved.delimiter)
    return names if len(names) == width and any(hint(n).sensor for n in names) else None


def _npz(path: Path, prop: Proposal):
    try:
        with np.load(path, allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
    except Exception as exc:                 # zipfile, pickle or format errors alike
        raise ArtefactError(f"{path}: not a readable .npz archive ({type(exc).__name__})") \
            from None
    prop.head.append("an .npz archive: " + ", ".join(
        f"{k} {'x'.join(map(str, a.shape)) or 'scalar'}" for k, a in arrays.items()))
    rate = [k for k, a in arrays.items() if a.size == 1 and np.issubdtype(a.dtype, np.number)
            and any(t in RATE_WORDS or t.startswith("sampl") for t in tokens(k))]
    if rate:
        prop.notes["_rate_key"] = rate[0]
    columns, n = {}, max((len(a) for a in arrays.values() if a.ndim >= 1), default=0)
    for k, a in arrays.items():
        if a.ndim == 2 and a.shape[1] == 3 and np.issubdtype(a.dtype, np.number):
            columns[k] = (k, a.astype(float), None)          # a whole triad
        elif a.ndim == 1 and len(a) == n and np.issubdtype(a.dtype, np.number):
            ints = a.astype(np.int64) if np.issubdtype(a.dtype, np.integer) else None
            columns[k] = (k, a.astype(float), ints)
    if not columns:
        raise ArtefactError(f"{path}: not a recording: no numeric array of N rows or N x 3")
    return columns, n


def _infer(columns: dict, n: int, prop: Proposal, path: Path):
    hints = {k: hint(shown) for k, (shown, _, _) in columns.items()}
    cols: dict = {}
    notes: dict = {}
    left = [k for k in columns if hints[k].sensor is None]
    for sensor in ("gyro", "accel"):
        named = [k for k in columns if hints[k].sensor == sensor]
        whole = [k for k in named if columns[k][1] is not None and columns[k][1].ndim == 2]
        axes = {}
        for k in named:
            axes.setdefault(hints[k].axis, k)
        if whole:
            cols[sensor] = whole[0]
        elif all(a in axes for a in "xyz"):
            cols[sensor] = [axes[a] for a in "xyz"]
        else:
            continue
        notes[sensor] = "by name"
    time = _time_column(columns, hints, left)
    if time is not None and time in left:
        left.remove(time)
    left = [k for k in left if not _counter(columns[k][1])]
    missing = [s for s in ("gyro", "accel") if s not in cols]
    if missing:
        _by_data(columns, left, missing, cols, notes, hints)
    prop.put("columns", {})
    for sensor in ("gyro", "accel"):
        if sensor in cols:
            prop.mapping["columns"][sensor] = cols[sensor]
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
    window = _window(columns, time, n)
    values = {s: _values(columns, c) for s, c in cols.items()}
    accel_raw = False
    for sensor in ("gyro", "accel"):
        key = f"{sensor}_unit"
        if sensor not in values:
            if sensor == "gyro":
                prop.put(key, FILL_IN, "UNKNOWN: no gyro columns", unknown=True)
            continue
        v = values[sensor]
        quiet = gu.quietest(values.get("accel", v), window)
        named = {hints[c].unit for c in _names(cols[sensor])} - {None}
        if sensor == "accel":
            unit, why = gu.accel_unit(v, quiet)
            accel_raw = unit == "raw"
        else:
            unit, why = gu.gyro_unit(v, quiet, accel_raw)
        if len(named) == 1:
            name_unit = named.pop()
            if unit == name_unit:
                agree = "; the data agree"
            elif unit is None or "assumed" in why:
                agree = f"; the data alone cannot tell ({why})"
            else:
                agree = f"; but the data say: {why}: check"
            unit, why = name_unit, f"unit from the column names{agree}"
        prop.put(key, unit or FILL_IN, why, unknown=unit is None)
    if "raw" in (prop.mapping.get("gyro_unit"), prop.mapping.get("accel_unit")):
        bits = 16 if all(np.abs(values[s]).max() <= 32768 for s in values
                         if prop.mapping.get(f"{s}_unit") == "raw") else FILL_IN
        prop.put("raw", {"encoding": "signed", "bits": bits})
        prop.notes["raw.bits"] = ("counts within ±32768: signed 16-bit words assumed"
                                  if bits == 16 else "UNKNOWN word length: give raw.bits")
        if bits != 16:
            prop.unknown.append("raw.bits")
    _rate(columns, time, hints, prop)


def _names(c) -> list:
    return [c] if isinstance(c, str) else list(c)


def _values(columns: dict, c) -> np.ndarray:
    if isinstance(c, str):
        return columns[c][1]
    return np.stack([columns[k][1] for k in c], axis=1)


def _increasing(v) -> bool:
    return v is not None and v.ndim == 1 and len(v) > 1 and bool(np.all(np.diff(v) > 0))


def _counter(v) -> bool:
    """A sample counter: consecutive integers (0, 1, 2 ... or 1, 2, 3 ...)."""
    return v is not None and v.ndim == 1 and len(v) > 1 and bool(np.all(np.diff(v) == 1))


def _time_column(columns: dict, hints: dict, left: list):
    named = [k for k in columns if hints[k].sensor == "time"
             and (columns[k][1] is None or _increasing(columns[k][1]))]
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
        scored.append((_steady_ratio(v, max(WINDOW_ROWS[0], min(WINDOW_ROWS[1],
                                                                 len(v) // 50))), c))
    # gravity against its noise: hundreds; a gyro's bias against its noise: a few
    scored.sort(key=lambda rc: rc[0], reverse=True)
    if len(missing) == 2 and len(scored) >= 2:
        (ra, a), (rg, g) = scored[0], scored[-1]
        cols["accel"], cols["gyro"] = a, g
        notes["accel"] = f"by data: |mean|/spread at rest {ra:.3g} (gravity)"
        notes["gyro"] = f"by data: |mean|/spread at rest {rg:.3g}"
    elif len(scored) >= 1:
        for sensor in missing:
            r, c = scored[0] if sensor == "accel" else scored[-1]
            if (sensor == "accel") == (r > 30):        # 30: between a bias and gravity
                cols[sensor] = c
                notes[sensor] = f"by data: |mean|/spread at rest {r:.3g}" + (
                    " (gravity)" if sensor == "accel" else " (no gravity in it)")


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

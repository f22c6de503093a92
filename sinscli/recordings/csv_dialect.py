"""CSV text in any common dialect -> named columns, with the dialect sniffed where the
mapping leaves it out.

The file is read in two passes: one over its lines (which lines to skip, a sample of the
first :data:`SNIFF_LINES` others), then pandas's C parser over the data lines only.

Sniffing, key by key (``csv.<key>`` in the mapping; a key given is used as given):

``comment``
    full-line comments only: a line whose first non-blank characters are the prefix is
    skipped, wherever it is. Sniffed: every prefix of :data:`COMMENT_PREFIXES` that begins
    some line (numbers never do).
``delimiter``
    the first of tab, ``;``, ``|``, ``,`` that occurs the same number of times (at least
    once) on :data:`CONSISTENT` of the sampled lines; else runs of blanks if they split
    the lines consistently; else one column. Tab and ``;`` come before ``,`` because a
    file separated by them may use ``,`` as its decimal mark.
``header_rows``
    the lines before the first line of numbers (at least half of its fields numeric).
``decimal``
    ``,`` when the delimiter is not ``,`` and the sampled data hold numbers written with a
    decimal comma (``-0,61``) and none with a point; else ``.``.

Blank lines and the first ``skip_rows`` lines are always skipped. Column names come from
the header: with one header row, its cells; with several, the row ``name_row`` or, by
default, each column's cells joined by ``.`` (an empty cell of an upper row takes the
cell to its left, as a merged cell would: ``gyro,,`` over ``x,y,z`` names ``gyro.x``,
``gyro.y``, ``gyro.z``); with none, ``col1``, ``col2``, ... Quoted fields may not span lines.
"""

from __future__ import annotations

import csv
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sinscli.errors import ArtefactError
from sinscli.recordings.mapping import DELIMITER_ALIASES, CsvDialect

#: lines sampled for sniffing
SNIFF_LINES = 64
#: comment prefixes the sniffer recognises
COMMENT_PREFIXES = ("#", "%", "//")
#: share of sampled lines that must agree on a delimiter's count
CONSISTENT = 0.8
_NUMBER = {".": re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$|^[+-]?(nan|inf)$", re.I),
           ",": re.compile(r"^[+-]?(\d+,?\d*|,\d+)([eE][+-]?\d+)?$|^[+-]?(nan|inf)$", re.I)}
_DECIMAL_COMMA = re.compile(r"^[+-]?\d*,\d+([eE][+-]?\d+)?$")
_DECIMAL_POINT = re.compile(r"^[+-]?\d*\.\d+([eE][+-]?\d+)?$")


@dataclass(frozen=True)
class Resolved:
    """The dialect actually used (given or sniffed), for messages and the metadata."""

    delimiter: str
    header_rows: int
    comment: tuple[str, ...]
    skip_rows: int
    decimal: str
    header_lines: tuple[int, ...]             # 1-based line numbers of the header rows
    sniffed: tuple[str, ...]                  # the keys that were sniffed
    #: the last line, cut short while written (no newline after it, fields missing), and
    #: dropped: {"line": 1-based, "fields": found, "of": expected}, or None
    dropped_last: dict | None = None

    def text(self) -> str:
        d = {"\t": "tab", "whitespace": "blanks"}.get(self.delimiter, repr(self.delimiter))
        head = (f"{self.header_rows} header row(s) at line(s) "
                f"{', '.join(map(str, self.header_lines))}" if self.header_rows
                else "no header row")
        com = f", comments {', '.join(map(repr, self.comment))}" if self.comment else ""
        return f"read as: delimiter {d}, {head}{com}, decimal {self.decimal!r}"

    def record(self) -> dict:
        out = {"delimiter": self.delimiter, "header_rows": self.header_rows,
               "comment": list(self.comment), "skip_rows": self.skip_rows,
               "decimal": self.decimal, "sniffed": list(self.sniffed)}
        if self.dropped_last is not None:
            out["dropped_partial_last_line"] = dict(self.dropped_last)
        return out


def _split(line: str, delimiter: str) -> list[str]:
    if delimiter == "whitespace":
        return line.split()
    return [c.strip() for c in next(csv.reader([line], delimiter=delimiter))]


def _sniff_delimiter(lines: list[str]) -> str:
    for cand in ("\t", ";", "|", ","):
        counts = [line.count(cand) for line in lines]
        mode = max(set(counts), key=counts.count)
        if mode >= 1 and counts.count(mode) >= CONSISTENT * len(counts):
            return cand
    widths = [len(line.split()) for line in lines]
    mode = max(set(widths), key=widths.count)
    if mode >= 2 and widths.count(mode) >= CONSISTENT * len(widths):
        return "whitespace"
    return ","


def _is_data(fields: list[str], decimal: str) -> bool:
    numeric = sum(bool(_NUMBER[decimal].match(f)) for f in fields if f)
    return numeric >= max(1, len(fields) / 2)


#: leading bytes of the compressed files read as they are -> (name, pandas compression)
_MAGIC = ((b"\x1f\x8b", "gzip"), (b"BZh", "bz2"), (b"\xfd7zXZ\x00", "xz"),
          (b"\x28\xb5\x2f\xfd", "zstd"))


def compression_of(path: Path) -> str | None:
    """'gzip', 'bz2', 'xz' or 'zstd' from the file's first bytes (not its name), or None."""
    with open(path, "rb") as fh:
        head = fh.read(8)
    return next((name for magic, name in _MAGIC if head.startswith(magic)), None)


def _opener(path: Path, compression: str | None):
    """A function opening ``path`` as bytes, decompressed."""
    import bz2
    import gzip
    import lzma

    if compression == "zstd":
        try:
            import zstandard  # noqa: F401 - pandas reads zstd through it
        except ImportError:
            raise ArtefactError(f"{path}: a zstd-compressed file, and the zstandard module is "
                                f"not installed: decompress it first (zstd -d {path}) or "
                                "install the optional extra: pip install 'sinscli[zstd]'") \
                from None
        import zstandard

        return lambda: zstandard.open(path, "rb")
    return {None: lambda: open(path, "rb"), "gzip": lambda: gzip.open(path, "rb"),
            "bz2": lambda: bz2.open(path, "rb"), "xz": lambda: lzma.open(path, "rb")}[compression]


def _encoding(dialect) -> str:
    enc = dialect.encoding
    return "utf-8-sig" if enc.lower().replace("_", "-") in ("utf-8", "utf8") else enc


def _undecodable(path: Path, compression, encoding: str) -> str:
    """Where the text stops being ``encoding``, and what it looks like: one sentence."""
    with _opener(path, compression)() as fh:
        for n, raw in enumerate(fh, 1):
            try:
                raw.decode(encoding)
            except UnicodeDecodeError as exc:
                byte = raw[exc.start]
                latin = raw.decode("latin-1").rstrip("\r\n")
                hint = (f"; read as latin-1 the line is {latin[:60]!r}: if the logger writes "
                        "Latin-1 / Windows-1252, give csv.encoding: latin-1 (or cp1252) in "
                        "the mapping") if encoding.startswith("utf") else ""
                return (f"not {_shown(encoding)} text: byte 0x{byte:02x} at line {n}, "
                        f"column {exc.start + 1}{hint}")
    return f"not {_shown(encoding)} text"


def _shown(encoding: str) -> str:
    return "UTF-8" if encoding.lower().replace("_", "-") in ("utf-8", "utf8") else encoding


def _scan(path: Path, dialect: CsvDialect, compression: str | None = None):
    """One pass over the lines: the lines to skip, the first non-skipped ones, the count,
    and whether the last line ends with a newline."""
    import io

    given = (dialect.comment,) if dialect.comment is not None else None
    blank_or_top, by_prefix, head = [], {p: [] for p in (given or COMMENT_PREFIXES)}, []
    n, line = 0, "\n"
    raw = _opener(path, compression)()
    with io.TextIOWrapper(raw, encoding=_encoding(dialect)) as fh:
        for n, line in enumerate(fh, 1):
            i = n - 1
            s = line.strip()
            if i < dialect.skip_rows or not s:
                blank_or_top.append(i)
                continue
            hit = next((p for p in by_prefix if s.startswith(p)), None)
            if hit is not None:
                by_prefix[hit].append(i)
            elif len(head) < SNIFF_LINES:
                head.append((i, line.rstrip("\r\n")))
    comments = tuple(p for p, rows in by_prefix.items() if rows or given)
    skipped = set(blank_or_top)
    for p in comments:
        skipped.update(by_prefix[p])
    return n, skipped, comments, head, line.endswith(("\n", "\r"))


def read_csv_columns(path: Path, dialect: CsvDialect, max_rows: int | None = None):
    """The data of a CSV as a DataFrame with named columns.

    Parameters
    ----------
    path : the file
    dialect : the mapping's ``csv`` keys (None fields are sniffed)
    max_rows : read at most this many data rows (None: all); the first ones

    Returns
    -------
    df : pandas.DataFrame, one column per field, numeric where the text is
    lines : ndarray of int or None, the 1-based line number of each data row (None when
        quoted fields span lines and the count does not match)
    resolved : :class:`Resolved`

    Raises
    ------
    ArtefactError
        Unreadable text, no line of numbers, or rows of more fields than the first.
    """
    import pandas as pd

    compression = compression_of(path)
    with _opener(path, compression)() as fh:
        if b"\x00" in fh.read(4096):
            raise ArtefactError(f"{path}: not a readable CSV (a binary file, not CSV text: "
                                "NUL bytes near its start)")
    try:
        n_lines, skipped, comments, head, ends_newline = _scan(path, dialect, compression)
    except UnicodeDecodeError:
        what = _undecodable(path, compression, _encoding(dialect).replace("-sig", ""))
        raise ArtefactError(f"{path}: not a readable CSV ({what})") from None
    except (OSError, EOFError) as exc:            # a damaged or cut compressed stream
        raise ArtefactError(f"{path}: not a readable {compression or 'text'} file "
                            f"({str(exc).splitlines()[0] if str(exc) else type(exc).__name__})"
                            ) from None
    if not head:
        raise ArtefactError(f"{path}: no data lines (empty, or only comments and blank lines)")
    sniffed = []
    delimiter = DELIMITER_ALIASES.get(dialect.delimiter, dialect.delimiter)
    if delimiter is None:
        delimiter = _sniff_delimiter([text for _, text in head])
        sniffed.append("delimiter")
    decimal = dialect.decimal
    header_rows = dialect.header_rows
    if header_rows is None:
        sniffed.append("header_rows")
        dec = decimal or ("," if delimiter != "," else ".")
        header_rows = next((k for k, (_, text) in enumerate(head)
                            if _is_data(_split(text, delimiter), dec)
                            or _is_data(_split(text, delimiter), ".")), None)
        if header_rows is None:
            raise ArtefactError(f"{path}: no line of numbers among the first {len(head)} "
                                "lines after the comments: set csv.header_rows (and "
                                "csv.delimiter) in the mapping")
    if header_rows > len(head):
        raise ArtefactError(f"{path}: csv.header_rows {header_rows} but the file has only "
                            f"{len(head)} line(s) after skip_rows and comments")
    sample = [_split(text, delimiter) for _, text in head[header_rows:]]
    if decimal is None:
        sniffed.append("decimal")
        fields = [f for row in sample for f in row]
        comma = delimiter != "," and any(_DECIMAL_COMMA.match(f) for f in fields) \
            and not any(_DECIMAL_POINT.match(f) for f in fields)
        decimal = "," if comma else "."
    if dialect.comment is None:
        sniffed.append("comment")
    header = [_split(text, delimiter) for _, text in head[:header_rows]]
    names = _names(header, dialect.name_row, path)
    header_idx = [i for i, _ in head[:header_rows]]
    resolved = Resolved(delimiter, header_rows, comments, dialect.skip_rows, decimal,
                        tuple(i + 1 for i in header_idx), tuple(sniffed))
    skip = skipped | set(header_idx)
    sep = r"\s+" if delimiter == "whitespace" else delimiter
    try:
        df = pd.read_csv(path, sep=sep, header=None, skiprows=sorted(skip), decimal=decimal,
                         engine="c", encoding=_encoding(dialect), skip_blank_lines=True,
                         low_memory=False, skipinitialspace=True,
                         compression=compression, nrows=max_rows)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, ValueError) as exc:
        raise ArtefactError(f"{path}: not a readable CSV ({_parser_problem(exc)}; "
                            f"{resolved.text()})") from None
    width = df.shape[1]
    if not names:
        names = [f"col{j + 1}" for j in range(width)]
    names = (names + [f"col{j + 1}" for j in range(len(names), width)])[:width]
    df.columns = names
    lines = np.setdiff1d(np.arange(n_lines), np.fromiter(skip, dtype=np.int64, count=len(skip)))
    if max_rows is not None and len(df) == max_rows:
        lines = lines[:max_rows]
    lines = lines + 1 if len(lines) == len(df) else None
    whole = max_rows is None or len(df) < max_rows
    cut = None if ends_newline or not whole else _partial_last_row(df)
    if cut is not None:
        # a logger killed mid-write: the last line has no newline and fewer fields
        from dataclasses import replace

        df = df.iloc[:-1]
        cut["line"] = int(lines[-1]) if lines is not None else None
        lines = lines[:-1] if lines is not None else None
        resolved = replace(resolved, dropped_last=cut)
    return df, lines, resolved


#: pandas' C tokenizer on a row longer than the first
_TOO_MANY = re.compile(r"Expected (\d+) fields in line (\d+), saw (\d+)")


def _parser_problem(exc: Exception) -> str:
    """What pandas' parser found, in our words (its line numbers are the file's, 1-based,
    as ours are), never its tokenizer's text."""
    text = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    m = _TOO_MANY.search(text)
    if m:
        return (f"line {m[2]} has {m[3]} fields, the rows before it {m[1]}: a row with "
                "extra fields, or a delimiter inside a field")
    text = re.sub(r"^Error tokenizing data\.\s*", "", text)
    return re.sub(r"^C error:\s*", "", text)


def _partial_last_row(df) -> dict | None:
    """{"fields", "of"} when the last data row of a file that ends without a newline misses
    fields (empty cells where the row before has values), else None."""
    if len(df) < 2:
        return None
    tail = df.iloc[-1].isna().to_numpy()
    before = df.iloc[-2].isna().to_numpy()
    if not (tail & ~before).any():
        return None
    n = df.shape[1]
    return {"fields": int(n - tail.sum()), "of": int(n)}


def _names(header: list[list[str]], name_row: int | None, path: Path) -> list[str]:
    if not header:
        return []
    if name_row is not None:
        if name_row >= len(header):
            raise ArtefactError(f"{path}: csv.name_row {name_row} but the file has "
                                f"{len(header)} header row(s)")
        return list(header[name_row])
    width = max(len(r) for r in header)
    rows = [r + [""] * (width - len(r)) for r in header]
    for r in rows[:-1]:                      # merged cells of the upper rows
        for j in range(1, width):
            if not r[j]:
                r[j] = r[j - 1]
    return [".".join(c for c in (r[j] for r in rows) if c) for j in range(width)]

"""Section labels from a JSON file of sample ranges (mapping ``sections_json``)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from sinscli.errors import ArtefactError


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

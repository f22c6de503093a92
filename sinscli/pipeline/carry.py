"""Carry the attitude across a gap: the next segment of a split import starts from the
last attitude of the previous one (``integrate --continue-from ATT.parquet``).

`import --split-gaps` writes one IMU Parquet per stretch between gaps, on one time axis.
Integrating segment k+1 from the attitude segment k ended with is then the user's
explicit choice, with what it assumes said: nothing was measured during the gap, so the
attitude is carried unchanged over it, and the body's rotation there is an error of the
carried attitude (at most the largest rate near the gap times its length).

What is checked, from the record identity every attitude carries in its metadata
(``record``: the recording file, its mapping, its first stamp ``t0_s`` and its
``segment``): that the attitude was integrated from the segment just before this one of
the same recording, up to that segment's end, in the same frame.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sinscli.errors import SinsError

#: the attitude must end within this many sample intervals of its segment's last stamp
END_TOLERANCE_SAMPLES = 2


def record_identity(meta: dict) -> dict:
    """What identifies an IMU record for :func:`carried_attitude`: its recording file, its
    mapping, its first stamp on the recording's clock and its segment (None unless split)."""
    return {"source": meta.get("source"), "mapping": meta.get("mapping"),
            "t0_s": meta.get("t0_s"), "segment": meta.get("segment"),
            "sample_interval_s": meta.get("sample_interval_s")}


def carried_attitude(path: Path | str, conv: str, t_start: float, record_meta: dict):
    """(DCM body -> reference (3, 3), source label): the last attitude of ``path`` (an
    attitude Parquet), checked to be the previous segment's of the record ``record_meta``
    (its metadata), ending where that segment ends; ``t_start`` s the new integration's
    first stamp.

    Raises
    ------
    SinsError
        Naming the attitude file (option ``continue_from``): not an attitude of a split
        import's segment, of another recording or frame, of a segment other than the one
        before, or ending before its segment does.
    """
    from sinscli.attitude import dcm_from_quat
    from sinscli.pipeline.rows import read_rows
    from sinscli.stream.source import TableStream

    def bad(text):
        return SinsError(text, option="continue_from", value=str(path))

    # the metadata and the last row only: an hour's attitude is not read to carry one
    table = TableStream(path, "attitude")
    if table.rows == 0:
        raise bad("holds no attitude to carry (0 rows)")
    # read before judging the metadata: a damaged file is named as damaged first
    last = read_rows(table, ["t", "q0", "q1", "q2", "q3"], table.rows - 1, table.rows)
    prev = table.meta.get("record") or {}
    here = record_identity(record_meta)
    if here["segment"] is None:
        raise bad("continues a split import's segments, but the record is not a segment "
                  "of one (no metadata 'segment'; `sinscli import --split-gaps` writes them)")
    if prev.get("segment") is None:
        raise bad("is not the attitude of a segment of a split import (its metadata "
                  "'record.segment' is missing)")
    for key, what in (("source", "recording"), ("mapping", "mapping"), ("t0_s", "first stamp")):
        if prev.get(key) != here[key]:
            raise bad(f"was integrated from another {what} ({prev.get(key)!r}, this record's "
                      f"{here[key]!r})")
    k_prev, k = int(prev["segment"]["index"]), int(here["segment"]["index"])
    if k == 1:
        raise bad("the record is segment 1, the first: it has no segment before it to "
                  "continue (give it an initial attitude of its own)")
    if k_prev != k - 1:
        raise bad(f"ends segment {k_prev}, but this record is segment {k} of "
                  f"{here['segment']['count']}: continue from segment {k - 1}'s attitude")
    if table.meta.get("frame") != conv:
        raise bad(f"is in frame {table.meta.get('frame')!r}, the record in {conv!r}")
    t_last = float(last["t"][0])
    seg_end = float(prev["segment"]["t_end_s"])
    h = float(prev.get("sample_interval_s") or here["sample_interval_s"])
    # a method's last update may leave up to one update interval of samples unused
    slack = float(table.meta.get("update_interval_s") or h) + END_TOLERANCE_SAMPLES * h
    if t_last < seg_end - slack - 1e-9:
        raise bad(f"ends at {t_last:g} s, before its segment does ({seg_end:g} s): integrate "
                  "the whole previous segment (every update; no --window)")
    first = float(here["segment"]["t_start_s"])
    if t_start > first + 1e-9 * max(1.0, abs(first)):
        raise bad(f"carries the attitude to where this segment starts ({first:g} s), but the "
                  f"integration starts at {t_start:g} s: the measured rotation in between "
                  "would be lost; integrate the segment from its start (no --window or "
                  "--section)")
    q = np.array([last[c][0] for c in ("q0", "q1", "q2", "q3")], dtype=float)
    gap = float(t_start - t_last)
    if not gap > 0:
        raise bad(f"ends at {t_last:g} s, not before this segment starts ({t_start:g} s)")
    c = dcm_from_quat(q / np.linalg.norm(q))
    return c, (f"carried from {path} (segment {k_prev}'s last attitude, t = {t_last:g} s) "
               f"across the {gap:.6g} s gap unchanged: the rotation during the gap is not "
               "measured")


def carried_bias(path: Path | str):
    """(bias rad/s (3,), info) the previous segment's integration removed (its metadata
    ``gyro_bias``), for the next segment to remove too; None when it removed none. The
    bias of one run of a sensor does not change across a logger's gap; a ``--bias-window``
    of this segment overrides it."""
    from sinscli.stream.source import TableStream

    info = TableStream(path, "attitude").meta.get("gyro_bias")
    if not isinstance(info, dict) or info.get("bias_rad_s") is None:
        return None
    b = np.asarray(info["bias_rad_s"], dtype=float)
    if b.shape != (3,) or not np.all(np.isfinite(b)):
        return None
    return b, {"source": f"carried from {path} ({info.get('source')})",
               "note": info.get("note", ""), "bias_rad_s": b.tolist(),
               "needs_attitude": False}

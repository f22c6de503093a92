"""The record of `sinscli simulate motion` made and written part by part: the file
:func:`sinscli.motion.config.simulate_record` and :func:`sinscli.io.write_table` make of
the whole record, byte for byte, in memory bounded by a part and a few row groups.

Every value is computed elementwise from its sample index alone, by the same floating-
point operations as the whole-record path (its own numpy functions, or for the thesis
coning :mod:`sinscli.motion.coning_parts`, checked against them on the first part), so a
part's rows are those rows of the whole record bit for bit. The one choice made over the
whole record, the quadrature rule of the increments, is made once before the first part
(:func:`sinscli.motion.base.increment_span`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Iterator

import numpy as np

#: rows computed at a time: the temporaries of a part (a few (rows, nodes, 3) arrays)
#: stay in the caches, which is most of the speed-up over the whole record at once
CHUNK_ROWS = 1 << 14


def record_parts(cfg, chunk_rows: int | None = None) -> Iterator[dict]:
    """The columns of ``simulate_record(cfg)``, ``chunk_rows`` rows at a time.

    The thesis coning's rows are made by :mod:`sinscli.motion.coning_parts` (the same bits
    in fewer passes), checked against the general path on the first part.

    Parameters
    ----------
    cfg : :class:`sinscli.motion.config.SimulationConfig`.
    chunk_rows : rows per part [default :data:`CHUNK_ROWS`].

    Yields
    ------
    dict
        Column name -> (m,) float64: ``t`` (s), ``gyro_x..z`` (rad or rad/s),
        ``accel_x..z`` (m/s²), ``truth_q0..3``, in the table's order.
    """
    from sinscli.earth import normal_gravity
    from sinscli.io.schemas import ACCEL, GYRO, T, TRUTH_Q
    from sinscli.motion import coning_parts
    from sinscli.motion.base import increment_span

    chunk = int(chunk_rows or CHUNK_ROWS)
    if chunk < 1:
        raise ValueError(f"chunk_rows must be positive, got {chunk_rows!r}")
    motion = cfg.motion.build()
    h, n, kind = cfg.sample_interval, cfg.samples, cfg.gyro_kind
    span = increment_span(h, n) if kind == "increment" else None
    g = float(normal_gravity(cfg.motion.latitude))
    names = (T, *GYRO, *ACCEL, *TRUTH_Q)
    fast = coning_parts.applies(motion)
    for a in range(0, n, chunk):
        m = min(chunk, n - a)
        if not fast:
            cols = _general_rows(motion, h, a, m, kind, span, g)
        else:
            cols = coning_parts.coning_rows(motion, h, a, m, kind, span, g,
                                            lambda t: _truth(motion, t, g))
            if a == 0:      # the proof on this numpy: the general path's bits, or its rows
                general = _general_rows(motion, h, a, m, kind, span, g)
                fast = all(_same_bits(x, y) for x, y in zip(cols, general))
                cols = cols if fast else general
        yield dict(zip(names, cols))


def _truth(motion, t: np.ndarray, g: float):
    """(f (n, 3) m/s², q (n, 4)) at ``t`` (s) as ``simulate_record`` computes them."""
    from sinscli.attitude import quat_from_dcm

    c = motion.dcm(t)
    return np.einsum("kji,j->ki", c, np.array([0.0, 0.0, g])), quat_from_dcm(c)


def _general_rows(motion, h: float, a: int, m: int, kind: str, span, g: float) -> list:
    """Rows a … a + m − 1 of the columns, by the operations of ``simulate_record``."""
    from sinscli.motion.base import gyro_samples

    gyro = gyro_samples(motion, h, m, kind, first=a, span=span)
    t = h * (np.arange(a, a + m) + (1.0 if kind == "increment" else 0.0))
    f, q = _truth(motion, t, g)
    return [t, *gyro.T, *f.T, *q.T]


def _same_bits(x: np.ndarray, y: np.ndarray) -> bool:
    return np.ascontiguousarray(x).tobytes() == np.ascontiguousarray(y).tobytes()


def part_count(cfg, chunk_rows: int | None = None) -> int:
    """The parts :func:`record_parts` yields for ``cfg``."""
    chunk = int(chunk_rows or CHUNK_ROWS)
    return -(-cfg.samples // chunk)


def write_record(cfg, path: Path | str, force: bool = False, command: str = "simulate motion",
                 chunk_rows: int | None = None, progress=None) -> int:
    """Write the IMU Parquet of ``cfg`` to ``path`` (atomic; refused if it exists unless
    ``force``) as it is computed, ``chunk_rows`` rows at a time.

    The file is that of ``sinscli.api.simulate_motion(cfg)`` saved with metadata
    ``command`` = ``command``, byte for byte. ``progress()`` is called as each of the
    :func:`part_count` parts is handed to the writer. Returns the rows written.
    """
    from sinscli.config import to_dict
    from sinscli.motion.config import record_layout
    from sinscli.stream.parquet_parts import write_table_parts

    units, meta = record_layout(cfg)
    meta.update({"command": command, "config": to_dict(cfg)})
    parts = record_parts(cfg, chunk_rows)
    if progress is not None:
        parts = _counted(parts, progress)
    write_table_parts(path, parts, cfg.samples, "imu", units, meta, force=force)
    return cfg.samples


def _counted(parts, progress):
    for part in parts:
        yield part
        progress()

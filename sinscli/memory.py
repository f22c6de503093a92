"""Memory checked before allocation: a run too large is refused up front.

Memory before allocation: what a run will hold at its peak, checked against what the
machine has available, so that a run too large is refused with both figures instead of
failing half-way with ``MemoryError``.

The per-unit figures are peak resident memory measured on runs of 10⁵–10⁶ samples (numpy,
pandas and pyarrow copies included; the interpreter and libraries, ~0.2 GB, excluded), with
a margin. What is available is ``MemAvailable`` of ``/proc/meminfo`` (Linux), else free
physical pages (``os.sysconf``); the environment variable ``SINSCLI_MEMORY_LIMIT`` (bytes,
or with a suffix K, M, G, T) lowers it, e.g. to leave room for other jobs. A run may plan
to use :data:`USABLE_FRACTION` of it.
"""

from __future__ import annotations

import os
import re

from sinscli.errors import ResourceError

#: the share of the available memory a run may plan to use
USABLE_FRACTION = 0.8
#: environment variable capping the available memory (bytes; suffixes K, M, G, T)
LIMIT_ENV = "SINSCLI_MEMORY_LIMIT"

#: `simulate motion`: bytes per sample (columns, DataFrame, Arrow table, Parquet buffers)
MOTION_BYTES_PER_SAMPLE = 450
#: ... plus, for increments by quadrature, bytes per sample and Gauss–Legendre node
MOTION_BYTES_PER_NODE = 45
#: `simulate calibration`: bytes per sample of the session
SESSION_BYTES_PER_SAMPLE = 400
#: a coning estimate over one window holding the whole span: its stamps and rates, and
#: the least-squares fit's work arrays (the streamed integration needs no per-sample estimate)
CONING_BYTES_PER_SAMPLE = 200
#: `sweep-coning`: bytes per gyro sample of the largest case (data of every method kept)
SWEEP_BYTES_PER_SAMPLE = 800
#: `calibrate --study`: bytes per row of the per-run table (runs x methods x cases)
STUDY_BYTES_PER_ROW = 1500
#: `import`: bytes per byte of CSV text (measured 4.4 for a 61 MB, 10^6-row, 7-column
#: CSV: 405 MB peak against 137 MB for the imports alone)
IMPORT_BYTES_PER_CSV_BYTE = 6

_UNITS = {"": 1, "K": 2**10, "M": 2**20, "G": 2**30, "T": 2**40}


def _parse_bytes(text: str) -> int | None:
    m = re.fullmatch(r"\s*([0-9.]+(?:[eE][0-9]+)?)\s*([KMGT]?)i?B?\s*", text, re.IGNORECASE)
    if m is None:
        return None
    return int(float(m[1]) * _UNITS[m[2].upper()])


def available_memory() -> tuple[int | None, str]:
    """Bytes of memory available to a new allocation, and where the figure comes from.

    Returns ``(None, "unknown")`` when neither /proc/meminfo nor sysconf tells.
    """
    avail, source = None, "unknown"
    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    avail, source = int(line.split()[1]) * 1024, "MemAvailable in /proc/meminfo"
                    break
    except (OSError, ValueError, IndexError):
        pass
    if avail is None:
        try:
            avail = os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
            source = "free physical memory (sysconf)"
        except (ValueError, OSError, AttributeError):
            pass
    limit = os.environ.get(LIMIT_ENV)
    if limit:
        cap = _parse_bytes(limit)
        if cap is not None and (avail is None or cap < avail):
            avail, source = cap, f"{LIMIT_ENV}={limit}"
    return avail, source


def format_bytes(n: float) -> str:
    """``2.3 GB``: decimal units, three significant figures."""
    for unit, size in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if abs(n) >= size:
            return f"{n / size:.3g} {unit}"
    return f"{n:.0f} B"


def require_memory(need: float, what: str, hint: str = "") -> None:
    """Refuse a run whose estimated peak ``need`` (bytes) exceeds what may be used.

    Parameters
    ----------
    need : the estimate (bytes).
    what : names the size and where it comes from, e.g. ``"configs/x.yaml: 2e+07 samples
        (keys 'duration' / 'sample_interval')"``; the message goes on after a colon.
    hint : what to change, appended after a semicolon.

    Raises
    ------
    ResourceError
        One line with ``what``, the estimate and the memory available.
    """
    avail, source = available_memory()
    if avail is None or need <= USABLE_FRACTION * avail:
        return
    tail = f"; {hint}" if hint else ""
    raise ResourceError(f"{what}: the run needs about {format_bytes(need)} of memory, more "
                        f"than the {format_bytes(USABLE_FRACTION * avail)} it may use "
                        f"({USABLE_FRACTION:.0%} of {format_bytes(avail)} available, {source})"
                        f"{tail}")


def motion_bytes(samples: int, quadrature_nodes: int = 0) -> float:
    """Peak memory of `simulate motion` for ``samples`` samples (``quadrature_nodes``:
    Gauss–Legendre nodes per interval when increments are integrated numerically)."""
    return samples * (MOTION_BYTES_PER_SAMPLE + MOTION_BYTES_PER_NODE * quadrature_nodes)


def session_bytes(samples: int) -> float:
    """Peak memory of `simulate calibration` for a session of ``samples`` samples."""
    return samples * SESSION_BYTES_PER_SAMPLE


def sweep_bytes(samples_per_case: float) -> float:
    """Peak memory of `sweep-coning` whose largest case simulates ``samples_per_case``."""
    return samples_per_case * SWEEP_BYTES_PER_SAMPLE


def study_bytes(rows: int) -> float:
    """Peak memory of `calibrate --study` writing ``rows`` per-run rows."""
    return rows * STUDY_BYTES_PER_ROW


def import_bytes(csv_bytes: int) -> float:
    """Peak memory of `import` for a CSV of ``csv_bytes`` bytes of text."""
    return csv_bytes * IMPORT_BYTES_PER_CSV_BYTE

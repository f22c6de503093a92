"""Memory checked before allocation: a run too large is refused up front.

Memory before allocation: what a run will hold at its peak, checked against what the
machine has available, so that a run too large is refused with both figures instead of
failing half-way with ``MemoryError``.

The per-unit figures are peak resident memory measured on runs of 10⁵–10⁶ samples (numpy,
pandas and pyarrow copies included; the interpreter and libraries, ~0.2 GB, excluded), with
a margin. What is available is the least of:

- ``MemAvailable`` of ``/proc/meminfo`` (Linux), else free physical pages (``os.sysconf``);
- the cgroup's memory limit less its anonymous memory (v2 ``memory.max`` less
  ``memory.stat`` ``anon`` of the process's cgroup, v1 ``memory.limit_in_bytes`` less
  ``total_rss``; the usage file when there is no ``memory.stat``; the page cache is given
  back before the limit bites): a container or a systemd slice is killed at its limit,
  whatever the machine has free;
- the address-space limit (``RLIMIT_AS``, ``ulimit -v``) less the process's mapped size
  (``VmSize``): past it every allocation fails with ``MemoryError``;
- the environment variable ``SINSCLI_MEMORY_LIMIT`` (bytes, or with a suffix K, M, G, T),
  e.g. to leave room for other jobs (a value that does not parse is refused by name).

A run may plan to use :data:`USABLE_FRACTION` of it.
"""

from __future__ import annotations

import os
import re

from sinscli.errors import ResourceError, UsageError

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
#: `calibrate`: bytes per sample of the session read whole (measured 400-460 B for
#: six_position sessions of 0.36-1.08 M samples, 320 B for spatial ones of 0.58 M: the
#: peak less that of a 36 k-sample run), with a margin
CALIBRATE_BYTES_PER_SAMPLE = 600
#: `align`: bytes per sample of the record read whole (measured 286 B on a six_position
#: session of 1.08 M samples, whole-record detection: its peak less a 108 k-sample run's),
#: with a margin
ALIGN_BYTES_PER_SAMPLE = 450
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


def _read_int(path: str) -> int | None:
    """An integer file of the kernel ("max" and unreadable files: None)."""
    try:
        with open(path, encoding="ascii") as f:
            text = f.read().strip()
        return int(text)
    except (OSError, ValueError):
        return None


def _cgroup_room(proc_cgroup: str = "/proc/self/cgroup", root: str = "/sys/fs/cgroup"
                 ) -> tuple[int | None, str]:
    """(bytes the process's memory cgroup may still grow by, its files) or (None, "")."""
    v2 = v1 = None
    try:
        with open(proc_cgroup, encoding="ascii") as f:
            for line in f:
                hier, controllers, path = line.rstrip("\n").split(":", 2)
                if hier == "0" and controllers == "":
                    v2 = path
                elif "memory" in controllers.split(","):
                    v1 = path
    except (OSError, ValueError):
        pass
    tries = []
    if v2 is not None:
        tries += [(f"{root}{v2.rstrip('/')}", "memory.max", "memory.current")]
    tries += [(root, "memory.max", "memory.current")]
    if v1 is not None:
        tries += [(f"{root}/memory{v1.rstrip('/')}", "memory.limit_in_bytes",
                   "memory.usage_in_bytes")]
    tries += [(f"{root}/memory", "memory.limit_in_bytes", "memory.usage_in_bytes")]
    for folder, limit_file, usage_file in tries:
        limit = _read_int(f"{folder}/{limit_file}")
        if limit is None or limit >= 2**60:     # "max", or v1's "no limit" (2^63 − page)
            continue
        # the page cache counts in the usage but is given back before the limit bites:
        # only anonymous memory (v2 'anon', v1 'total_rss') is taken
        used = _stat(f"{folder}/memory.stat", ("anon", "total_rss", "rss"))
        if used is None:
            used = _read_int(f"{folder}/{usage_file}") or 0
        return max(limit - used, 0), (f"cgroup limit {format_bytes(limit)} less "
                                      f"{format_bytes(used)} in use, {folder}/{limit_file}")
    return None, ""


def _stat(path: str, keys) -> int | None:
    """The first of ``keys`` found in a cgroup ``memory.stat`` file (bytes), or None."""
    try:
        with open(path, encoding="ascii") as f:
            found = dict(line.split()[:2] for line in f if len(line.split()) >= 2)
    except (OSError, ValueError):
        return None
    for k in keys:
        if k in found and found[k].isdigit():
            return int(found[k])
    return None


def _address_space_room() -> tuple[int | None, str]:
    """(bytes of address space left under RLIMIT_AS, how) or (None, "") without a limit."""
    try:
        import resource

        soft, _ = resource.getrlimit(resource.RLIMIT_AS)
    except (ImportError, OSError, ValueError, AttributeError):
        return None, ""
    if soft == resource.RLIM_INFINITY or soft <= 0:
        return None, ""
    mapped = 0
    try:
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith("VmSize:"):
                    mapped = int(line.split()[1]) * 1024
                    break
    except (OSError, ValueError, IndexError):
        pass
    return max(soft - mapped, 0), (f"address-space limit (ulimit -v) {format_bytes(soft)} "
                                   f"less {format_bytes(mapped)} mapped")


def memory_limit_setting() -> int | None:
    """Bytes of :data:`LIMIT_ENV`, None when unset; UsageError naming it when it does not
    parse."""
    limit = os.environ.get(LIMIT_ENV)
    if limit is None or not limit.strip():
        return None
    cap = _parse_bytes(limit)
    if cap is None or cap <= 0:
        raise UsageError(f"environment variable {LIMIT_ENV}={limit!r}: expected a positive "
                         "number of bytes, optionally with K, M, G or T (e.g. 4G)")
    return cap


def available_memory() -> tuple[int | None, str]:
    """Bytes of memory available to a new allocation, and where the figure comes from
    (the least of the module docstring's figures).

    Returns ``(None, "unknown")`` when none of them tells.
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
    cap = memory_limit_setting()
    caps = [_cgroup_room(), _address_space_room(),
            (cap, f"{LIMIT_ENV}={os.environ.get(LIMIT_ENV)}") if cap is not None else (None, "")]
    for room, how in caps:
        if room is not None and (avail is None or room < avail):
            avail, source = room, how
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


def calibrate_bytes(samples: int) -> float:
    """Peak memory of `calibrate` on a session of ``samples`` samples."""
    return samples * CALIBRATE_BYTES_PER_SAMPLE


def align_bytes(samples: int) -> float:
    """Peak memory of `align` on a record of ``samples`` samples."""
    return samples * ALIGN_BYTES_PER_SAMPLE


def parquet_rows(path) -> int | None:
    """The row count in a Parquet file's footer, or None when it cannot be read (its
    reader then says why)."""
    try:
        import pyarrow.parquet as pq

        return int(pq.ParquetFile(path).metadata.num_rows)
    except Exception:                   # noqa: BLE001 - any failure: the reader names it
        return None


def sweep_bytes(samples_per_case: float) -> float:
    """Peak memory of `sweep-coning` whose largest case simulates ``samples_per_case``."""
    return samples_per_case * SWEEP_BYTES_PER_SAMPLE


def study_bytes(rows: int) -> float:
    """Peak memory of `calibrate --study` writing ``rows`` per-run rows."""
    return rows * STUDY_BYTES_PER_ROW


def import_bytes(csv_bytes: int) -> float:
    """Peak memory of `import` for a CSV of ``csv_bytes`` bytes of text."""
    return csv_bytes * IMPORT_BYTES_PER_CSV_BYTE

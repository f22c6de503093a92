"""Flushing a file to disk while it is written, so that the fsync before its atomic rename
(:func:`sinscli.io.atomic_path`) is short."""

from __future__ import annotations

import contextlib
import os
from pathlib import Path


class EarlyFlush:
    """Flush a file being written to disk as it grows, from the thread that writes it:
    call ``wrote(nbytes)`` after each write; every ``every`` bytes the data written so far
    is synced (fdatasync), so the fsync before the atomic rename waits for the last few MB
    only — not the whole file, on the critical path (0.3–0.6 s for a few hundred MB,
    measured; ``posix_fadvise(DONTNEED)`` did not start ext4's writeback). A failure to
    flush here is left for the final fsync to report."""

    def __init__(self, path: Path | str, every: int = 32 << 20):
        self.every = int(every)
        self._pending = 0
        try:
            self._fd: int | None = os.open(path, os.O_RDONLY)
        except OSError:
            self._fd = None

    def wrote(self, nbytes: int) -> None:
        self._pending += int(nbytes)
        if self._fd is not None and self._pending >= self.every:
            with contextlib.suppress(OSError):
                (getattr(os, "fdatasync", None) or os.fsync)(self._fd)
            self._pending = 0

    def close(self) -> None:
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None

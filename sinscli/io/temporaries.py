"""sinscli's temporary files: ``.NAME.sinscli-tmp-PID-TOKEN`` beside ``NAME``, and the
cleaning of those a killed run left behind (see :mod:`sinscli.io.atomic`)."""

from __future__ import annotations

import contextlib
import os
import re
import secrets
from pathlib import Path

from sinscli.errors import OutputError

#: marks the temporary files of sinscli in a folder
TMP_TAG = ".sinscli-tmp-"
_TMP_RE = re.compile(r"^\..+\.sinscli-tmp-(?P<pid>\d+)-[0-9a-f]+$")


def folder_of(path: Path) -> Path:
    return path.parent if str(path.parent) else Path(".")


def temporary_name(path: Path | str) -> Path:
    """A fresh temporary name beside ``path``: ``.NAME.sinscli-tmp-PID-TOKEN``."""
    path = Path(path)
    return path.with_name(f".{path.name}{TMP_TAG}{os.getpid()}-{secrets.token_hex(4)}")


def is_temporary(name: str) -> bool:
    """Whether a file name is one of sinscli's temporary names."""
    return _TMP_RE.match(name) is not None


def create_temporary(path: Path) -> Path:
    """Create an empty temporary file beside ``path`` (ordinary umask permissions)."""
    tmp = temporary_name(path)
    try:
        os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
    except OSError as exc:
        raise OutputError(f"{path}: cannot write in {folder_of(path)}: "
                          f"{exc.strerror or exc}") from None
    return tmp


def unlink(path: Path) -> None:
    with contextlib.suppress(FileNotFoundError):
        os.unlink(path)


def _boot_time() -> float | None:
    try:
        with open("/proc/stat", encoding="ascii") as f:
            for line in f:
                if line.startswith("btime "):
                    return float(line.split()[1])
    except OSError:
        pass
    return None


def _process_start(pid: int) -> float | None:
    """When process ``pid`` started (seconds since the epoch), where /proc tells."""
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii", errors="replace") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        ticks = float(fields[19])                       # field 22 of proc(5): starttime
        boot = _boot_time()
        return None if boot is None else boot + ticks / os.sysconf("SC_CLK_TCK")
    except (OSError, IndexError, ValueError):
        return None


def _stale(path: Path, pid: int) -> bool:
    if pid == os.getpid():
        return False                     # ours: removed by the write that made it
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True                      # the run that made it is gone
    except PermissionError:
        pass                             # alive (another user's process)
    except OSError:
        return False
    started = _process_start(pid)
    try:
        written = path.lstat().st_mtime
    except OSError:
        return False
    # the PID was reused: its process started after the file was last written
    return started is not None and started > written + 1.0


def clean_stale_temporaries(folder: Path | str) -> list[Path]:
    """Remove the temporary files that killed runs left in ``folder``.

    Returns
    -------
    list of Path
        The files removed (only names of the ``.NAME.sinscli-tmp-PID-TOKEN`` form whose
        process is gone or whose PID was reused; never another live run's).
    """
    removed = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    for entry in entries:
        m = _TMP_RE.match(entry.name)
        if m is None or not entry.is_file(follow_symlinks=False):
            continue
        path = Path(entry.path)
        if _stale(path, int(m["pid"])):
            try:
                os.unlink(path)
                removed.append(path)
            except OSError:
                pass
    return removed

"""sinscli's temporary files: ``.NAME.sinscli-tmp-PID-TOKEN`` beside ``NAME``, and the
cleaning of those a killed run left behind (see :mod:`sinscli.io.atomic`); and the lock
``.NAME.sinscli-lock`` a run holds while it writes ``NAME`` (:func:`lock_output`)."""

from __future__ import annotations

import contextlib
import os
import re
import secrets
from pathlib import Path

from sinscli.errors import OutputError

#: marks the temporary files of sinscli in a folder
TMP_TAG = ".sinscli-tmp-"
_TMP_RE = re.compile(r"^\..+\.sinscli-tmp-(?P<pid>\d+)-[0-9a-f]+(\.npz)?$")
_LOCK_RE = re.compile(r"^\..+\.sinscli-lock$")


def folder_of(path: Path) -> Path:
    return path.parent if str(path.parent) else Path(".")


def temporary_name(path: Path | str) -> Path:
    """A fresh temporary name beside ``path``: ``.NAME.sinscli-tmp-PID-TOKEN``."""
    path = Path(path)
    return path.with_name(f".{path.name}{TMP_TAG}{os.getpid()}-{secrets.token_hex(4)}")


def is_temporary(name: str) -> bool:
    """Whether a file name is one of sinscli's temporary names (or an output's lock)."""
    return _TMP_RE.match(name) is not None or _LOCK_RE.match(name) is not None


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
        # ctime, not mtime: a hard-link backup keeps its original's old mtime, but link()
        # sets its ctime to when this run made it
        written = path.lstat().st_ctime
    except OSError:
        return False
    # the PID was reused: its process started after the file was last changed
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
        if not entry.is_file(follow_symlinks=False):
            continue
        if m is None and _LOCK_RE.match(entry.name) is not None:
            if _remove_if_unheld(Path(entry.path)):      # a lock a killed run left
                removed.append(Path(entry.path))
            continue
        if m is None:
            continue
        pid = int(m["pid"])
        path = Path(entry.path)
        if _stale(path, pid):
            try:
                os.unlink(path)
                removed.append(path)
            except OSError:
                pass
    return removed


#: marks the lock file of an output being written
LOCK_TAG = ".sinscli-lock"


def lock_name(path: Path | str) -> Path:
    path = Path(path)
    return path.with_name(f".{path.name}{LOCK_TAG}")


class OutputLock:
    """The lock of an output being written (:func:`lock_output`): an open file held with
    ``flock``; :meth:`release` removes it."""

    def __init__(self, path: Path, fd: int):
        self.path, self._fd = path, fd

    def release(self) -> None:
        if self._fd is None:
            return
        try:
            unlink(self.path)            # while still held: nobody else can own this inode
        finally:
            os.close(self._fd)
            self._fd = None


def _lock_pid(lock: Path) -> int | None:
    """The PID a lock file names; None while it is being written (or unreadable)."""
    try:
        text = lock.read_text(encoding="ascii").strip()
        return int(text) if text else None
    except (OSError, ValueError):
        return None


def _try_flock(lock: Path) -> int | None:
    """An fd holding ``flock(LOCK_EX)`` on the file now at ``lock`` (created if missing),
    or None when a live process holds it. The kernel drops a dead process's flock, so a
    lock file a killed run left is simply taken; a file unlinked and made again between
    our open and our flock (its holder finished) is detected by its inode and retried."""
    import fcntl

    for _ in range(8):
        fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            return None
        except BaseException:
            os.close(fd)
            raise
        try:
            same = os.fstat(fd).st_ino == os.stat(lock).st_ino
        except FileNotFoundError:
            same = False
        if same:
            return fd
        os.close(fd)                     # we locked a file its holder had just removed
    return None


def lock_output(path: Path) -> OutputLock:
    """Take the lock of output ``path``: ``.NAME.sinscli-lock`` held with ``flock`` and
    naming this process's PID, until :meth:`OutputLock.release`. A lock left by a killed
    run holds no flock and is taken over.

    Raises
    ------
    OutputError
        Another live run holds it (naming its PID), or the lock cannot be created.
    """
    lock = lock_name(path)
    try:
        fd = _try_flock(lock)
    except OSError as exc:
        raise OutputError(f"{path}: cannot write in {folder_of(path)}: "
                          f"{exc.strerror or exc}") from None
    if fd is None:
        pid = _lock_pid(lock)
        who = f"PID {pid}" if pid else "just started"
        raise OutputError(f"{path}: another sinscli run ({who}) is writing it now; wait for "
                          "it to finish, or choose another output")
    os.ftruncate(fd, 0)
    os.write(fd, str(os.getpid()).encode("ascii"))
    return OutputLock(lock, fd)


def _remove_if_unheld(lock: Path) -> bool:
    """Remove a lock file no live process holds (a killed run's); True if removed."""
    try:
        fd = _try_flock(lock)
    except OSError:
        return False
    if fd is None:
        return False
    OutputLock(lock, fd).release()
    return True

"""Atomic writes: every file goes to a temporary name in its destination folder and is
renamed into place only when complete — one file (:func:`atomic_path`) or a whole set of
files (:func:`atomic_set`), so an interrupted run never leaves a half-written artefact or
half a set of them for Make to trust.

Two runs writing one output at once cannot both succeed: a run holds the output's lock
(``.NAME.sinscli-lock`` under ``flock``, :func:`sinscli.io.temporaries.lock_output`) from
its first byte to its rename, and the second is refused naming the first's PID; and
without ``--force`` the rename is a no-clobber hard link, so an output that appeared while
the run worked (another run started before the lock) is kept and this run's result
dropped, saying so. A run killed with SIGKILL leaves its lock file, but the kernel drops
its flock: the next writer takes it, and the next write into that folder removes it.

Temporary files are named ``.NAME.sinscli-tmp-PID-TOKEN`` (hidden, beside ``NAME``). A run
that is killed before its renames leaves them behind; the next write into that folder
removes those whose process is gone, or whose PID now belongs to a process started after
the file was last written (a reused PID) — never the temporaries of a live run.

Inside an :func:`atomic_set`, every :func:`atomic_path` (hence every ``write_table`` and
``write_yaml_artefact``) becomes a member of the set: it writes its temporary file at once,
and the renames wait until the set ends. If any member fails (disk full, an exception, a
signal), no member is renamed and every temporary file is removed: the previous outputs
stay as they were.
"""

from __future__ import annotations

import contextlib
import contextvars
import os
from pathlib import Path

from sinscli.errors import ArtefactError, OutputError
from sinscli.io.temporaries import (TMP_TAG, clean_stale_temporaries, create_temporary,
                                    folder_of, is_temporary, lock_output, temporary_name,
                                    unlink)

__all__ = ["TMP_TAG", "AtomicSet", "atomic_path", "atomic_set", "check_output",
           "clean_stale_temporaries", "is_temporary", "require_file", "temporary_name"]
#: the atomic set that the current command writes into (None: plain atomic writes)
_ACTIVE: contextvars.ContextVar["AtomicSet | None"] = contextvars.ContextVar(
    "sinscli_atomic_set", default=None)


def require_file(path: Path | str, expected: str, error=ArtefactError) -> Path:
    """An input that must be an existing file; ``expected`` names it ("a Parquet file")."""
    path = Path(path)
    if not path.exists():
        raise error(f"{path}: no such file")
    if path.is_dir():
        raise error(f"{path}: is a folder, expected {expected}")
    return path


def check_output(path: Path | str, force: bool) -> Path:
    """Refuse an output that exists (unless ``force``), is a folder, or whose folder does
    not exist or may not be written."""
    path = Path(path)
    parent = folder_of(path)
    if not parent.is_dir():
        if parent.exists():
            raise OutputError(f"{path}: output folder {parent} is a file, not a folder")
        raise OutputError(f"{path}: output folder {parent} does not exist")
    if path.is_dir():
        raise OutputError(f"{path}: is a folder, expected a file name")
    if path.exists() and not force:
        raise OutputError(f"{path}: output exists (use <<force>> to overwrite)")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise OutputError(f"{path}: output folder {parent} is not writable")
    return path


def _fsync(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _fsyncfolder_of(folder: Path) -> None:
    with contextlib.suppress(OSError):
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def _write_failed(path: Path, exc: OSError) -> OutputError:
    return OutputError(f"{path}: cannot write: {exc.strerror or exc}")


# ---------------------------------------------------------------- one file
@contextlib.contextmanager
def atomic_path(path: Path | str, force: bool = False):
    """Yield a temporary path beside ``path``; on success rename it onto ``path``.

    On any exception the temporary file is removed and ``path`` is left as it was. Inside
    an :func:`atomic_set` the rename waits for the end of the set.

    Raises
    ------
    OutputError
        As :func:`check_output`; or naming ``path`` when the file cannot be written
        (folder not writable, disk full).
    """
    path = check_output(path, force)
    active = _ACTIVE.get()
    if active is not None:
        with active.member(path, force) as tmp:
            yield tmp
        return
    clean_stale_temporaries(folder_of(path))
    lock = lock_output(path)
    try:
        tmp = create_temporary(path)
        try:
            yield tmp
            _fsync(tmp)
            _rename(tmp, path, force)
        except OSError as exc:
            unlink(tmp)
            raise _write_failed(path, exc) from None
        except BaseException:
            unlink(tmp)
            raise
    finally:
        lock.release()


def _rename(tmp: Path, path: Path, force: bool) -> None:
    """``tmp`` onto ``path``: replacing it with ``force``, else only if it still does not
    exist (a hard link, which fails on an existing name, then the temporary removed)."""
    if force:
        os.replace(tmp, path)
        return
    try:
        os.link(tmp, path)
    except FileExistsError:
        raise OutputError(f"{path}: written meanwhile by another run (it did not exist when "
                          "this one started); this run's result is dropped: use <<force>> "
                          "to overwrite") from None
    except OSError:                      # no hard links here (FAT, some network shares)
        os.replace(tmp, path)
        return
    unlink(tmp)


# ---------------------------------------------------------------- several files
class AtomicSet:
    """Files written all or none (see :func:`atomic_set`).

    Members are renamed into place in the order they were first written, so a command
    writes its main output last: should the run be killed during the renames (a window of
    microseconds), the main output is still the previous one.
    """

    def __init__(self, force: bool = False):
        self.force = force
        self._members: dict[Path, Path] = {}        # destination -> temporary file
        self._removals: list[Path] = []
        self._failure: OutputError | None = None
        self._cleaned: set[Path] = set()
        self._protected: dict[Path, tuple[Path, int]] = {}   # path -> (hard link, inode)
        self._locks: dict = {}                        # destination -> its OutputLock
        self._forced: dict[Path, bool] = {}           # destination -> may replace
        self.committed: list[Path] = []

    def _clean(self, folder: Path) -> None:
        key = Path(os.path.abspath(folder))
        if key not in self._cleaned:
            self._cleaned.add(key)
            clean_stale_temporaries(folder)

    @contextlib.contextmanager
    def member(self, path: Path | str, force: bool | None = None):
        """Yield the temporary file of the member ``path`` (written again: replaced);
        ``force`` as for :func:`check_output`, default the set's."""
        path, tmp = self._allocate(path, force)
        try:
            yield tmp
        except OSError as exc:
            self._drop(path, tmp)
            err = _write_failed(path, exc)
            self._failure = self._failure or err
            raise err from None
        except BaseException as exc:
            self._drop(path, tmp)
            if isinstance(exc, OutputError):
                self._failure = self._failure or exc
            raise

    def _drop(self, path: Path, tmp: Path) -> None:
        unlink(tmp)
        if self._members.get(path) == tmp:
            del self._members[path]

    def path(self, path: Path | str, force: bool | None = None) -> Path:
        """The temporary file to write the member ``path`` into, for a writer that does
        not go through :func:`atomic_path` (the rename waits for the end of the set);
        ``force`` as for :func:`check_output`, default the set's."""
        return self._allocate(path, force)[1]

    def _allocate(self, path: Path | str, force: bool | None) -> tuple[Path, Path]:
        """(checked destination, its new temporary file); a previous temporary of the same
        member is removed."""
        forced = self.force if force is None else force
        path = check_output(path, forced)
        self._clean(folder_of(path))
        if path not in self._locks:
            self._locks[path] = lock_output(path)
        self._forced[path] = forced
        tmp = create_temporary(path)
        old = self._members.pop(path, None)
        if old is not None:
            unlink(old)
        self._members[path] = tmp
        return path, tmp

    def remove(self, path: Path | str) -> None:
        """Delete ``path`` when the set is renamed into place (a stale output of a previous
        run), not before: a failed run leaves it as it was."""
        path = Path(path)
        old = self._members.pop(path, None)
        if old is not None:
            unlink(old)
        self._removals.append(path)

    def protect(self, folder: Path | str) -> None:
        """Keep the files now in ``folder`` as they are unless the set is renamed into
        place: each is hard-linked to a temporary name, and put back on abort if it was
        deleted or replaced meanwhile (a writer that deletes a stale output directly
        instead of through :meth:`remove`)."""
        folder = Path(folder)
        self._clean(folder)
        try:
            entries = list(os.scandir(folder))
        except OSError:
            return
        for entry in entries:
            if not entry.is_file(follow_symlinks=False) or is_temporary(entry.name):
                continue
            path = Path(entry.path)
            backup = temporary_name(path)
            try:
                os.link(path, backup)
            except OSError:
                continue
            self._protected[path] = (backup, entry.inode())

    def _restore(self) -> None:
        for path, (backup, inode) in self._protected.items():
            try:
                same = path.lstat().st_ino == inode
            except FileNotFoundError:
                same = False
            except OSError:
                same = True
            if same:
                unlink(backup)
            else:
                with contextlib.suppress(OSError):
                    os.replace(backup, path)
        self._protected.clear()

    def _release(self) -> None:
        for backup, _ in self._protected.values():
            unlink(backup)
        self._protected.clear()

    def fail(self, error: OutputError) -> None:
        """Record a failure that was caught on the way: the set will not be renamed."""
        self._failure = self._failure or error

    @property
    def members(self) -> list[Path]:
        return list(self._members)

    def _unlock(self) -> None:
        for lock in self._locks.values():
            lock.release()
        self._locks.clear()

    def abort(self) -> None:
        """Remove every temporary file; the destinations stay as they were."""
        for tmp in self._members.values():
            unlink(tmp)
        self._members.clear()
        self._removals.clear()
        self._restore()
        self._unlock()

    def commit(self) -> list[Path]:
        """Rename every member into place (or, after a failure, none: raises it)."""
        if self._failure is not None:
            self.abort()
            raise self._failure
        items = list(self._members.items())
        try:
            for _, tmp in items:
                _fsync(tmp)
        except OSError as exc:
            self.abort()
            raise _write_failed(items[0][0], exc) from None
        backups: dict[Path, Path] = {}
        done: list[Path] = []
        try:
            for dest, _ in items:                 # hard links keep the previous outputs
                if dest.exists():
                    backup = temporary_name(dest)
                    with contextlib.suppress(OSError):
                        os.link(dest, backup)
                        backups[dest] = backup
            for dest, tmp in items:
                _rename(tmp, dest, self._forced.get(dest, self.force))
                done.append(dest)
        except (OSError, OutputError) as exc:
            for dest in done:                     # roll back what was renamed
                if dest in backups:
                    with contextlib.suppress(OSError):
                        os.replace(backups.pop(dest), dest)
                else:
                    unlink(dest)
            for backup in backups.values():
                unlink(backup)
            failed = items[len(done)][0] if len(done) < len(items) else items[-1][0]
            self.abort()
            if isinstance(exc, OutputError):
                raise
            raise _write_failed(failed, exc) from None
        for backup in backups.values():
            unlink(backup)
        for path in self._removals:
            with contextlib.suppress(FileNotFoundError, IsADirectoryError):
                os.unlink(path)
        for folder in {folder_of(d) for d, _ in items}:
            _fsyncfolder_of(folder)
        self._members.clear()
        self._removals.clear()
        self._release()
        self._unlock()
        self.committed = [d for d, _ in items]
        return self.committed


@contextlib.contextmanager
def atomic_set(force: bool = False):
    """Write several files all or none.

    Every :func:`atomic_path` inside the block (``write_table``, ``write_yaml_artefact``,
    any writer using it) writes a temporary file beside its destination; when the block
    ends without error, all are renamed into place; on any error (or Ctrl-C), none is and
    the temporary files are removed. A set inside a set joins the outer one.

    Example::

        with atomic_set(force=force):
            write_yaml_artefact(fits_path, "coning_fits", body)
            write_table(output, df, "coning_sweep", units, meta)

    Yields
    ------
    AtomicSet
        ``.path(dest)`` gives a member's temporary file for other writers; ``.remove(dest)``
        deletes a stale file at the renames; ``.committed`` lists the files renamed.
    """
    outer = _ACTIVE.get()
    if outer is not None:
        yield outer
        return
    files = AtomicSet(force)
    token = _ACTIVE.set(files)
    try:
        yield files
    except BaseException:
        _ACTIVE.reset(token)
        files.abort()
        raise
    _ACTIVE.reset(token)
    files.commit()

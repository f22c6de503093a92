"""Atomic writes: a temporary file in the destination folder, renamed into place.

An interrupted run therefore never leaves a half-written artefact for Make to trust.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

from sinscli.errors import ArtefactError


def require_file(path: Path | str, expected: str, error=ArtefactError) -> Path:
    """An input that must be an existing file; ``expected`` names it ("a Parquet file")."""
    path = Path(path)
    if not path.exists():
        raise error(f"{path}: no such file")
    if path.is_dir():
        raise error(f"{path}: is a folder, expected {expected}")
    return path


def check_output(path: Path | str, force: bool) -> Path:
    """Refuse an output that exists (unless ``force``) or whose folder does not exist."""
    path = Path(path)
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise ArtefactError(f"{path}: output folder {parent} does not exist")
    if path.is_dir():
        raise ArtefactError(f"{path}: is a folder, expected a file name")
    if path.exists() and not force:
        raise ArtefactError(f"{path}: output exists (use --force to overwrite)")
    return path


@contextlib.contextmanager
def atomic_path(path: Path | str, force: bool = False):
    """Yield a temporary path beside ``path``; on success rename it onto ``path``.

    On any exception the temporary file is removed and ``path`` is left as it was.
    """
    path = check_output(path, force)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent or ".")
    except OSError as exc:
        raise ArtefactError(f"{path}: cannot write in {path.parent}: {exc.strerror}") from None
    os.close(fd)
    # mkstemp makes the file private (0600); an artefact gets the usual umask permissions
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    except OSError as exc:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise ArtefactError(f"{path}: cannot write: {exc.strerror or exc}") from None
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise

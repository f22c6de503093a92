"""Where numba caches the compiled kernels, so that a read-only install never breaks them.

Where numba caches the compiled kernels, decided so that a read-only install or home
folder never breaks them.

numba's ``cache=True`` writes beside the source (``__pycache__``), else in the user's cache
folder (``~/.cache/numba``), else — when neither may be written — fails at import time
("cannot cache function ...: no locator available"). :func:`cache_setting` checks those
places first; when none is writable it points ``NUMBA_CACHE_DIR`` (and numba's loaded
config) at a private folder ``sinscli-numba-cache-UID`` in the temporary folder; when even
that cannot be had, the kernels are compiled without a cache (slower start, same results).
"""

from __future__ import annotations

import os
import stat
import sys
import tempfile
from pathlib import Path

#: name of the fallback cache folder in the temporary folder (``-UID`` appended)
FALLBACK_NAME = "sinscli-numba-cache"


def _writable(folder: Path) -> bool:
    """Whether ``folder`` exists or can be made, and a file can be created in it."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
        return True
    except OSError:
        return False


def _user_cache() -> Path:
    """numba's user-wide cache folder on Linux/macOS (XDG_CACHE_HOME or ~/.cache)."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "numba"


def _private_folder(folder: Path) -> bool:
    """Create ``folder`` for this user only (0700), or accept it if it is already ours,
    not a link and not writable by others — a cache in a shared temporary folder that
    someone else could write would let them run code in our process."""
    try:
        folder.mkdir(mode=0o700, exist_ok=True)
        st = os.lstat(folder)
    except OSError:
        return False
    getuid = getattr(os, "getuid", None)
    if not stat.S_ISDIR(st.st_mode) or (getuid is not None and st.st_uid != getuid()):
        return False
    if st.st_mode & (stat.S_IWGRP | stat.S_IWOTH):
        return False
    return _writable(folder)


def _use(folder: Path) -> None:
    os.environ["NUMBA_CACHE_DIR"] = str(folder)
    config = sys.modules.get("numba.core.config")
    if config is not None:           # numba already loaded: its config read the env then
        config.CACHE_DIR = str(folder)


def cache_setting(source_file: str | os.PathLike) -> bool:
    """The ``cache=`` argument for the kernels of ``source_file``.

    Returns
    -------
    bool
        True when numba can write its cache: NUMBA_CACHE_DIR (if set), the source's
        ``__pycache__`` or the user cache folder is writable, or a private fallback folder
        was set as NUMBA_CACHE_DIR; False when no folder can be written.
    """
    given = os.environ.get("NUMBA_CACHE_DIR")
    if given and _writable(Path(given)):
        return True
    if _writable(Path(source_file).resolve().parent / "__pycache__") or _writable(_user_cache()):
        return True
    try:
        tmp = Path(tempfile.gettempdir())
    except (OSError, FileNotFoundError):
        return False
    uid = os.getuid() if hasattr(os, "getuid") else "user"
    fallback = tmp / f"{FALLBACK_NAME}-{uid}"
    if _private_folder(fallback):
        _use(fallback)
        return True
    return False            # numba then compiles without looking for a cache folder


class _NoBlasProbe:
    """Refuse ``scipy.linalg`` to numba's start-up probe for a BLAS (``_check_blas`` in
    ``numba/np/arraymath.py``), which imports the whole of ``scipy.linalg`` — 0.22 s of
    every process's first kernel call, measured (bench_stream) — to decide whether
    ``np.correlate``-like code may call BLAS. sinscli's kernels use no BLAS; numba then
    takes its own loop there, and ``np.dot``/``np.linalg`` in a kernel still import scipy
    when they are compiled (their ``ensure_blas`` is not the probe)."""

    def find_spec(self, name, path=None, target=None):
        if not name.startswith("scipy.linalg"):
            return None
        frame = sys._getframe(1)
        while frame is not None:
            code = frame.f_code
            if code.co_name == "_check_blas" and code.co_filename.endswith(
                    os.path.join("numba", "np", "arraymath.py")):
                raise ImportError(f"{name}: not for numba's start-up BLAS probe (sinscli)")
            frame = frame.f_back
        return None


if not any(isinstance(f, _NoBlasProbe) for f in sys.meta_path):
    sys.meta_path.insert(0, _NoBlasProbe())

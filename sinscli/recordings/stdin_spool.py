"""A recording piped in on standard input (``sinscli import - --map M -o OUT``).

The importer reads a file more than once (the dialect is sniffed from its head, the
memory it needs estimated from its size, then the columns parsed), so the stream is first
copied to a hidden temporary file beside the output (``.stdin.sinscli-tmp-PID-TOKEN``,
removed afterwards, and by the next write into that folder if the run is killed). Its name
ends in ``.npz`` when the bytes are a zip archive, so an archive piped in is read as one;
gzip/bz2/xz are recognised by their magic bytes as for any file. Messages about it say
"standard input", not the temporary's name.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from sinscli.errors import SinsError

#: what messages and the metadata call a recording read from standard input
STDIN_NAME = "standard input"
_ZIP_MAGIC = b"PK\x03\x04"


def spool(stream, folder: Path) -> Path:
    """Copy the binary ``stream`` into a new temporary file in ``folder``; returns it.

    Raises
    ------
    SinsError
        Nothing came (an empty stream).
    """
    from sinscli.io.temporaries import create_temporary, unlink

    tmp = create_temporary(Path(folder) / "stdin")
    try:
        with open(tmp, "wb") as out:
            shutil.copyfileobj(stream, out, 1 << 20)
        with open(tmp, "rb") as f:
            head = f.read(4)
        if not head:
            raise SinsError(f"{STDIN_NAME}: no data came (an empty stream); pipe a "
                            "recording into it, e.g. `cat rec.csv | sinscli import - --map "
                            "M.yaml -o rec.parquet`")
        if head == _ZIP_MAGIC:
            named = tmp.with_name(tmp.name + ".npz")
            tmp.rename(named)
            tmp = named
    except BaseException:
        unlink(tmp)
        raise
    return tmp


def renamed(exc: SinsError, tmp: Path) -> SinsError:
    """``exc`` with the temporary's name replaced by :data:`STDIN_NAME`."""
    exc.message = exc.message.replace(str(tmp), STDIN_NAME)
    if exc.file is not None:
        exc.file = exc.file.replace(str(tmp), STDIN_NAME)
    return exc

"""Where the tasks run: the ``--scheduler`` value, parsed and checked (no Dask import).

- absent (None): in this process, one task after the other;
- ``processes``: a Dask ``LocalCluster`` on this machine, one single-threaded worker
  process per core (at most one per task);
- ``tcp://HOST:PORT``: an existing Dask scheduler (started with ``dask scheduler``, its
  workers with ``dask worker tcp://HOST:PORT``).
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass

from sinscli.errors import SinsError

PROCESSES = "processes"
#: seconds to wait for a ``tcp://`` scheduler to answer (env SINSCLI_SCHEDULER_TIMEOUT)
CONNECT_TIMEOUT_S = 10.0
_TCP = re.compile(r"tcp://(?P<host>\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.\-]+):(?P<port>[0-9]{1,5})")


class DistributedError(SinsError):
    """A scheduler asked for cannot be used (Dask absent, nothing answers, workers keep
    dying); ``option`` is ``scheduler``."""


@dataclass(frozen=True)
class Scheduler:
    """A parsed ``--scheduler``: ``kind`` is ``"processes"`` or ``"tcp"``."""

    kind: str
    address: str | None = None
    workers: int | None = None

    @property
    def text(self) -> str:
        return self.address if self.kind == "tcp" else PROCESSES


def parse_scheduler(text: str | None) -> Scheduler | None:
    """``--scheduler`` as given -> :class:`Scheduler` (None: in-process).

    Raises
    ------
    ValueError
        One line saying what is accepted, for a value that is neither ``processes`` nor
        ``tcp://HOST:PORT`` with a port in 1..65535.
    """
    if text is None:
        return None
    text = text.strip()
    if text == PROCESSES:
        return Scheduler(PROCESSES, workers=local_cores())
    m = _TCP.fullmatch(text)
    if m is None or not 0 < int(m["port"]) < 65536:
        raise ValueError(f"{text!r} is neither 'processes' (a local pool) nor "
                         "tcp://HOST:PORT (an existing Dask scheduler, port 1-65535)")
    return Scheduler("tcp", address=text)


def local_cores() -> int:
    """Cores this process may use (its CPU affinity), at least 1."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def connect_timeout() -> float:
    raw = os.environ.get("SINSCLI_SCHEDULER_TIMEOUT")
    if not raw:
        return CONNECT_TIMEOUT_S
    try:
        value = float(raw)
    except ValueError:
        value = -1.0
    if not value > 0:
        raise DistributedError(f"SINSCLI_SCHEDULER_TIMEOUT={raw!r}: give a number of seconds > 0")
    return value


def require_dask(scheduler: Scheduler) -> None:
    """Refuse, before any work, a scheduler when Dask (with ``distributed``) is missing."""
    try:
        import dask  # noqa: F401
        import distributed  # noqa: F401
    except ImportError as exc:
        raise DistributedError(
            f"Dask is not installed ({exc.name or 'dask'} missing); install it with pip "
            "install 'sinscli[dask]', or give no scheduler to run in this process",
            option="scheduler", value=scheduler.text) from None

"""Where the tasks run: the ``--scheduler`` value, parsed and checked (no Dask import).

- absent (None): in this process, one task after the other;
- ``processes``: a Dask ``LocalCluster`` on this machine, one single-threaded worker
  process per core (at most one per task);
- ``tcp://HOST:PORT``: an existing Dask scheduler (started with ``dask scheduler``, its
  workers with ``dask worker tcp://HOST:PORT``).
"""

from __future__ import annotations

import math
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


def env_seconds(name: str, default: float, zero_ok: bool = False) -> float:
    """Seconds from environment variable ``name`` (``default`` when unset or empty): a
    finite number > 0 (≥ 0 with ``zero_ok``), else DistributedError naming the variable."""
    raw = os.environ.get(name)
    if not raw:
        return default
    try:
        value = float(raw)
    except ValueError:
        value = -1.0
    if not ((value >= 0 if zero_ok else value > 0) and math.isfinite(value)):
        raise DistributedError(f"{name}={raw!r}: give a number of seconds "
                               f"{'>=' if zero_ok else '>'} 0 (finite)")
    return value


def connect_timeout() -> float:
    return env_seconds("SINSCLI_SCHEDULER_TIMEOUT", CONNECT_TIMEOUT_S)


#: what answers at a port, told from its first bytes
_BANNERS = ((b"HTTP/", "an HTTP server"), (b"SSH-", "an SSH server"), (b"220", "an FTP or mail server"))


def probe_tcp(address: str, timeout: float) -> None:
    """Check that a Dask scheduler answers at ``tcp://HOST:PORT`` before a Dask client
    waits on it: a Dask server writes its handshake as soon as it accepts a connection
    (``distributed.comm.core.Listener.on_connection``), so a port that accepts but says
    nothing within ``timeout`` s (a plain listener, an HTTP server waiting for a request) is
    not one. Takes at most ``timeout`` s to connect, ``timeout`` s to wait for the handshake
    and, when nothing came, ``min(2, timeout)`` s more to tell an HTTP server by asking it.

    Raises
    ------
    DistributedError
        Naming the address, what was found there and how long was waited.
    """
    import socket

    m = _TCP.fullmatch(address)
    host, port = m["host"].strip("[]"), int(m["port"])

    def fail(text):
        return DistributedError(f"{text}; start a Dask scheduler with `dask scheduler` and its "
                                f"workers with `dask worker {address}` (or raise "
                                "SINSCLI_SCHEDULER_TIMEOUT if it is only slow)",
                                option="scheduler", value=address)

    def first_bytes(send: bytes | None, wait: float) -> bytes | None:
        with socket.create_connection((host, port), timeout=timeout) as s:
            if send:
                s.sendall(send)
            s.settimeout(wait)
            try:
                return s.recv(64)
            except socket.timeout:
                return None

    try:
        got = first_bytes(None, timeout)
    except socket.timeout:
        raise fail(f"no Dask scheduler answered within {timeout:g} s (nothing accepted a "
                   "connection)") from None
    except OSError as exc:
        raise fail(f"no Dask scheduler answered within {timeout:g} s (cannot connect: "
                   f"{exc.strerror or type(exc).__name__})") from None
    if got == b"":
        raise fail("the server there closed the connection without a word: not a Dask "
                   "scheduler") from None
    if got is not None:
        for head, what in _BANNERS:
            if got.startswith(head):
                raise fail(f"{what} answers there, not a Dask scheduler")
        return
    ask = min(2.0, timeout)
    try:
        reply = first_bytes(b"GET / HTTP/1.0\r\nHost: sinscli\r\n\r\n", ask)
    except OSError:
        reply = None
    if reply and reply.startswith(b"HTTP/"):
        raise fail(f"an HTTP server answers there (it waits for a request: a Dask scheduler "
                   f"would have greeted within {timeout:g} s), not a Dask scheduler; a Dask "
                   "dashboard is not the scheduler's port (8786 by default)")
    raise fail(f"it accepts connections but sent nothing within {timeout:g} s (a Dask "
               "scheduler greets at once): not a Dask scheduler, or a hung one")


def require_dask(scheduler: Scheduler, load: bool = False) -> None:
    """Refuse, before any work, a scheduler when Dask (with ``distributed``) is missing:
    found on the path without being imported (a ``processes`` job too small for a pool
    never pays for importing it), or with ``load`` imported."""
    import importlib.util

    for name in ("dask", "distributed"):
        try:
            if load:
                __import__(name)
            elif importlib.util.find_spec(name) is None:      # sys.modules first
                raise ModuleNotFoundError(name=name)
        except (ImportError, ValueError) as exc:
            raise DistributedError(
                f"Dask is not installed ({getattr(exc, 'name', None) or name} missing); "
                "install it with pip install 'sinscli[dask]', or give no scheduler to run "
                "in this process", option="scheduler", value=scheduler.text) from None

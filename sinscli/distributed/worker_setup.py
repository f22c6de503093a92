"""Dask preload of the workers of ``--scheduler processes`` (a LocalCluster started by the
command): they ignore SIGINT. Ctrl-C in a terminal goes to the whole process group; the
command itself stops and closes the cluster (keeping the finished tasks), and the workers,
which it then shuts down, must not each print a KeyboardInterrupt traceback."""

from __future__ import annotations

import signal
import threading


def dask_setup(worker) -> None:
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)

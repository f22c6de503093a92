"""Two stages beside the computation: a reader that decodes the next batch while the
current one is integrated, and a writer that encodes and writes the last one.

pyarrow decodes and encodes Parquet with the GIL released and the numba kernels run
``nogil``, so on two cores the three stages overlap and the wall time approaches the
slowest one rather than their sum. Queues are bounded (``depth``), so memory is a few
batches whatever the record's length. An exception in a stage reaches the caller at its
next call, and closing stops the stage without waiting for the rest of the record.
"""

from __future__ import annotations

import queue
import threading
from typing import Callable, Iterable, Iterator

_END = object()


class Prefetch:
    """Iterate ``items`` in a background thread, ``depth`` items ahead."""

    def __init__(self, items: Iterable, depth: int = 2):
        self._queue: queue.Queue = queue.Queue(maxsize=depth)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, args=(iter(items),), daemon=True,
                                        name="sinscli-read")
        self._thread.start()

    def _put(self, item) -> bool:
        while not self._stop.is_set():
            try:
                self._queue.put(item, timeout=0.1)
                return True
            except queue.Full:
                continue
        return False

    def _run(self, items: Iterator):
        try:
            for item in items:
                if not self._put((None, item)):
                    return
        except BaseException as exc:            # re-raised in the consumer's thread
            self._put((exc, None))
            return
        self._put((None, _END))

    def __iter__(self):
        return self

    def __next__(self):
        exc, item = self._queue.get()
        if exc is not None:
            self.close()
            raise exc
        if item is _END:
            self.close()
            raise StopIteration
        return item

    def close(self) -> None:
        self._stop.set()
        self._thread.join()


class Background:
    """Call ``consume(item)`` for each submitted item, in order, in a background thread."""

    def __init__(self, consume: Callable, depth: int = 2):
        self._consume = consume
        self._queue: queue.Queue = queue.Queue(maxsize=depth)
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, daemon=True, name="sinscli-write")
        self._thread.start()

    def _run(self):
        while True:
            item = self._queue.get()
            if item is _END:
                return
            if self._error is None:
                try:
                    self._consume(item)
                except BaseException as exc:    # re-raised in the producer's thread
                    self._error = exc

    @property
    def failed(self) -> bool:
        """Whether ``consume`` raised (the error not yet re-raised to the producer)."""
        return self._error is not None

    def submit(self, item) -> None:
        if self._error is not None:
            self._raise()
        self._queue.put(item)

    def _raise(self):
        exc, self._error = self._error, None
        raise exc

    def close(self) -> None:
        """Wait for every submitted item; re-raise the stage's exception, if any."""
        self._queue.put(_END)
        self._thread.join()
        if self._error is not None:
            self._raise()

    def abandon(self) -> None:
        """Stop after the item in hand (on an error elsewhere); nothing is raised."""
        while True:
            try:
                self._queue.get_nowait()
            except queue.Empty:
                break
        self._queue.put(_END)
        self._thread.join()
        self._error = None

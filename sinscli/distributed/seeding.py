"""Per-task seeds and the split of Monte Carlo runs into batches.

A study's random streams are children of the study seed, spawned in a fixed order with
``numpy.random.SeedSequence.spawn`` (:func:`spawn_seeds`: one per method x case, exactly
the generators ``Generator.spawn`` gives, as the in-process study always did). A batch of
runs ``[start, stop)`` of one method x case gets that case's child seed and a
:class:`ReplayedStream`: it replays the case's whole stream — every draw is made for all
``runs`` runs, as the unsplit study draws them — and keeps its own rows. So each run sees
the very numbers it sees in the unsplit study, whatever the batch size or the worker, and
the tables are bit-identical to the in-process ones. The price: each batch redraws the
case's random numbers (a few per cent of a case's work; B batches per case pay it B times).
"""

from __future__ import annotations

import numpy as np


def spawn_seeds(rng: np.random.Generator, n: int) -> list[tuple[type, np.random.SeedSequence]]:
    """``n`` child seeds of ``rng`` (its bit-generator type and SeedSequence each), the
    same children ``rng.spawn(n)`` makes (and, like it, advancing ``rng``'s spawn count)."""
    return [(type(g.bit_generator), g.bit_generator.seed_seq) for g in rng.spawn(n)]


def generator(seed: tuple[type, np.random.SeedSequence]) -> np.random.Generator:
    """The Generator of a child seed from :func:`spawn_seeds` (the one ``spawn`` gave)."""
    kind, seq = seed
    return np.random.Generator(kind(seq))


def split_runs(runs: int, batch: int | None) -> list[tuple[int, int]]:
    """``[start, stop)`` run ranges of at most ``batch`` runs (None: one range)."""
    if batch is None or batch >= runs:
        return [(0, runs)]
    if batch < 1:
        raise ValueError("batch must be >= 1")
    return [(s, min(s + batch, runs)) for s in range(0, runs, batch)]


class ReplayedStream:
    """The random draws of rows ``[start, stop)`` of a batch of ``total`` runs.

    Stands in for a ``numpy.random.Generator`` in code that draws arrays whose first axis
    is the run (``size=(count, ...)`` with ``count = stop - start``): each draw is made
    with ``size=(total, ...)`` from the case's own generator and sliced. Only the methods
    the calibration study draws with exist, so a new kind of draw fails loudly instead of
    silently breaking the run-by-run reproducibility.
    """

    def __init__(self, rng: np.random.Generator, total: int, start: int, stop: int):
        if not 0 <= start < stop <= total:
            raise ValueError(f"run range [{start}, {stop}) outside 0..{total}")
        self._rng, self.total, self.start, self.stop = rng, total, start, stop

    def _full(self, size) -> tuple[int, ...]:
        size = (size,) if np.isscalar(size) else tuple(size)
        if not size or size[0] != self.stop - self.start:
            raise ValueError(f"a replayed draw must lead with the {self.stop - self.start} "
                             f"runs of its batch, got size {size}")
        return (self.total, *size[1:])

    def standard_normal(self, size):
        return self._rng.standard_normal(self._full(size))[self.start:self.stop]

    def uniform(self, low=0.0, high=1.0, size=None):
        return self._rng.uniform(low, high, self._full(size))[self.start:self.stop]

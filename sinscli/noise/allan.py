"""Overlapping Allan variance of a long record, computed in one pass in bounded memory.

Definitions (IEEE Std 952-1997 Annex C, IEEE Std 1293-1998 Annex D; El-Sheimy, Hou & Niu
2008). A signal sampled every ``h`` seconds is given as *increments* ``x_i`` (the angle or
velocity gathered over sample ``i``: a rate sample times ``h``, or an increment output as
is). Its integral ``θ_k = Σ_{i≤k} x_i`` (``θ_0 = 0``) is the angle (velocity). At the
averaging time ``τ = m h`` the overlapping estimate is

    σ²(τ) = Σ_k (θ_{k+2m} − 2 θ_{k+m} + θ_k)² / (2 τ² n_m)

over the ``n_m`` admissible ``k`` (``k = 0, 1, …, K − 2m`` for ``K`` increments).

Bounded memory. The record is fed in chunks (:meth:`OverlappingAllan.update`); the running
integral is carried from chunk to chunk, so no array of the record's length is ever held.
For ``m < 2L`` (``L`` = :data:`RESOLUTION`) every ``k`` is used, from a tail of the last
``2 m`` integral values. For larger ``m`` the integral is kept only at every ``D``-th
sample, ``D`` the power of two with ``L ≤ m / D < 2L`` (and ``m`` is rounded to a multiple
of ``D``), and the sum runs over ``k = 0, D, 2D, …``: a *decimated overlapping* estimate.
Each term is still an exact second difference at ``τ = m h``, so the estimate is unbiased;
it drops only terms whose neighbours overlap them by more than ``1 − 1/L`` (for white and
random-walk noises the variance of the estimate grows by ``O(1/L²)``; measured in
``tests/test_noise_allan.py``). Memory: a tail of at most ``4 L`` values per power of two,
i.e. a few tens of kilobytes at any record length; time: ``O(K)`` per axis (``≈ p (log2 L
+ 2)`` passes for ``p`` points per octave).

Rounding. A constant increment (the bias, gravity) is removed before integration (the
first chunk's mean; second differences do not see it), so that the integral of a long
record stays small and the second differences keep their digits.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sinscli.noise.allan_kernel import _second_difference_sums

#: ``L``: an averaging factor ``m ≥ 2L`` is evaluated on the integral kept every ``D``
#: samples, ``L ≤ m/D < 2L``
RESOLUTION = 64


def decimation(m: int, resolution: int | None = RESOLUTION) -> int:
    """The stride ``D`` used for averaging factor ``m``: 1 below ``2L`` (always, for
    ``resolution`` None: the plain overlapping estimate, memory ``O(m)``), else the power of
    two with ``L ≤ m / D < 2L``."""
    if resolution is None or m < 2 * resolution:
        return 1
    return 1 << int(np.floor(np.log2(m / resolution)))


def m_grid(n_increments: int, per_octave: int = 4, m_min: int = 1, m_max: int | None = None,
           resolution: int | None = RESOLUTION) -> np.ndarray:
    """Averaging factors ``m`` (τ = m h), ``per_octave`` per octave, log-spaced.

    Parameters
    ----------
    n_increments : number of samples ``K`` of the longest stretch analysed.
    per_octave : points per factor of two in τ (1: octaves; 4: quarter octaves).
    m_min, m_max : smallest and largest factor; ``m_max`` defaults to ``(K − 1) // 2``,
        the largest with two terms.
    resolution : ``L`` of the module docstring; factors ``≥ 2L`` are rounded to a multiple
        of their stride.

    Returns
    -------
    ndarray of int64, shape (P,)
        Increasing, unique factors.
    """
    if per_octave < 1:
        raise ValueError("per_octave must be at least 1")
    top = (n_increments - 1) // 2 if m_max is None else min(m_max, (n_increments - 1) // 2)
    if top < m_min:
        return np.zeros(0, dtype=np.int64)
    steps = int(np.floor(per_octave * np.log2(top / m_min))) + 1
    raw = np.round(m_min * 2.0 ** (np.arange(steps) / per_octave)).astype(np.int64)
    out = []
    for m in np.unique(raw):
        d = decimation(int(m), resolution)
        m = int(round(m / d)) * d
        if m_min <= m <= top:
            out.append(m)
    return np.unique(np.asarray(out, dtype=np.int64))


@dataclass
class _Level:
    stride: int
    index: np.ndarray          # positions in the m grid
    ms: np.ndarray             # m / stride
    tail: np.ndarray           # last values of the decimated integral
    keep: int                  # how many of them to keep


class OverlappingAllan:
    """Streaming overlapping Allan variance of one signal.

    Parameters
    ----------
    ms : ndarray of int, shape (P,)
        Averaging factors (from :func:`m_grid`); each must be a multiple of its
        :func:`decimation` stride.
    resolution : ``L`` of the module docstring.

    Examples
    --------
    >>> acc = OverlappingAllan(m_grid(10**6))
    >>> for chunk in chunks:                 # increments, rad or m/s per sample
    ...     acc.update(chunk)
    >>> avar = acc.sums / (2 * (acc.ms * h) ** 2 * acc.counts)
    """

    def __init__(self, ms: np.ndarray, resolution: int | None = RESOLUTION):
        self.ms = np.asarray(ms, dtype=np.int64)
        self.resolution = resolution
        self.sums = np.zeros(len(self.ms))
        self.counts = np.zeros(len(self.ms), dtype=np.int64)
        self.n = 0                     # increments seen
        self.offset: float | None = None
        self._theta = 0.0              # integral after the last increment seen
        strides = np.array([decimation(int(m), resolution) for m in self.ms], dtype=np.int64)
        if np.any(self.ms % np.maximum(strides, 1)):
            raise ValueError("every m >= 2*resolution must be a multiple of its stride "
                             "(build the grid with m_grid)")
        self._levels = []
        for d in np.unique(strides):
            idx = np.flatnonzero(strides == d)
            ms_d = self.ms[idx] // d
            # the decimated integral starts with θ_0 = 0 at index 0
            self._levels.append(_Level(int(d), idx, ms_d, np.zeros(1), int(2 * ms_d.max())))

    def update(self, increments: np.ndarray) -> None:
        """Feed the next increments (1-D, rad or m/s per sample, in time order)."""
        x = np.asarray(increments, dtype=np.float64)
        if x.ndim != 1:
            raise ValueError("increments must be 1-D")
        if x.size == 0:
            return
        if self.offset is None:
            self.offset = float(np.mean(x))
        theta = np.cumsum(x - self.offset)
        theta += self._theta
        n0, n1 = self.n, self.n + x.size
        for lev in self._levels:
            d = lev.stride
            first = n0 // d + 1                   # first new index of the decimated series
            last = n1 // d
            if last >= first:
                new = theta[np.arange(first, last + 1) * d - n0 - 1]
                z = np.concatenate([lev.tail, new])
                sums = np.zeros(len(lev.ms))
                counts = np.zeros(len(lev.ms), dtype=np.int64)
                _second_difference_sums(z, len(lev.tail), lev.ms, sums, counts)
                self.sums[lev.index] += sums
                self.counts[lev.index] += counts
                lev.tail = z[-lev.keep:] if len(z) > lev.keep else z
        self._theta = float(theta[-1])
        self.n = n1

    def avar(self, h: float) -> np.ndarray:
        """σ²(τ) per factor (NaN where no term exists), in (input units / s)²."""
        tau = self.ms * h
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(self.counts > 0,
                            self.sums / (2.0 * tau ** 2 * np.maximum(self.counts, 1)), np.nan)


def overlapping_avar(increments: np.ndarray, h: float, ms: np.ndarray,
                     chunk: int = 1 << 20, resolution: int | None = RESOLUTION
                     ) -> tuple[np.ndarray, np.ndarray]:
    """Overlapping Allan variance of an in-memory signal (see the module docstring).

    Parameters
    ----------
    increments : ndarray, shape (K,)
        Increments per sample (rate samples times ``h``, or increment outputs).
    h : float
        Sample interval, s.
    ms : ndarray of int, shape (P,)
        Averaging factors (:func:`m_grid`).
    chunk : samples fed per step (memory: a few arrays of this length).
    resolution : ``L`` of the module docstring; None for the plain overlapping estimate.

    Returns
    -------
    avar : ndarray, shape (P,)
        σ²(m h), (units of increments / s)².
    counts : ndarray of int64, shape (P,)
        Terms summed per factor.
    """
    acc = OverlappingAllan(ms, resolution)
    x = np.asarray(increments, dtype=np.float64)
    for i in range(0, len(x), chunk):
        acc.update(x[i:i + chunk])
    return acc.avar(h), acc.counts

"""Units read off the data: the accelerometer's from gravity at rest, the gyro's from its
noise at rest and its peaks, a time column's from its steps.

Every rule returns the unit (None when the data cannot tell) and one sentence with the
figures it used, which the proposal prints as a comment.

Accelerometer (|mean| of the triad over its quietest stretch of rows, ``m``)
    ``m`` in [:data:`G_BAND`] g -> ``g``; in [:data:`MS2_BAND`] -> ``m/s^2`` (9.81 with
    room for an uncalibrated MEMS's scale and bias errors and local gravity); in
    [:data:`MG_BAND`] -> ``mg``; integers with ``m`` above :data:`COUNTS_ABOVE` -> raw
    counts (``m`` near 16384, 8192, 4096 or 2048 is 1 g at the ±2, ±4, ±8 or ±16 g range
    of a 16-bit part: the scale is the user's to give). Anything else: unknown.
Gyro (``s``: median per-axis standard deviation over the quietest stretch; ``p``: the
99.9th percentile of ``|w|`` over the record)
    A hand-moved MEMS at rest shows 0.001-0.03 rad/s (0.06-1.7 deg/s) of sample noise,
    and it turns at most at its full scale, ±2000 deg/s = 34.9 rad/s. So ``p`` above
    :data:`MAX_RAD_S` or ``s`` above :data:`MAX_NOISE_RAD_S` (5.7 deg/s of noise at rest)
    cannot be rad/s -> ``deg/s``; ``s`` below :data:`MIN_NOISE_DEG_S` (36 deg/h of noise
    is below a MEMS's, even on a 1-bit-quantised output) cannot be deg/s -> ``rad/s``.
    Between the two (``s`` 0.01-0.1, ``p`` below 34.9) either unit is possible: ``rad/s``
    is assumed when ``p`` is below :data:`ASSUME_RAD_S_PEAK` (a hand's turn of more than
    6 rad/s = 340 deg/s is rare, one of more than 6 deg/s is not), else ``deg/s``, and the
    proposal says "assumed". Integers with ``p`` above :data:`COUNTS_ABOVE`: raw counts.
Time column (``d``: median step in the column's own unit)
    A unit is plausible when it makes the rate ``1 / d`` an IMU's, :data:`RATE_BAND` Hz.
    A name that gives the unit (``[ns]``, ``_ms``, ``millis``) decides. Else a Unix-epoch
    magnitude of the first stamp (about 1.0e9-2.1e9 s, 1e12 ms, 1e15 us, 1e18 ns: years
    2001-2036) decides among the plausible units; else the only plausible unit; else,
    of several, the one whose rate is nearest 100 Hz, "assumed".
"""

from __future__ import annotations

import numpy as np

from sinscli.units import STANDARD_GRAVITY_M_S2, TIME_UNITS

G_BAND = (0.8, 1.25)
MS2_BAND = (7.8, 12.3)
MG_BAND = (800.0, 1250.0)
COUNTS_ABOVE = 100.0
MAX_RAD_S = 34.9
MAX_NOISE_RAD_S = 0.1
MIN_NOISE_DEG_S = 0.01
ASSUME_RAD_S_PEAK = 6.0
#: rows a quiet stretch needs for its spread to count as the sensor's noise
MIN_QUIET_ROWS = 8
RATE_BAND = (1.0, 10_000.0)
#: (low, high) of a Unix-epoch first stamp in each unit (2001-09-09 ... 2036-07-18)
EPOCH = {u: (1e9 / f * 1.0, 2.1e9 / f * 1.0) for u, f in TIME_UNITS.items()}
#: 1 g in counts of a 16-bit part at its ±2, ±4, ±8, ±16 g ranges
G_COUNTS = {16384: 2, 8192: 4, 4096: 8, 2048: 16}


def quietest(values: np.ndarray, window: int) -> slice:
    """The rows of the window (``window`` rows, stepping by half of it) whose summed
    per-axis standard deviation is least; ``values`` (N, 3)."""
    n = len(values)
    window = max(2, min(window, n))
    step = max(1, window // 2)
    starts = range(0, max(1, n - window + 1), step)
    best = min(starts, key=lambda a: float(values[a:a + window].std(axis=0).sum()))
    return slice(best, best + window)


def is_integer(values: np.ndarray) -> bool:
    return bool(np.all(np.isfinite(values)) and np.all(values == np.round(values)))


def accel_unit(values: np.ndarray, quiet: slice) -> tuple[str | None, str]:
    """(unit or None, why) of an accelerometer triad (N, 3)."""
    m = float(np.linalg.norm(values[quiet].mean(axis=0)))
    what = f"|a| at rest (quietest {quiet.stop - quiet.start} rows) = {m:.4g}"
    if G_BAND[0] <= m <= G_BAND[1]:
        return "g", f"{what} -> g"
    if MS2_BAND[0] <= m <= MS2_BAND[1]:
        return "m/s^2", f"{what} -> m/s^2 ({m / STANDARD_GRAVITY_M_S2:.3f} g)"
    if MG_BAND[0] <= m <= MG_BAND[1]:
        return "mg", f"{what} -> mg"
    if m > COUNTS_ABOVE and is_integer(values):
        near = min(G_COUNTS, key=lambda c: abs(np.log(m / c)))
        return "raw", (f"{what}, integers -> raw counts (near {near} = 1 g at ±"
                       f"{G_COUNTS[near]} g of a 16-bit part?): the scale is not in the data, "
                       "give raw.accel_sensitivity (counts per g) or calibrate")
    return None, (f"{what}: not 1 g in g, m/s^2, mg or counts; UNKNOWN, give accel_unit "
                  "(m/s^2, g, mg, raw)")


def gyro_unit(values: np.ndarray, quiet: slice, counts: bool) -> tuple[str | None, str]:
    """(unit or None, why) of a gyro triad (N, 3); ``counts``: the accelerometer is in
    raw counts (then integer gyro words are too)."""
    s = float(np.median(values[quiet].std(axis=0)))
    p = float(np.percentile(np.linalg.norm(values, axis=1), 99.9))
    what = f"quiet spread {s:.3g}, peak |w| {p:.4g}"
    if is_integer(values) and (counts or p > COUNTS_ABOVE):
        return "raw", (f"{what}, integers -> raw counts: give raw.gyro_sensitivity "
                       "(counts per deg/s) or calibrate")
    # no noise seen (a stretch of identical samples: coarse rounding, or too few rows)
    # says nothing of the noise level, so only the peaks can decide
    noise = s > 0 and quiet.stop - quiet.start >= MIN_QUIET_ROWS
    if p > MAX_RAD_S or (noise and s > MAX_NOISE_RAD_S):
        why = (f"peak > {MAX_RAD_S} (2000 deg/s in rad/s)" if p > MAX_RAD_S
               else f"spread > {MAX_NOISE_RAD_S} (too noisy at rest for rad/s)")
        return "deg/s", f"{what}: {why} -> deg/s"
    if noise and s < MIN_NOISE_DEG_S:
        return "rad/s", f"{what}: spread < {MIN_NOISE_DEG_S} (too quiet for deg/s) -> rad/s"
    if not noise:
        what += " (no noise seen: identical samples or too few rows)"
    if p < ASSUME_RAD_S_PEAK:
        return "rad/s", f"{what}: either unit fits; rad/s assumed (peak < {ASSUME_RAD_S_PEAK})"
    return "deg/s", f"{what}: either unit fits; deg/s assumed (peak >= {ASSUME_RAD_S_PEAK})"


def time_unit(first: float, steps: np.ndarray, named: str | None) -> tuple[str | None, str]:
    """(unit or None, why) of a time column from its first stamp and its steps (in the
    column's own unit); ``named``: the unit its name gives."""
    d = float(np.median(steps))
    if d <= 0:
        return None, "steps not positive: UNKNOWN, give time_unit"
    rates = {u: 1.0 / (d * f) for u, f in TIME_UNITS.items()}
    if named is not None:
        return named, f"unit from the column's name; median step {d:.6g} {named} -> " \
                      f"{rates[named]:.6g} Hz"
    ok = [u for u, r in rates.items() if RATE_BAND[0] <= r <= RATE_BAND[1]]
    epoch = [u for u in ok if EPOCH[u][0] <= abs(first) <= EPOCH[u][1]]
    shown = f"median step {d:.6g}"
    if epoch:
        u = epoch[0]
        return u, f"{shown}, first stamp {first:.6g} (Unix epoch in {u}) -> {u}, {rates[u]:.6g} Hz"
    if len(ok) == 1:
        return ok[0], (f"{shown} -> {ok[0]}, {rates[ok[0]]:.6g} Hz (the only unit giving "
                       "1 Hz-10 kHz)")
    if ok:
        u = min(ok, key=lambda v: abs(np.log10(rates[v]) - 2.0))
        others = ", ".join(f"{v}: {rates[v]:.6g} Hz" for v in ok if v != u)
        return u, f"{shown} -> {u}, {rates[u]:.6g} Hz assumed (also plausible: {others})"
    return None, f"{shown}: no unit gives an IMU rate of 1 Hz-10 kHz; UNKNOWN, give time_unit"

"""Static windows: the motion figures of a window, their check, and the detector.

A record is cut into sub-windows of ``window_s`` (the tail shorter than half of one joins
the last); within a sub-window the samples are averaged over blocks of ``block_s``. The
figures of a sub-window (see :class:`~sinscli.alignment.config.DetectorConfig`):

- ``gyro_rate``: |mean gyro rate| (rad/s) — a steady rotation, which no spread shows;
- ``gyro_spread``, ``accel_spread``: the largest per-axis standard deviation of the block
  means (rad/s, m/s^2) — vibration, handling, oscillation;
- ``tilt``: the angle (rad) between the sub-window's mean specific force and the window's.

A window is static when every sub-window is below every threshold and the window's mean
specific force is within ``gravity_tolerance`` of normal gravity. Block means keep the
figures of a navigation-grade sensor free of its per-sample quantization (a 2" pulse at
2 kHz is 0.45 °/s of noise per sample, 0.005 °/s over a 50 ms block) while hand tremor,
coning or a turn stay far above the thresholds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sinscli.alignment.config import DetectorConfig
from sinscli.errors import SinsError

FIGURES = ("gyro_rate", "gyro_spread", "accel_spread", "tilt")
#: figure -> (threshold attribute, display unit, factor SI -> display)
_SHOW = {"gyro_rate": ("gyro_rate_threshold", "°/s", 180.0 / np.pi),
         "gyro_spread": ("gyro_spread_threshold", "°/s", 180.0 / np.pi),
         "accel_spread": ("accel_spread_threshold", "m/s²", 1.0),
         "tilt": ("tilt_threshold", "°", 180.0 / np.pi)}
#: figure -> key suffix of its SI unit in the artefact
SI_KEYS = {"gyro_rate": "gyro_rate_rad_s", "gyro_spread": "gyro_spread_rad_s",
           "accel_spread": "accel_spread_m_s2", "tilt": "tilt_rad"}


class AlignmentError(SinsError):
    """The alignment cannot be done as asked (a window that moves, too short, a pole…)."""


@dataclass
class SubWindows:
    """Per sub-window figures of a stretch of samples (``edges``: M + 1 sample indices)."""

    edges: np.ndarray
    gyro_rate: np.ndarray
    gyro_spread: np.ndarray
    accel_spread: np.ndarray
    mean_f: np.ndarray            # (M, 3)

    def static(self, det: DetectorConfig) -> np.ndarray:
        return ((self.gyro_rate <= det.gyro_rate_threshold)
                & (self.gyro_spread <= det.gyro_spread_threshold)
                & (self.accel_spread <= det.accel_spread_threshold))


def _spread(x: np.ndarray, nb: int) -> float:
    k = len(x) // nb
    if k >= 2:
        x = x[:k * nb].reshape(k, nb, 3).mean(axis=1)
    return float(x.std(axis=0).max()) if len(x) > 1 else 0.0


def sub_windows(gyro: np.ndarray, accel: np.ndarray, fs: float, det: DetectorConfig) -> SubWindows:
    """Figures of each sub-window of ``gyro`` (rad/s) and ``accel`` (m/s^2), shape (N, 3)."""
    n = len(gyro)
    per = max(1, int(round(det.window_s * fs)))
    nb = max(1, int(round(det.block_s * fs)))
    edges = list(range(0, n, per)) + [n]
    if len(edges) > 2 and edges[-1] - edges[-2] < per / 2:
        del edges[-2]
    edges = np.asarray(edges)
    m = len(edges) - 1
    out = SubWindows(edges, np.zeros(m), np.zeros(m), np.zeros(m), np.zeros((m, 3)))
    for i in range(m):
        g, a = gyro[edges[i]:edges[i + 1]], accel[edges[i]:edges[i + 1]]
        out.gyro_rate[i] = np.linalg.norm(g.mean(axis=0))
        out.gyro_spread[i] = _spread(g, nb)
        out.accel_spread[i] = _spread(a, nb)
        out.mean_f[i] = a.mean(axis=0)
    return out


def _angle(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.sum(a * b, axis=-1))


def gaps(t: np.ndarray, dt: float) -> np.ndarray:
    """Indices ``i`` where the stamps jump, ``t[i + 1] - t[i] > 1.5 dt`` (no samples in
    between: a calibration session between positions, a dropped stretch)."""
    return np.flatnonzero(np.diff(t) > 1.5 * dt)


def window_figures(gyro, accel, t, fs, det: DetectorConfig, gravity: float) -> dict:
    """The motion figures of one window (largest over its sub-windows, with the time of
    the sub-window where each peaks) and its gravity figure."""
    sub = sub_windows(gyro, accel, fs, det)
    f_mean = accel.mean(axis=0)
    tilt = _angle(sub.mean_f, f_mean[None])
    values = {"gyro_rate": sub.gyro_rate, "gyro_spread": sub.gyro_spread,
              "accel_spread": sub.accel_spread, "tilt": tilt}
    out = {}
    for name, v in values.items():
        i = int(np.argmax(v))
        out[name] = {"value": float(v[i]), "at_s": float(t[sub.edges[i]])}
    norm = float(np.linalg.norm(f_mean))
    out["gravity"] = {"specific_force_norm_m_s2": norm, "normal_gravity_m_s2": gravity,
                      "relative_difference": abs(norm - gravity) / gravity}
    return out


def check_static(figures: dict, det: DetectorConfig, where: str) -> None:
    """Refuse a window whose figures exceed the thresholds (one line: figure, time,
    threshold and the config key)."""
    for name in FIGURES:
        attr, unit, k = _SHOW[name]
        value, limit = figures[name]["value"], getattr(det, attr)
        if value > limit:
            key = attr + {"°/s": "_deg_s", "°": "_deg"}.get(unit, "")
            raise AlignmentError(f"{where} is not static: {name.replace('_', ' ')} "
                                 f"{value * k:.4g} {unit} in the sub-window at "
                                 f"{figures[name]['at_s']:.6g} s, above the threshold "
                                 f"{limit * k:.4g} {unit} (key 'detector.{key}')")
    grav = figures["gravity"]
    if grav["relative_difference"] > det.gravity_tolerance:
        raise AlignmentError(f"{where}: mean |specific force| {grav['specific_force_norm_m_s2']:.5g}"
                             f" m/s² differs from normal gravity {grav['normal_gravity_m_s2']:.5g}"
                             f" m/s² by {100 * grav['relative_difference']:.3g} %, above "
                             f"{100 * det.gravity_tolerance:.3g} % (key "
                             "'detector.gravity_tolerance'): not at rest, or accelerometers "
                             "not in m/s²")


def detect_static(gyro, accel, t, fs, det: DetectorConfig, gravity: float,
                  where: str = "record") -> tuple[slice, dict]:
    """The static window the detector picks, and what it found.

    Runs of static sub-windows (gyro rate and both spreads below their thresholds) are
    candidates; a run's ends next to a moving sub-window are trimmed by ``margin_s``;
    candidates shorter than ``min_duration_s`` or failing the tilt or gravity figure are
    dropped; of the rest the first (or the longest, ``choose``) is taken.

    Returns
    -------
    rows : slice of the samples of the window.
    found : ``{"candidates": [[t_start_s, t_end_s], ...], "static_fraction": …}``.

    Raises
    ------
    AlignmentError
        No window qualifies: names the longest quiet stretch and the smallest figures of
        the record against their thresholds.
    """
    margin = int(round(det.margin_s * fs))
    runs, quiet, total = [], 0, 0
    pieces = np.concatenate([[0], gaps(t, 1.0 / fs) + 1, [len(t)]])
    for p0, p1 in zip(pieces[:-1], pieces[1:]):       # never across a gap in the stamps
        sub = sub_windows(gyro[p0:p1], accel[p0:p1], fs, det)
        ok = sub.static(det)
        m = len(ok)
        quiet, total = quiet + int(ok.sum()), total + m
        i = 0
        while i < m:
            if not ok[i]:
                i += 1
                continue
            j = i
            while j < m and ok[j]:
                j += 1
            a = p0 + sub.edges[i] + (margin if i > 0 else 0)
            b = p0 + sub.edges[j] - (margin if j < m else 0)
            runs.append((a, b))
            i = j
    good, rejected = [], []
    for a, b in runs:
        if b - a < det.min_duration_s * fs:
            rejected.append((a, b, f"shorter than {det.min_duration_s:g} s"))
            continue
        figs = window_figures(gyro[a:b], accel[a:b], t[a:b], fs, det, gravity)
        try:
            check_static(figs, det, "window")
        except AlignmentError as exc:
            rejected.append((a, b, str(exc)))
            continue
        good.append((a, b))
    found = {"candidates": [[float(t[a]), float(t[b - 1])] for a, b in good],
             "static_fraction": quiet / total if total else 0.0}
    if not good:
        if rejected:
            a, b, why = max(rejected, key=lambda r: r[1] - r[0])
            longest = (f"the longest quiet stretch, {t[a]:.6g}–{t[b - 1]:.6g} s "
                       f"({(b - a) / fs:.3g} s), is rejected: {why}")
        else:
            k = _SHOW
            sub = sub_windows(gyro, accel, fs, det)
            longest = ("no sub-window is quiet: smallest gyro rate "
                       f"{sub.gyro_rate.min() * k['gyro_rate'][2]:.4g} °/s (threshold "
                       f"{det.gyro_rate_threshold * k['gyro_rate'][2]:.4g}), gyro spread "
                       f"{sub.gyro_spread.min() * k['gyro_spread'][2]:.4g} °/s (threshold "
                       f"{det.gyro_spread_threshold * k['gyro_spread'][2]:.4g}), accel "
                       f"spread {sub.accel_spread.min():.4g} m/s² (threshold "
                       f"{det.accel_spread_threshold:.4g})")
        raise AlignmentError(f"{where}: no static window of at least {det.min_duration_s:g} s "
                             f"found; {longest} (give <<window>> T0:T1, or change the "
                             "'detector' thresholds)")
    a, b = max(good, key=lambda r: r[1] - r[0]) if det.choose == "longest" else good[0]
    return slice(int(a), int(b)), found

"""``sinscli noise``: Allan deviation of every axis of a static IMU record and the noise
terms identified from it — one streaming pass over the chosen stretches, bounded memory.

Pipeline: open the record for chunked reading (:mod:`sinscli.noise.source`); choose the
stretches (:mod:`sinscli.noise.windows`: whole record, a time window, labelled sections
pooled, or the detected static stretch); feed each axis's increments to one
:class:`~sinscli.noise.allan.OverlappingAllan` per stretch; pool the sums (several
stretches: every second difference lies inside one stretch, their EDFs add); fit the
terms per axis (:mod:`sinscli.noise.terms`); write the curve table
(:mod:`sinscli.noise.curve`) and the terms in engineers' units and in config form
(:mod:`sinscli.noise.units`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sinscli.config import load_config, spec, to_dict
from sinscli.errors import ConfigError, SinsError
from sinscli.io.schemas import ACCEL, GYRO
from sinscli.noise.terms import TERM_NAMES, TERMS

KIND_KEYS = {"gyro": "gyro_kind", "accel": "accel_kind"}

#: Fewest independent clusters (non-overlapping averages of length τ, K = N/m) at the τ where
#: a term begins to dominate for its value to be reported. The relative 1σ error of an Allan
#: deviation estimate from K clusters is 1/√(2(K − 1)) (IEEE Std 952-1997, Annex C, C.2;
#: El-Sheimy, Hou & Niu 2008, eq. 9): K ≥ 9 keeps it at 25 % or less. A term first dominant
#: at τ with fewer clusters rests only on the last octaves of the record (at the default
#: fit_max_fraction the fit reaches K = 4, 41 %): it is left out, with the record length it
#: needs (9 τ), rather than reported as if resolved.
MIN_CLUSTERS = 9


@dataclass(frozen=True)
class NoiseConfig:
    """Settings of ``sinscli noise`` (``configs/noise/*.yaml``, ``--set``)."""

    sensors: tuple[str, ...] = spec(("gyro", "accel"), choices=("gyro", "accel"))
    terms: tuple[str, ...] = spec(TERM_NAMES, choices=TERM_NAMES, doc="terms to fit")
    per_octave: int = spec(4, ge=1, le=16, doc="τ points per factor of two")
    resolution: int | None = spec(64, ge=8, doc="L of sinscli.noise.allan; null: full overlap")
    confidence: float = spec(0.683, gt=0.0, lt=1.0, doc="coverage of the intervals")
    fit_max_fraction: float = spec(0.25, gt=0.0, le=0.5,
                                   doc="fit τ up to this fraction of the longest stretch")
    fit_min_tau_s: float | None = spec(None, gt=0.0, doc="fit τ from this value (s) up")
    tau_max_s: float | None = spec(None, gt=0.0, doc="largest τ computed")
    window: tuple[float, ...] | None = spec(None, doc="[start, end] s of the record's time")
    sections: tuple[str, ...] = spec((), doc="section labels to pool")
    detect: bool = spec(False, doc="analyse the longest static stretch found")
    block_s: float = spec(0.5, gt=0.0, doc="detection: the static detector's window, s "
                                           "(sinscli.statics)")
    static_factor: float = spec(3.0, gt=1.0, doc="detection: a static window's variance over "
                                                  "the noise measured on the record, at most")

    def __post_init__(self):
        for key, choices in (("sensors", "gyro, accel or both"), ("terms", ", ".join(TERM_NAMES))):
            if not getattr(self, key):
                raise ConfigError(f"key {key!r} is empty: give at least one of {choices}")
        chosen = [k for k, v in (("window", self.window), ("sections", self.sections),
                                 ("detect", self.detect)) if v]
        if len(chosen) > 1:
            raise ConfigError(f"keys {' and '.join(map(repr, chosen))} exclude each other")
        if self.window is not None and len(self.window) != 2:
            raise ConfigError("key 'window' needs two times, [start, end] in s")


def load_noise_config(path=None, overrides: dict | None = None) -> NoiseConfig:
    return load_config(path, NoiseConfig, overrides)


@dataclass
class NoiseResult:
    curve: object            # pandas DataFrame (schema allan_curve)
    units: dict
    meta: dict
    body: dict


def _stretches(rec, cfg: NoiseConfig, channels):
    from sinscli.noise import windows

    if cfg.window is not None:
        return "window", windows.time_window(rec, *cfg.window)
    if cfg.sections:
        return "sections", windows.sections(rec, cfg.sections)
    if cfg.detect:
        return "detected", windows.detect(rec, channels, cfg.block_s, cfg.static_factor)
    return "whole", windows.whole(rec)


def _motion_check(rec, cfg: NoiseConfig, channels) -> list[str]:
    """A note when the whole record is analysed but does not look static throughout."""
    from sinscli.noise import windows

    try:
        found = windows.detect(rec, channels, cfg.block_s, cfg.static_factor)[0]
    except SinsError:
        return ["no static stretch found by the detector: is the record static?"]
    if found.rows < 0.95 * rec.n_rows:
        return [f"the detector finds the record static only over {found.t0:g}–{found.t1:g} s "
                f"({found.rows} of {rec.n_rows} samples): if it moves, use --detect or "
                "--window"]
    return []


def _channels(rec, cfg: NoiseConfig, notes: list[str]) -> dict[str, str]:
    """Column -> kind of every axis analysed."""
    out = {}
    for sensor in cfg.sensors:
        cols = GYRO if sensor == "gyro" else ACCEL
        if sensor == "accel" and not rec.has_accel:
            notes.append("the record has no accelerometer columns")
            continue
        kind = rec.meta.get(KIND_KEYS[sensor])
        if kind == "raw":
            raise SinsError(f"{rec.path}: {sensor} columns are raw outputs; calibrate them "
                            "into SI units first (the noise terms need rad/s or m/s^2)")
        out.update({c: kind for c in cols})
    if not out:
        raise SinsError(f"{rec.path}: nothing to analyse (sensors {list(cfg.sensors)})")
    return out


def allan_pass(rec, channels: dict[str, str], stretches, ms, resolution):
    """Pooled sums of every channel: (avar (C, P), counts (C, P)) over the stretches."""
    from sinscli.noise.allan import OverlappingAllan
    from sinscli.noise.source import increments

    sums = np.zeros((len(channels), len(ms)))
    counts = np.zeros((len(channels), len(ms)), dtype=np.int64)
    for st in stretches:
        accs = [OverlappingAllan(ms, resolution) for _ in channels]
        for _, data in rec.chunks(list(channels), st.start, st.stop):
            for acc, (col, kind) in zip(accs, channels.items()):
                acc.update(increments(data, col, kind, rec.h))
        for i, acc in enumerate(accs):
            sums[i] += acc.sums
            counts[i] += acc.counts
    tau = ms * rec.h
    with np.errstate(invalid="ignore", divide="ignore"):
        avar = np.where(counts > 0, sums / (2.0 * tau ** 2 * np.maximum(counts, 1)), np.nan)
    return avar, counts


def _left_out(ident, stretches, h: float) -> dict[str, dict]:
    """Resolved terms the record is too short for (:data:`MIN_CLUSTERS`): term -> the τ
    where it begins to dominate (or its share peaks), the clusters the stretches hold
    there and the record length it needs."""
    out = {}
    for name, est in ident.terms.items():
        if not est.resolved:
            continue
        tau0 = est.tau_range[0]
        m = max(int(round(tau0 / h)), 1)
        clusters = int(sum(s.rows // m for s in stretches))
        if clusters < MIN_CLUSTERS:
            out[name] = {"tau_s": tau0, "clusters": clusters,
                         "record_needed_s": MIN_CLUSTERS * tau0}
    return out


def _round(x: float, digits: int = 4) -> float:
    return float(f"{x:.{digits}g}") if math.isfinite(x) else x


def analyse(path, cfg: NoiseConfig) -> NoiseResult:
    """Allan deviation and noise terms of every axis of the IMU record at ``path``.

    Parameters
    ----------
    path : IMU Parquet (schema ``imu``; gyro rate in rad/s or increments in rad,
        accelerometer specific force in m/s² or increments in m/s).
    cfg : settings (:class:`NoiseConfig`).

    Returns
    -------
    NoiseResult
        The curve table (schema ``allan_curve``) with its units and metadata, and the
        ``noise_terms`` YAML body.
    """
    import pandas as pd

    from sinscli.noise import curve as C
    from sinscli.noise.allan import m_grid
    from sinscli.noise.edf import ALPHAS, avar_interval, edf
    from sinscli.noise.report_body import axis_body, window_body
    from sinscli.noise.source import ChunkedImu
    from sinscli.noise.terms import identify
    from sinscli.noise.units import SI_RATE, sensor_config

    notes: list[str] = []
    rec = ChunkedImu(path)
    channels = _channels(rec, cfg, notes)
    how, stretches = _stretches(rec, cfg, list(channels))
    if how == "whole":
        notes += _motion_check(rec, cfg, list(channels))
    h = rec.h
    longest = max(s.rows for s in stretches)
    m_max = int(cfg.tau_max_s / h) if cfg.tau_max_s is not None else None
    ms = m_grid(longest, cfg.per_octave, 1, m_max, cfg.resolution)
    if len(ms) < 2:
        raise SinsError(f"{path}: {longest} samples in the longest stretch; at least 5 are "
                        "needed for two averaging times")
    avar, counts = allan_pass(rec, channels, stretches, ms, cfg.resolution)
    tau = ms * h
    full_terms = sum(np.maximum(s.rows + 1 - 2 * ms, 0) for s in stretches)
    edfs = {a: sum(edf(s.rows + 1, ms, a) for s in stretches) for a in ALPHAS}
    fit_max = cfg.fit_max_fraction * longest * h
    keep = counts.max(axis=0) > 0
    data = {"tau": tau[keep], "m": ms[keep].astype(np.int64),
            "terms": counts.max(axis=0)[keep].astype(np.int64)}
    units = {"tau": "s", "m": "-", "terms": "-"}
    identified: dict[str, dict] = {}
    body_axes: dict[str, dict] = {}
    for i, col in enumerate(channels):
        sensor, axis = col.split("_")
        try:
            with np.errstate(invalid="ignore", divide="ignore"):
                ident = identify(tau, avar[i], edfs, ms, h, n_terms=full_terms,
                                 terms=cfg.terms, confidence=cfg.confidence,
                                 fit_min_tau=cfg.fit_min_tau_s, fit_max_tau=fit_max)
        except (ValueError, np.linalg.LinAlgError) as exc:
            if str(exc).startswith("fewer than two"):          # ours, already plain
                raise SinsError(f"{path}: {col}: {exc}") from None
            adev = np.sqrt(avar[i][np.isfinite(avar[i])])
            span = (f"Allan deviation {adev.min():.3g} to {adev.max():.3g} "
                    f"{SI_RATE[sensor]} over τ {tau[0]:g}–{tau[-1]:g} s" if adev.size
                    else "no Allan deviation point")
            raise SinsError(f"{path}: {col}: no noise model fits its curve ({span}): is the "
                            "stretch static, with sensor noise? A smooth motion or a "
                            "noise-free simulation has no noise terms (choose a static "
                            "stretch with <<window>>, <<section>> or <<detect>>)") from None
        names = list(ident.coef)
        cvec = np.array([ident.coef[n] for n in names])
        phi = np.column_stack([TERMS[n][0](tau) for n in names])
        model = phi @ cvec
        share = phi * cvec / np.where(model > 0, model, np.inf)[:, None]
        alpha = np.array([TERMS[names[k]][1] for k in np.argmax(share, axis=1)])
        nu = np.select([alpha == a for a in (2, 0, -1)], [edfs[2], edfs[0], edfs[-1]], edfs[-2])
        lo, hi = avar_interval(avar[i], nu, cfg.confidence)
        fitted = np.where(ident.used, np.sqrt(np.maximum(model, 0.0)), np.nan)
        rate = SI_RATE[sensor]
        for stem, values, unit in (("adev", np.sqrt(avar[i]), rate), ("adev_lo", np.sqrt(lo), rate),
                                   ("adev_hi", np.sqrt(hi), rate), ("model", fitted, rate),
                                   ("edf", nu, "-")):
            data[C.column(stem, col)] = values[keep]
            units[C.column(stem, col)] = unit
        left = _left_out(ident, stretches, h)
        ax = axis_body(sensor, ident, tau, np.sqrt(avar[i]), np.sqrt(lo), np.sqrt(hi), model,
                       left)
        notes += [f"{col}: {name} left out: it shows on the curve only from τ = "
                  f"{_round(info['tau_s'])} s, where the record holds {info['clusters']} "
                  f"independent clusters (at least {MIN_CLUSTERS} are needed for a 25 % "
                  f"Allan deviation error); a record of {_round(info['record_needed_s'])} s "
                  "or more is needed" for name, info in left.items()]
        body_axes.setdefault(sensor, {})[axis] = ax["terms"]
        if ident.p_value < 1e-3:
            notes.append(f"{col}: the fitted terms do not describe the curve (chi2 "
                         f"{ident.chi2:.3g} on {ident.dof} degrees of freedom, p = "
                         f"{ident.p_value:.2g}): read them with care, or narrow the fitted "
                         "τ range (fit_min_tau_s, fit_max_fraction)")
        identified.setdefault(sensor, {})[axis] = ax["si"]
        notes += [f"{col}: {n}" for n in ident.notes]
    curve = pd.DataFrame(data)
    win = window_body(how, stretches, h)
    grid = {"per_octave": cfg.per_octave, "resolution": cfg.resolution, "points": int(keep.sum()),
            "tau_min_s": _round(float(tau[keep][0]), 6), "tau_max_s": _round(float(tau[keep][-1]), 6),
            "fit_min_tau_s": cfg.fit_min_tau_s, "fit_max_tau_s": _round(fit_max, 6)}
    meta = {"source": str(path), "sample_interval_s": h, "confidence": cfg.confidence,
            "per_octave": cfg.per_octave, "resolution": cfg.resolution,
            "stretches_s": win["stretches_s"], "config": to_dict(cfg),
            **{k: rec.meta[k] for k in ("gyro_kind", "accel_kind") if k in rec.meta}}
    body = {"record": str(path), "sample_interval_s": h, "confidence": cfg.confidence,
            "window": win, "tau_grid": grid, **body_axes,
            "sensor_config": sensor_config(identified), "config": to_dict(cfg)}
    if notes:
        body["notes"] = notes
    return NoiseResult(curve, units, meta, body)

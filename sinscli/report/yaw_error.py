"""The yaw error of one integrated attitude record under coning (thesis Fig. 4 and its
second reading): plot, harmonic-robust drift, and the thesis's error level compared.
"""

from __future__ import annotations

import math

import numpy as np

from sinscli.drift.measure import drift_slope
from sinscli.drift.models import drift_rad_s
from sinscli.errors import ArtefactError, SinsError
from sinscli.report import thesis
from sinscli.report.compare import magnitude_vs_range
from sinscli.report.format import RAD2ARCSEC, RADS2DEGH, canonical, degrees, fmt
from sinscli.report.plotting import new_figure
from sinscli.report.registry import Output, Sources

#: harmonics of the motion taken out with the drift line (as the sweeps measure it)
HARMONICS = 3


def _motion(cfg: dict | None) -> dict:
    """The motion config of the attitude record's source IMU record ({} if not recorded)."""
    return (((cfg or {}).get("source_config") or {}).get("motion") or {}) if cfg else {}


def yaw_error_figure(src: Sources, title: str) -> Output:
    """Figure and measured lines of the attitude input ``attitude`` (with the optional
    coning sweep ``sweep`` as a cross-check when the item declares one).

    The drift is :func:`sinscli.drift.measure.drift_slope` over whole periods of the
    motion (period 2π/ω, ω from the source IMU record's config), with the first
    :data:`HARMONICS` harmonics removed; without a recorded ω a plain line is fitted and
    a note says so.
    """
    tab = src.table("attitude")
    df, meta = tab.data, tab.meta
    where = src.path("attitude")
    if "err_yaw" not in df.columns:
        raise ArtefactError(f"{where}: no column 'err_yaw' (the record had no truth)")
    t = df["t"].to_numpy(float)
    ey = df["err_yaw"].to_numpy(float)
    cfg = src.config("attitude")
    motion = _motion(cfg)
    notes = []
    try:
        omega = float(motion["omega"])
        period = 2 * math.pi / omega
    except (KeyError, TypeError, ValueError, ZeroDivisionError):
        period = None
        notes.append("no motion ω recorded in the source IMU record's config: the drift is a "
                     "plain least-squares line (periodic error not removed)")
    try:
        slope, stderr = drift_slope(t, ey, period, harmonics=HARMONICS)
    except SinsError as exc:
        raise ArtefactError(f"{where}: {exc}") from None
    fit_text = (f"line + {HARMONICS} harmonics of ω over whole periods" if period else
                "least-squares line")

    fig = new_figure(7.6, 5.2)
    ax, ax2 = fig.subplots(2, 1, sharex=True, height_ratios=[2.2, 1])
    ax.plot(t, ey, color="#1f77b4", lw=1.2, label="yaw error ψ̂ − ψ")
    # the fit removes the mean and the harmonics; the trend is drawn through the mean
    ax.plot(t, slope * (t - t.mean()) + ey.mean(), color="k", ls="--", lw=0.9,
            label=f"drift {fmt(slope, 3)} rad/s = {fmt(slope * RADS2DEGH, 3)} °/h"
                  + (f" (line + {HARMONICS} harmonics)" if period else " (line)"))
    ax.set_ylabel("yaw error [rad]")
    ax.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", fontsize=8.5, framealpha=0.92)
    sec = ax.secondary_yaxis("right", functions=(lambda r: r * RAD2ARCSEC, lambda a: a / RAD2ARCSEC))
    sec.set_ylabel("yaw error [arcsec]")
    for col, c in (("err_pitch", "#2ca02c"), ("err_roll", "#d62728")):
        if col in df.columns:
            ax2.plot(t, df[col].to_numpy(float), color=c, lw=0.9,
                     label=f"{col.split('_')[1]} error")
    ax2.set_ylabel("error [rad]")
    ax2.set_xlabel("time t [s]")
    ax2.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
    ax2.grid(True, alpha=0.3)
    ax2.legend(loc="upper right", fontsize=8, ncol=2, bbox_to_anchor=(1.0, 1.3), frameon=False)
    method = meta.get("method", "?")
    # a figure title keeps clear of the axis' offset text (1e-3) in the top left corner
    fig.suptitle(f"{title} — {method}, step {fmt(meta.get('update_interval_s'), 3)} s: "
                 "attitude error under coning", fontsize=11)
    if motion:
        try:
            box = (f"θ_m = {motion['theta_m']:.3g} rad, φ_m = {motion['phi_m']:.3g} rad\n"
                   f"ω = {motion['omega']:.3g} rad/s, ε = {degrees(motion['epsilon'])}\n"
                   f"gyro samples every {cfg['source_config']['sample_interval']:.3g} s")
            ax.text(0.98, 0.04, box, transform=ax.transAxes, ha="right", va="bottom", fontsize=8.5,
                    bbox={"boxstyle": "round", "fc": "white", "ec": "0.7"})
        except (KeyError, TypeError, ValueError):
            pass

    measured = [f"yaw error at t = {fmt(t[-1], 4)} s: {fmt(ey[-1], 3)} rad "
                f"({fmt(ey[-1] * RAD2ARCSEC, 3)} arcsec); max |error| {fmt(np.max(np.abs(ey)), 3)} rad",
                f"yaw drift ({fit_text}): {fmt(slope, 4)} ± {fmt(stderr, 2)} rad/s = "
                f"{fmt(slope * RADS2DEGH, 4)} °/h"]
    at = thesis.FIG4_AT_S
    if t[0] <= at <= t[-1] * (1 + 1e-9):
        i = int(np.argmin(np.abs(t - at)))
        lo, hi = thesis.FIG4_YAW_ERROR_RAD
        measured.append(magnitude_vs_range(f"error level at t = {fmt(t[i], 4)} s", ey[i], lo, hi,
                                           "rad"))
    else:
        notes.append(f"the record ends at {fmt(t[-1], 4)} s: the thesis's error at "
                     f"{at:g} s is not compared")
    if "sweep" in src.item.inputs and src.has("sweep") and motion:
        measured += _crosscheck(src, cfg, motion, slope)
    caption = ("Top: yaw error (computed − true) of the integrated attitude with its drift "
               f"({fit_text}, as the coning sweeps measure it); right axis in arcsec. Bottom: "
               "pitch and roll errors for context. Step = update interval of the method "
               "(metadata update_interval_s); gyro sample interval from the IMU record's config.")
    return Output(figure=fig, measured=measured, caption=caption, config=cfg, notes=notes)


def _crosscheck(src: Sources, cfg: dict, motion: dict, slope: float) -> list[str]:
    """The drift predicted by the coning sweep for the same method, amplitude and phase at
    this record's μ = ω h, beside the drift measured here."""
    try:
        h = float(cfg["source_config"]["sample_interval"])
        w = float(motion["omega"])
        a, b = float(motion["theta_m"]), float(motion["phi_m"])
        eps = float(motion["epsilon"])
        method = canonical(src.table("attitude").meta.get("method", ""))
    except (KeyError, TypeError, ValueError):
        return []
    df = src.table("sweep").data
    g = df[(df["method"] == method) & np.isclose(df["amplitude"], a)
           & np.isclose(df["epsilon"], eps)].sort_values("mu")
    mu = w * h
    if not math.isclose(a, b) or len(g) < 2 or not (g["mu"].min() <= mu <= g["mu"].max()):
        return []
    delta = float(np.exp(np.interp(np.log(mu), np.log(g["mu"]), np.log(np.abs(g["delta"])))))
    pred = float(drift_rad_s(delta, a, b, w))
    return [f"cross-check with {src.path('sweep').parent.name}/{src.path('sweep').name} "
            f"({method}, μ = ω·h = {fmt(mu, 3)}): |δ| = {fmt(delta, 4)} → |drift| = "
            f"{fmt(pred, 4)} rad/s vs {fmt(abs(slope), 4)} here"]

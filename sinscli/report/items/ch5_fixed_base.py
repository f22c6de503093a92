"""Chapter 5, fixed base: the attitude of the simulated Arsenal-class IMU at rest, integrated
by SAKS3h4 from its alignment, relative to inertial space (it turns with the Earth) and to
the geographic frame (it stays within the sensor errors)."""

from __future__ import annotations

import math

import numpy as np

from sinscli.report.compare import verdict
from sinscli.report.format import fmt
from sinscli.report.plotting import new_figure
from sinscli.report.registry import Output, Sources, figure, parquet
from sinscli.report.thesis import CH5_FIXED_BASE_ARCSEC

ARCSEC = 180.0 / math.pi * 3600.0
DEGH = 180.0 / math.pi * 3600.0
CLAIM = ("Chapter 5, fixed base: integrated without the Earth-rate term, the attitude drifts "
         "as the local projections of the Earth's rotation predict; with the term (relative "
         "to the geographic frame) it stays put — the thesis reports "
         f"{CH5_FIXED_BASE_ARCSEC:g}″ over 100 s.")


@figure("ch5_fixed_base_attitude", order=91,
        title="Chapter 5 — fixed base: attitude error relative to inertial space and to the "
              "geographic frame",
        claim=CLAIM,
        geographic=parquet("ch5/fixed_base.attitude.parquet", "attitude", method="SAKS3h4"),
        inertial=parquet("ch5/fixed_base.attitude_inertial.parquet", "attitude",
                         method="SAKS3h4"),
        imu=parquet("ch5/fixed_base.parquet", "imu"))
def ch5_fixed_base_attitude(src: Sources) -> Output:
    from sinscli.report.chapter5 import earth_rate_drift, error_rotvec, static_change

    geo, ine, imu = src.table("geographic"), src.table("inertial"), src.table("imu")
    lat = float(imu.meta["latitude_rad"])
    drift = earth_rate_drift(ine, imu, lat)
    slope, w = drift["slope_rad_s"], drift["earth_rate_rad_s"]
    t_end = float(geo.data["t"].iloc[-1])
    change = static_change(geo.data, 60.0, t_end)
    fig = new_figure(7.6, 6.0)
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    t = ine.data["t"].to_numpy(float)
    rv = error_rotvec(ine, imu)
    for i, (name, colour) in enumerate((("east", "#2ca02c"), ("north", "#1f77b4"),
                                        ("up", "#d62728"))):
        ax1.plot(t, np.degrees(rv[:, i]), color=colour, lw=1.2, label=f"error about {name}")
        ax1.plot(t, np.degrees(w[i] * t), color=colour, ls="--", lw=0.8)
    ax1.set_ylabel("error rotation [°]")
    ax1.set_title("relative to inertial space (no Earth-rate term); dashed: Ω_E projections · t",
                  fontsize=9.5)
    ax1.legend(fontsize=8, loc="upper left")
    ax1.grid(True, alpha=0.3)
    tg = geo.data["t"].to_numpy(float)
    for col, colour in (("err_yaw", "#1f77b4"), ("err_pitch", "#2ca02c"), ("err_roll", "#d62728")):
        ax2.plot(tg, geo.data[col].to_numpy(float) * ARCSEC, color=colour, lw=1.0,
                 label=col.replace("err_", "") + " error")
    ax2.axvspan(0, 60, color="0.9", zorder=0, label="alignment window")
    ax2.set_ylabel("error [arcsec]")
    ax2.set_xlabel("time t [s]")
    ax2.set_title("relative to the geographic frame (Earth rate removed), from the alignment",
                  fontsize=9.5)
    ax2.legend(fontsize=8, ncol=2, loc="upper right")
    ax2.grid(True, alpha=0.3)
    fig.suptitle("Chapter 5 — fixed base, SAKS3h4, latitude "
                 f"{fmt(math.degrees(lat), 4)}° N", fontsize=11)
    ok_w = bool(np.all(np.abs(slope[1:] / w[1:] - 1) < 0.01))
    excursion = change["max_angle"] * ARCSEC
    measured = [
        f"no Earth-rate term: error drifts at north {fmt(slope[1] * DEGH, 4)} °/h, up "
        f"{fmt(slope[2] * DEGH, 4)} °/h, east {fmt(slope[0] * DEGH, 3)} °/h; the Earth-rate "
        f"projections Ω cos L = {fmt(w[1] * DEGH, 4)} °/h, Ω sin L = {fmt(w[2] * DEGH, 4)} °/h, "
        f"0 — {verdict(ok_w)} (within 1 %)",
        f"with the Earth-rate term: largest attitude excursion over the {fmt(t_end - 60, 3)} s "
        f"after the alignment {fmt(excursion, 3)}″ (yaw {fmt(change['max_yaw_change'] * ARCSEC, 3)}″, "
        f"pitch {fmt(change['max_pitch_change'] * ARCSEC, 3)}″, roll "
        f"{fmt(change['max_roll_change'] * ARCSEC, 3)}″) vs the thesis's "
        f"{CH5_FIXED_BASE_ARCSEC}″ over 100 s — within the sensor errors: "
        f"{verdict(excursion < CH5_FIXED_BASE_ARCSEC)}",
        f"error against the truth at the end: {fmt(geo.data['err_angle'].iloc[-1] * ARCSEC, 3)}″ "
        "(mostly the alignment's heading error)"]
    caption = ("A simulated stand session (configs/thesis/ch5_fixed_base.yaml, seed 1: residual "
               "RL-28/AKS-05 errors after calibration), aligned on its first 60 s, then "
               "integrated by SAKS3h4 from the alignment. Top: rotation vector of the error "
               "C T⁻¹ (reference axes) without the Earth-rate term, beside the closed form "
               "Ω_E t. Bottom: Euler–Krylov errors against the exact truth with the term.")
    return Output(figure=fig, measured=measured, caption=caption,
                  config=imu.meta.get("config"))

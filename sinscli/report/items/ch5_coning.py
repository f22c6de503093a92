"""Chapter 5, coning on the stand: 1° at 2 Hz with a 90° phase shift after 60 s at rest,
integrated by SAKS3h4 from the alignment relative to the geographic frame."""

from __future__ import annotations

import math

import numpy as np

from sinscli.report.compare import verdict
from sinscli.report.format import as_printed, fmt, fmt_short
from sinscli.report.plotting import new_figure
from sinscli.report.registry import Output, Sources, figure, parquet
from sinscli.report.thesis import CH5_CONING_AMPLITUDES_DEG, CH5_CONING_DRIFT_RAD

ARCSEC = 180.0 / math.pi * 3600.0
CLAIM = ("Chapter 5, coning of 1° at 2 Hz with ε = 90°: yaw and roll oscillation amplitudes "
         f"of {CH5_CONING_AMPLITUDES_DEG[0]:.4f}° and {CH5_CONING_AMPLITUDES_DEG[1]:.4f}°; "
         f"the drift model (13) predicts, {as_printed(CH5_CONING_DRIFT_RAD)} rad, is far below "
         "the alignment and gyro errors, so no algorithmic drift is visible.")


@figure("ch5_coning_attitude", order=93,
        title="Chapter 5 — coning 1° / 2 Hz: attitude and error",
        claim=CLAIM,
        attitude=parquet("ch5/coning.attitude.parquet", "attitude", method="SAKS3h4"),
        imu=parquet("ch5/coning.parquet", "imu"))
def ch5_coning_attitude(src: Sources) -> Output:
    from sinscli.report.chapter5 import coning_figures

    att, imu = src.table("attitude"), src.table("imu")
    seg = [s for s in imu.meta["stand_session"]["segments"] if s["kind"] == "coning"][0]
    t0, t1 = float(seg["t_start_s"]), float(seg["t_end_s"])
    omega = next(float(s["omega"]) for s in imu.meta["config"]["segments"] if s["kind"] == "coning")
    f = coning_figures(att, imu, t0, t1, omega, att.meta["method"])
    t = att.data["t"].to_numpy(float)
    fig = new_figure(7.6, 5.8)
    ax1, ax2 = fig.subplots(2, 1)
    window = (t >= t0) & (t <= t0 + 2.0)
    for name, colour in (("yaw", "#1f77b4"), ("pitch", "#2ca02c"), ("roll", "#d62728")):
        v = np.degrees(att.data[name].to_numpy(float)[window])
        ax1.plot(t[window], v - v.mean(), color=colour, lw=1.1, label=f"{name} − mean")
    ax1.set_ylabel("angle − mean [°]")
    ax1.set_xlabel("time t [s] (first 2 s of the coning)")
    ax1.legend(fontsize=8, ncol=3, loc="upper right")
    ax1.grid(True, alpha=0.3)
    sel = (t >= t0 - 5) & (t <= t1)
    for col, colour in (("err_yaw", "#1f77b4"), ("err_pitch", "#2ca02c"), ("err_roll", "#d62728")):
        ax2.plot(t[sel], att.data[col].to_numpy(float)[sel] * ARCSEC, color=colour, lw=0.8,
                 label=col.replace("err_", "") + " error")
    ax2.axvline(t0, color="k", ls=":", lw=0.8)
    ax2.set_ylabel("error [arcsec]")
    ax2.set_xlabel("time t [s]")
    ax2.legend(fontsize=8, ncol=3, loc="upper left")
    ax2.grid(True, alpha=0.3)
    fig.suptitle("Chapter 5 — coning 1° at 2 Hz, ε = 90° (SAKS3h4, 1 kHz)", fontsize=11)
    amp = {k: (math.degrees(f[k]["computed"]), math.degrees(f[k]["true"]))
           for k in ("yaw", "pitch", "roll")}
    dur = f["duration_s"]
    noise = abs(f["trend"]) + 2 * f["trend_se"]
    measured = [
        "amplitudes at 2 Hz (computed / true): " + ", ".join(
            f"{k} {amp[k][0]:.4f}° / {amp[k][1]:.4f}°" for k in ("yaw", "pitch", "roll"))
        + f"; the thesis's {CH5_CONING_AMPLITUDES_DEG[0]}° (yaw) and "
          f"{CH5_CONING_AMPLITUDES_DEG[1]}° (roll) — its stand's, ours 1° as configured: "
          "the oscillating angles here are pitch and roll (the coning's axes)",
        f"algorithmic drift by the closed-form law (μ = ω h = {fmt(f['mu'], 3)}): "
        f"{fmt_short(f['law_drift_rad_s'], 3)} rad/s, {fmt_short(f['law_drift_rad_s'] * dur, 3)} "
        f"rad over {fmt(dur, 3)} s (the thesis's model (13): {as_printed(CH5_CONING_DRIFT_RAD)} rad)",
        f"yaw-error trend over the coning: {fmt_short(f['trend'], 3)} ± "
        f"{fmt_short(f['trend_se'], 2)} rad/s (white-noise s.e.; the gyros' angle random walk "
        "makes it wander more) — the law's drift is "
        f"{fmt_short(abs(f['law_drift_rad_s']) / noise, 2)} of it: no visible algorithmic drift: "
        f"{verdict(abs(f['law_drift_rad_s']) < 1e-2 * noise)}"]
    caption = ("A simulated stand session (configs/thesis/ch5_coning.yaml, seed 1): 60 s at rest "
               "(the alignment window), then 20 s of the thesis's coning, integrated by SAKS3h4 "
               "from the alignment with the Earth-rate term. Top: the Euler–Krylov angles over "
               "the first 2 s of coning. Bottom: their errors against the exact truth. "
               "Amplitudes are least-squares fits of a sinusoid at 2 Hz (plus mean and trend).")
    return Output(figure=fig, measured=measured, caption=caption, config=imu.meta.get("config"))

"""Chapter 5, constant rotation: 1 s at 89.967 °/s about each IMU axis after 60 s at rest,
integrated by SAKS3h4 from the alignment relative to the geographic frame."""

from __future__ import annotations

import math

import numpy as np

from sinscli.report.compare import verdict
from sinscli.report.format import fmt
from sinscli.report.plotting import new_figure
from sinscli.report.registry import Output, Sources, figure, parquet
from sinscli.report.thesis import CH5_ROTATION_DEG, CH5_ROTATION_RATE_DEG_S

ARCSEC = 180.0 / math.pi * 3600.0
CLAIM = (f"Chapter 5, constant rotation: about z at a measured {CH5_ROTATION_RATE_DEG_S:g} °/s "
         f"the stand turned {CH5_ROTATION_DEG[0]:g}° in 1 s and the system showed "
         f"{CH5_ROTATION_DEG[1]:g}° ({CH5_ROTATION_DEG[0] - CH5_ROTATION_DEG[1]:.3f}° error).")
AXES = "xyz"


@figure("ch5_rotation_attitude", order=92,
        title=f"Chapter 5 — 1 s rotations at {CH5_ROTATION_RATE_DEG_S:g} °/s: angle turned and error",
        claim=CLAIM,
        **{f"attitude_{a}": parquet(f"ch5/rotation_{a}.attitude.parquet", "attitude",
                                    method="SAKS3h4") for a in AXES},
        **{f"imu_{a}": parquet(f"ch5/rotation_{a}.parquet", "imu") for a in AXES})
def ch5_rotation_attitude(src: Sources) -> Output:
    from sinscli.report.attitude_figures import dcms
    from sinscli.report.chapter5 import rotation_turn
    from sinscli.pipeline.mounting import angle_between

    fig = new_figure(7.6, 5.6)
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    colours = dict(zip(AXES, ("#d62728", "#2ca02c", "#1f77b4")))
    measured, worst = [], 0.0
    for a in AXES:
        att, imu = src.table(f"attitude_{a}"), src.table(f"imu_{a}")
        r = rotation_turn(att, imu, 60.0, 61.0)
        t = att.data["t"].to_numpy(float)
        c = dcms(att.data)
        i0 = int(np.searchsorted(t, 60.0 - 1e-9))
        sel = (t >= 59.5) & (t <= 62.0)
        turned = np.degrees(angle_between(np.broadcast_to(c[i0], c[sel].shape), c[sel]))
        ax1.plot(t[sel], turned, color=colours[a], lw=1.2, label=f"about {a}")
        ax2.plot(t[sel], att.data["err_angle"].to_numpy(float)[sel] * ARCSEC, color=colours[a],
                 lw=1.0, label=f"about {a}")
        err = math.degrees(r["turned"] - r["true"])
        worst = max(worst, abs(err), math.degrees(r["relative_error"]))
        measured.append(f"about {a}: turned {math.degrees(r['turned']):.6f}° between "
                        f"{fmt(r['t0'], 5)} and {fmt(r['t1'], 5)} s, truth "
                        f"{math.degrees(r['true']):.6f}° (error {err:+.6f}°; the relative "
                        f"rotation's error {math.degrees(r['relative_error']):.6f}°)")
    thesis_err = CH5_ROTATION_DEG[0] - CH5_ROTATION_DEG[1]
    measured.append(f"largest error {worst:.2g}° vs the thesis's {thesis_err:.3f}° "
                    f"({CH5_ROTATION_DEG[1]}° shown for {CH5_ROTATION_DEG[0]}°) — "
                    f"within 0.001° of the truth: {verdict(worst < 1e-3)}")
    ax1.axhline(CH5_ROTATION_DEG[0], color="k", ls=":", lw=0.8)
    ax1.set_ylabel("angle turned since 60 s [°]")
    ax1.legend(fontsize=8, loc="lower right")
    ax1.grid(True, alpha=0.3)
    ax2.set_ylabel("attitude error [arcsec]")
    ax2.set_xlabel("time t [s]")
    ax2.grid(True, alpha=0.3)
    fig.suptitle(f"Chapter 5 — 1 s rotation at {CH5_ROTATION_RATE_DEG_S:g} °/s about each axis "
                 "(SAKS3h4, 1 kHz)",
                 fontsize=11)
    caption = ("Simulated stand sessions (configs/thesis/ch5_rotation_{x,y,z}.yaml, seed 1) "
               "aligned on their first 60 s and integrated by SAKS3h4 from the alignment with "
               "the Earth-rate term. Top: rotation angle of the attitude relative to its value "
               "at 60 s. Bottom: rotation angle between computed and true attitude (the "
               "constant part is the alignment's error). The turned angle is compared between "
               "the update instants at 60 s and the first at or after 61 s (at rest).")
    return Output(figure=fig, measured=measured, caption=caption,
                  config=src.table("imu_z").meta.get("config"))

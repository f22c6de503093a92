"""The real hand-held VQF recording (configs/real): leveled on its initial rest, its gyro
bias taken there, integrated, and its vertical on the final rest compared with the
accelerometers'."""

from __future__ import annotations

import math

from sinscli.report.format import fmt
from sinscli.report.plotting import new_figure
from sinscli.report.registry import Output, Sources, figure, parquet, yaml_artefact

#: the real-signal check: the final rest starts at about 42 s, the vertical within 2° there
REST_FROM_S = 42.0
TARGET_DEG = 2.0
CLAIM = ("Real signals (our check, not a thesis figure): the hand-held VQF record "
         "aligned by leveling on its static start, its gyro bias taken there and integrated: "
         f"on the final rest (from {REST_FROM_S:g} s) the vertical the attitude predicts is "
         f"within {TARGET_DEG:g}° of the accelerometers' (about 9° without the bias removed).")


@figure("real_vqf_attitude", order=96,
        title="Real VQF recording — attitude from the leveled start, with and without the bias",
        claim=CLAIM,
        attitude=parquet("ch5/real/vqf.attitude.parquet", "attitude", method="SAKS3h4"),
        no_bias=parquet("ch5/real/vqf.attitude_no_bias.parquet", "attitude", method="SAKS3h4"),
        imu=parquet("ch5/real/vqf.parquet", "imu"),
        alignment=yaml_artefact("ch5/real/vqf.alignment.yaml", "alignment"))
def real_vqf_attitude(src: Sources) -> Output:
    import numpy as np

    from sinscli.report.chapter5 import rest_vertical_error, vertical_errors

    att, raw, imu = src.table("attitude"), src.table("no_bias"), src.table("imu")
    al = src.yaml("alignment")
    fig = new_figure(7.6, 6.0)
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    t = att.data["t"].to_numpy(float)
    for name, colour in (("yaw", "#1f77b4"), ("pitch", "#2ca02c"), ("roll", "#d62728")):
        ax1.plot(t, np.degrees(np.unwrap(att.data[name].to_numpy(float))), color=colour, lw=1.0,
                 label=name)
    ax1.set_ylabel("Euler–Krylov angle [°]")
    ax1.legend(fontsize=8, ncol=3, loc="upper left")
    ax1.grid(True, alpha=0.3)
    ax1.set_title("with the alignment's gyro bias removed (yaw from an unknown heading: 0)",
                  fontsize=9.5)
    errs = {}
    for table, label, colour in ((att, "bias removed", "#1f77b4"), (raw, "bias left in", "#ff7f0e")):
        tv, ang = vertical_errors(table, imu)
        ax2.plot(tv, np.degrees(ang), color=colour, lw=0.8, label=label)
        errs[label] = math.degrees(rest_vertical_error(table, imu, REST_FROM_S))
    w = al["window"]
    for ax in (ax1, ax2):
        ax.axvspan(w["t_start_s"], w["t_end_s"], color="0.9", zorder=0)
        ax.axvspan(REST_FROM_S, t[-1], color="#e8f4e8", zorder=0)
    ax2.axhline(TARGET_DEG, color="k", ls=":", lw=0.8)
    ax2.set_ylabel("vertical vs accelerometers [°]")
    ax2.set_xlabel("time t [s] (grey: alignment window; green: final rest)")
    ax2.set_ylim(0, min(30.0, ax2.get_ylim()[1]))
    ax2.legend(fontsize=8, loc="upper left")
    ax2.grid(True, alpha=0.3)
    fig.suptitle("Real VQF recording — SAKS3h4 on rate gyros (cubic rule), 285.7 Hz", fontsize=11)
    ok = errs["bias removed"] < TARGET_DEG
    bias = np.degrees(np.asarray(al["gyro_bias_rad_s"], float))
    measured = [
        f"vertical on the final rest (from {REST_FROM_S:g} s) against the accelerometers': "
        f"{errs['bias removed']:.3f}° with the alignment's bias removed, "
        f"{errs['bias left in']:.3f}° without (issue: about 9°) — within {TARGET_DEG:g}°: "
        f"{'met' if ok else 'MISSED'}",
        f"alignment: leveling on {fmt(w['t_start_s'], 3)}–{fmt(w['t_end_s'], 4)} s "
        f"({w['found']}), heading {al['heading']}; gyro bias there "
        f"[{', '.join(f'{v:.4f}' for v in bias)}] °/s"]
    caption = ("configs/real/vqf_imu_data.npz imported through configs/real/vqf_mapping.yaml, "
               "aligned by `sinscli align --heading unknown` (the rest it starts with, found by "
               "the static detector), integrated by SAKS3h4 relative to inertial space (a MEMS "
               "gyro cannot see the Earth's rate) from the leveled attitude. Bottom: at each "
               "update the angle between the predicted vertical Cᵀ up and the accelerometers' "
               "f/|f| (meaningful at rest only: grey and green bands). The final-rest figure "
               "compares the two averaged over the rest.")
    return Output(figure=fig, measured=measured, caption=caption, config=al.get("config"))

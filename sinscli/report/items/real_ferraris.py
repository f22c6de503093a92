"""The real Ferraris session (configs/real): each of its three hand turns integrated on its
own section, with the session's own calibration and without it."""

from __future__ import annotations

import math

import numpy as np

from sinscli.report.plotting import new_figure
from sinscli.report.registry import Output, Sources, figure, parquet

SECTIONS = ("x_rot", "y_rot", "z_rot")
#: the real-signal check's target: the attitudes at the two ends of a turn agree within this (deg)
TARGET_DEG = 2.0
CLAIM = ("Real signals (our check, not a thesis figure): each hand turn of the Ferraris "
         "session is one full turn, so calibrated with the session's own calibration the "
         f"attitudes at its two ends must agree within {TARGET_DEG:g}° (about 12° on the x turn "
         "without the calibration).")


@figure("real_ferraris_turns", order=95,
        title="Real Ferraris session — the three hand turns integrated, calibrated and not",
        claim=CLAIM,
        **{f"cal_{s}": parquet(f"ch5/real/ferraris_{s}.calibrated.parquet", "attitude",
                               method="SAKS3h4") for s in SECTIONS},
        **{f"raw_{s}": parquet(f"ch5/real/ferraris_{s}.uncalibrated.parquet", "attitude",
                               method="SAKS3h4") for s in SECTIONS})
def real_ferraris_turns(src: Sources) -> Output:
    from sinscli.attitude import orthonormalize, rotvec_from_dcm
    from sinscli.report.attitude_figures import dcms
    from sinscli.report.chapter5 import section_turn

    fig = new_figure(7.6, 6.0)
    axes = fig.subplots(len(SECTIONS), 1, sharex=False)
    measured, ok = [], True
    for ax, s in zip(axes, SECTIONS):
        for kind, style in (("cal", "-"), ("raw", "--")):
            att = src.table(f"{kind}_{s}")
            r = section_turn(att)
            c = orthonormalize(dcms(att.data))
            rv = rotvec_from_dcm(np.swapaxes(c[:-1], -1, -2) @ c[1:])
            cum = np.concatenate([[0.0], np.cumsum(rv @ np.asarray(r["axis"]))])
            t = att.data["t"].to_numpy(float)
            ax.plot(t - t[0], np.degrees(cum), ls=style, lw=1.2,
                    color="#1f77b4" if kind == "cal" else "#ff7f0e",
                    label=("calibrated" if kind == "cal" else "uncalibrated")
                    + f": {math.degrees(r['turn']):.2f}°, ends {math.degrees(r['ends']):.2f}° apart")
            if kind == "cal":
                ends = math.degrees(r["ends"])
                ok &= ends < TARGET_DEG
                line = (f"{s}: {math.degrees(r['turn']):.3f}° about body axis "
                        f"[{', '.join(f'{v:.3f}' for v in r['axis'])}], ends {ends:.3f}° apart "
                        "calibrated")
            else:
                line += (f"; uncalibrated {math.degrees(r['turn']):.3f}°, ends "
                         f"{math.degrees(r['ends']):.3f}° apart")
        measured.append(line)
        ax.axhline(360.0, color="k", ls=":", lw=0.8)
        ax.set_ylabel(f"{s} [°]")
        ax.legend(fontsize=7.5, loc="lower right")
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("time from the section's start [s]")
    measured.append(f"every turn's ends within {TARGET_DEG:g}° when calibrated: {'met' if ok else 'MISSED'} — "
                    "note the check is not independent: the Ferraris estimator fits the gyro "
                    "matrix to these very turns (one full turn each), so it tests the "
                    "integration and the calibration's application, not the calibration")
    meta = src.table("cal_x_rot").meta
    caption = ("configs/real/example_ferraris_session.csv (a hand-turned MEMS IMU, 102.4 Hz), "
               "imported and calibrated by `sinscli calibrate` (mk/calibration.mk), each turn "
               "section integrated alone by SAKS3h4 with the rate samples turned into "
               "increments by the cubic rule; initial attitude level (the turn's angle and the "
               "relative attitude of its ends do not depend on it). The angle accumulates the "
               "body rotation vectors of successive updates along the turn's mean axis "
               "(the turns are clockwise seen from above, so that axis is about −k). "
               f"Calibration {meta.get('calibration', {}).get('file')}.")
    return Output(figure=fig, measured=measured, caption=caption)

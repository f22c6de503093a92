"""Thesis Fig. 9: the yaw error of SAKS3h4 under the Fig. 9 coning, without and with
coning-drift compensation (`sinscli integrate --coning-compensation`)."""

from __future__ import annotations

import numpy as np

from sinscli.drift.measure import drift_slope
from sinscli.errors import ArtefactError
from sinscli.report import thesis
from sinscli.report.compare import verdict
from sinscli.report.format import fmt_factor
from sinscli.report.plotting import new_figure
from sinscli.report.registry import Output, Sources, figure, parquet


def _period(meta: dict):
    info = meta.get("coning_compensation")
    if not info or not info.get("estimates"):
        raise ArtefactError("no 'coning_compensation' metadata (integrate it with "
                            "--coning-compensation)")
    e = [x for x in info["estimates"] if x.get("drift_resolved")] or info["estimates"]
    return float(2 * np.pi / np.median([x["omega"] for x in e])), info, e


@figure("fig9_compensation", order=52,
        title="Thesis Fig. 9 — coning drift of SAKS3h4 without and with compensation",
        claim=thesis.FIG9_CLAIM,
        plain=parquet("fig9/attitude.parquet", "attitude", method="SAKS3h4"),
        compensated=parquet("fig9/attitude_compensated.parquet", "attitude", method="SAKS3h4"),
        model13=parquet("fig9/attitude_compensated_model13.parquet", "attitude",
                        required=False, method="SAKS3h4"))
def fig9_compensation(src: Sources) -> Output:
    a, c = src.table("plain"), src.table("compensated")
    for name, tab in (("plain", a), ("compensated", c)):
        if "err_yaw" not in tab.data.columns:
            raise ArtefactError(f"{src.path(name)}: no err_yaw column (integrate a record "
                                "with truth)")
    with src.about("compensated"):
        period, info, est = _period(c.meta)
    t = a.data["t"].to_numpy(float)
    ya, yc = a.data["err_yaw"].to_numpy(float), c.data["err_yaw"].to_numpy(float)
    tc = c.data["t"].to_numpy(float)
    da, sa = drift_slope(t, ya, period)
    dc, sc = drift_slope(tc, yc, period)
    red = abs(da / dc)
    m13 = None
    if src.has("model13"):
        t13 = src.table("model13")
        if "err_yaw" in t13.data.columns and t13.meta.get("coning_compensation"):
            tm = t13.data["t"].to_numpy(float)
            ym = t13.data["err_yaw"].to_numpy(float)
            m13 = (tm, ym, drift_slope(tm, ym, period)[0],
                   t13.meta["coning_compensation"].get("source"))
    fig = new_figure(7.8, 6.2)
    ax, ax2 = fig.subplots(2, 1, sharex=True, height_ratios=[1.6, 1])
    ax.plot(t, ya, color="#d62728", lw=0.9, label=f"without compensation: {da:.4g} rad/s")
    ax.plot(tc, yc, color="#1f77b4", lw=0.9, label=f"with compensation (law): {dc:.3g} rad/s")
    if m13 is not None:
        ax.plot(m13[0], m13[1], color="#2ca02c", lw=0.9,
                label=f"with compensation (model 13): {m13[2]:.3g} rad/s")
    ax.set_ylabel("yaw error  [rad]")
    ax.legend(loc="upper left", fontsize=8)
    ax.grid(True, alpha=0.3)
    ax2.plot(tc, yc, color="#1f77b4", lw=0.6)
    ax2.set_ylabel("with the law, zoomed  [rad]", fontsize=9)
    ax2.set_xlabel("t  [s]")
    ax2.grid(True, alpha=0.3)
    f = 1 / period
    eps = np.degrees(np.median([x["epsilon"] for x in est]))
    amp = np.degrees(np.median([x["theta_m"] for x in est])), \
        np.degrees(np.median([x["phi_m"] for x in est]))
    ax.set_title(f"Thesis Fig. 9 — {a.meta.get('method')}, estimated {f:.4g} Hz, "
                 f"θ_m {amp[0]:.4g}°, φ_m {amp[1]:.4g}°, ε {eps:.4g}°", fontsize=10)
    measured = [
        f"drift without compensation {da:.5g} rad/s (±{sa:.2g}), "
        f"{np.degrees(da) * 3600:.4g} °/h",
        f"drift with compensation {dc:.4g} rad/s (±{sc:.2g})",
        f"reduction {fmt_factor(red)}× (thesis: more than {thesis.FIG9_REDUCTION:g}×): "
        f"{verdict(bool(red > thesis.FIG9_REDUCTION))}",
        *([f"with model (13) ({m13[3]}): drift {m13[2]:.4g} rad/s, reduction "
           f"{fmt_factor(abs(da / m13[2]))}× (thesis: more than {thesis.FIG9_REDUCTION:g}×): "
           f"{verdict(bool(abs(da / m13[2]) > thesis.FIG9_REDUCTION))}"] if m13 else []),
        f"estimated over {info['windows']} window(s) of {info['window_s']} s: "
        f"{f:.6g} Hz, ε {eps:.5g}°, θ_m {amp[0]:.5g}°, φ_m {amp[1]:.5g}°; predicted drift "
        f"{info['drift_rad_s']['mean']:.5g} rad/s; {info['subtracted_rad']:.4g} rad subtracted",
    ]
    caption = ("Yaw error against exact truth (the true yaw is 0) of the record integrated "
               "twice: as is, and with the coning estimated from its own gyro increments "
               "over sliding windows and the method's predicted drift "
               f"({info['source']}) subtracted at every step about the estimated cone axis. "
               "Drifts are harmonic-robust least-squares slopes over whole periods.")
    return Output(figure=fig, measured=measured, caption=caption,
                  config={"compensation": {k: info[k] for k in ("source", "window_s", "hop_s")}})

"""Phase study (thesis §4): |δ| against the phase shift ε, methods of odd and even order.

One panel per amplitude and μ in the sweep.
"""

from __future__ import annotations

import numpy as np

from sinscli.report import thesis
from sinscli.report.compare import count_verdict
from sinscli.report.format import colours, fmt, label, method, short
from sinscli.report.plotting import new_figure, panels, sign_legend_handles, signed_scatter
from sinscli.report.registry import Output, Sources, figure, parquet
from sinscli.report.sweeps import facet_label, facets, fit_floor, resolved_rows

#: a peak counts as "at" the claimed angle within this many degrees (grid spacing is 15°)
PEAK_TOL_DEG = 0.5


def _order(name: str) -> int | None:
    # not every registered method has an order (e.g. records of another sinscli version)
    return getattr(method(name), "order", None)


@figure("phase_delta_vs_epsilon", order=40,
        title="Phase study — |δ| against the phase shift ε (thesis §4)",
        claim=thesis.PHASE_CLAIM,
        sweep=parquet("phase/sweep.parquet", "coning_sweep"))
def phase_delta_vs_epsilon(src: Sources) -> Output:
    tab = src.table("sweep")
    df = tab.data
    floor = fit_floor(tab.meta.get("config"))
    methods = list(dict.fromkeys(df["method"]))
    col = colours(methods)
    with src.about("sweep"):
        groups = facets(df, ("mu", "amplitude"))
    fig = new_figure(7.6 if len(groups) == 1 else 5.2 * len(groups), 5.0)
    measured = []
    for ax, (key, g) in zip(panels(fig, len(groups)), groups):
        prefix = f"{facet_label(key)}: " if len(groups) > 1 else ""
        measured += [prefix + m for m in _panel(ax, g, methods, col, floor)]
        title = "Phase study — drift vs phase shift"
        ax.set_title(f"{title} ({facet_label(key)})" if len(groups) == 1 else facet_label(key),
                     fontsize=11 if len(groups) == 1 else 10)
    if len(groups) > 1:
        fig.suptitle("Phase study — drift vs phase shift", fontsize=11)
    names = "; ".join(f"{label(m)}, order {_order(m) or '?'}" for m in methods)
    caption = (f"|δ| against ε for {names}; filled δ > 0, open δ < 0. The peak of each curve "
               "is listed below." + (" One panel per μ and amplitude of the sweep."
                                     if len(groups) > 1 else ""))
    return Output(figure=fig, measured=measured, caption=caption, config=tab.meta.get("config"))


def _panel(ax, df, methods, col, floor) -> list[str]:
    measured, verdicts = [], []
    for m in methods:
        g = df[df["method"] == m].sort_values("epsilon")
        if not len(g):
            continue
        e = np.degrees(g["epsilon"].to_numpy(float))
        d = g["delta"].to_numpy(float)
        res = resolved_rows(g, floor)
        order = _order(m)
        lab = label(m) + (f", order {order}" if order else "")
        ax.plot(e, np.maximum(np.abs(d), 1e-300), color=col[m], lw=1.1, label=lab)
        signed_scatter(ax, e, d, col[m], res, size=5)
        k = int(np.argmax(np.abs(d)))
        measured.append(f"{label(m)}, order {order if order else '?'}: peak |δ| = "
                        f"{fmt(abs(d[k]), 3)} at ε = {e[k]:.0f}°; |δ(0°)| = "
                        f"{fmt(abs(d[np.argmin(np.abs(e))]), 3)}, |δ(90°)| = "
                        f"{fmt(abs(d[np.argmin(np.abs(e - 90))]), 3)}")
        if order:
            d0 = max(abs(d[np.argmin(np.abs(e))]), abs(d[np.argmin(np.abs(e - 180))]))
            d90 = abs(d[np.argmin(np.abs(e - 90))])
            even = order % 2 == 0
            claimed = thesis.PHASE_PEAK_DEG["even" if even else "odd"]
            on_angle = min(abs(e[k] - a) for a in claimed) <= PEAK_TOL_DEG
            verdicts.append((m, order, (d90 > d0) if even else (d0 > d90), e[k], on_angle))
    if verdicts:
        agree = [v for v in verdicts if v[2]]
        measured.append(f"larger at 90° than at 0°/180° for even order, the reverse for odd "
                        f"order: holds for {len(agree)} of {len(verdicts)} methods")
        off = [f"{short(v[0])} (order {v[1]}) peaks at {v[3]:.0f}°" for v in verdicts
               if v[2] and not v[4]]
        if off:
            measured.append("but the maximum on this grid is off the claimed angle for: "
                            + "; ".join(off))
        bad = [f"{short(v[0])} (order {v[1]})" for v in verdicts if not v[2]]
        if bad:
            measured.append("claim fails for: " + ", ".join(bad))
        measured.append(count_verdict("peak at the claimed angle (even order 90°, odd order "
                                      "0° or 180°) on this grid", sum(v[4] for v in verdicts),
                                      len(verdicts)))
    ax.set_yscale("log")
    ax.set_xlabel("phase shift ε  [deg]")
    ax.set_ylabel("|δ|  [–]")
    ax.set_xticks(np.arange(0, 181, 30))
    ax.grid(True, which="major", alpha=0.3)
    nz = np.abs(df["delta"][np.abs(df["delta"]) > 0])
    ymin = np.nanmin(nz) if len(nz) else 1e-16
    ymax = np.nanmax(np.abs(df["delta"])) if len(df) else 1.0
    ax.set_ylim(max(ymin / 3, 1e-18), ymax * 30)
    leg = ax.legend(loc="lower center", fontsize=8, ncol=2)
    ax.add_artist(leg)
    ax.legend(handles=sign_legend_handles(), loc="upper right", fontsize=8, ncol=2)
    return measured

"""Thesis Fig. 6: drift of the two-step method (Panov stand-in) relative to SAKS3h4.

One curve set per amplitude and phase shift ε in the sweep.
"""

from __future__ import annotations

import numpy as np

from sinscli.report import thesis
from sinscli.report.compare import versus
from sinscli.report.format import fmt, label
from sinscli.report.plotting import new_figure, sign_legend_handles, signed_scatter
from sinscli.report.registry import Output, Sources, figure, parquet
from sinscli.report.sweeps import (by_mu, facet_label, facets, fit_floor, resolved_rows,
                                   thesis_method)

_FACET_COLOURS = ["#d62728", "#9467bd", "#8c564b", "#17becf", "#bcbd22"]


@figure("fig6_ratio", order=30,
        title="Thesis Fig. 6 — drift of the two-step method relative to SAKS3h4",
        claim=thesis.FIG6_CLAIM,
        sweep=parquet("fig5/sweep.parquet", "coning_sweep"))
def fig6_ratio(src: Sources) -> Output:
    tab = src.table("sweep")
    with src.about("sweep"):
        panov = thesis_method(tab.data, thesis.PANOV)
        saks3 = thesis_method(tab.data, thesis.SAKS3)
        groups = facets(tab.data, ("amplitude", "epsilon"))
    floor = fit_floor(tab.meta.get("config"))

    fig = new_figure(7.6, 4.6)
    ax = fig.subplots()
    measured, signs, his = [], [], []
    any_unres = False
    for i, (key, df) in enumerate(groups):
        many = len(groups) > 1
        prefix = f"{facet_label(key)}: " if many else ""
        a, b = by_mu(df, panov), by_mu(df, saks3)
        mu = a.index.intersection(b.index)
        a, b = a.loc[mu], b.loc[mu]
        ratio = (a["drift"] / b["drift"]).to_numpy(float)
        res = resolved_rows(a, floor) & resolved_rows(b, floor)
        any_unres |= bool((~res).any())
        x = mu.to_numpy(float)
        c = _FACET_COLOURS[i % len(_FACET_COLOURS)]
        ax.plot(x[res], np.abs(ratio[res]), color="#444" if not many else c, lw=0.8,
                label=facet_label(key) if many else None)
        signed_scatter(ax, x, ratio, c, res, size=5)
        if res.any():
            his.append(np.nanmax(np.abs(ratio[res])))
            signs.append(float(np.mean(ratio[res] < 0)))
        measured += [prefix + m for m in _measured(x, ratio, res)]
    ax.axhline(thesis.THESIS_RATIO, color="#1f77b4", ls="--", lw=1.2,
               label=f"thesis: ≈ {thesis.THESIS_RATIO} (\"almost 35 % more accurate\")")
    ax.axhline(4 / 3, color="0.4", ls=":", lw=1.2, label="4/3 (expected small-μ ratio)")
    ax.axhline(1.0, color="0.7", ls="-", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlabel("μ = ω·h  [rad]")
    ax.set_ylabel("|drift(two-step) / drift(SAKS3h4)|  [–]")
    ax.set_title("Thesis Fig. 6 — |ratio| of the two-step (Panov stand-in) drift to SAKS3h4's",
                 fontsize=10.5)
    ax.grid(True, which="both", alpha=0.25)
    hi = max(his) if his else 2.0
    ax.set_ylim(0.8, max(1.6, min(hi * 1.08, 10)))
    h1, _ = ax.get_legend_handles_labels()
    ax.legend(handles=h1 + sign_legend_handles(any_unres), loc="upper left", fontsize=8)
    sec = ax.secondary_yaxis("right", functions=(lambda r: 100 * (r - 1), lambda p: 1 + p / 100))
    sec.set_ylabel("SAKS3h4 more accurate by  [%]")
    if signs and all(s == 1 for s in signs):
        ax.text(0.98, 0.04, "ratio < 0 at every resolved μ: the two drifts have opposite "
                "signs; |ratio| plotted", transform=ax.transAxes, ha="right", va="bottom",
                fontsize=8, color="#b00020")
    caption = (f"Ratio of the drift of {panov} (our stand-in for Panov's two-step "
               f"method, not his formula) to that of {label(saks3)} at the same μ. "
               f"{_sign_sentence(signs)} Open markers = negative ratio. Faint markers: one of "
               "the drifts below the rounding floor or not resolved from noise."
               + (" One curve set per amplitude and phase shift of the sweep."
                  if len(groups) > 1 else ""))
    return Output(figure=fig, measured=measured, caption=caption, config=tab.meta.get("config"))


def _sign_sentence(negative_share: list[float]) -> str:
    """What the data say about the sign of the ratio (share of negative resolved points
    per facet)."""
    if not negative_share:
        return "No μ has both drifts resolved; |ratio| is plotted."
    if all(s == 1 for s in negative_share):
        return ("The ratio is negative at every resolved μ (opposite drift signs), so "
                "|ratio| is plotted.")
    if all(s == 0 for s in negative_share):
        return "The ratio is positive at every resolved μ (same drift sign); |ratio| is plotted."
    return (f"The ratio is negative at {fmt(100 * min(negative_share), 3)}…"
            f"{fmt(100 * max(negative_share), 3)} % of the resolved μ; |ratio| is plotted.")


def _measured(x, ratio, res) -> list[str]:
    measured = []
    medians = {}
    for lo, hi, name in thesis.FIG6_BANDS:
        # a band's lower edge belongs to the band below it
        above = x >= lo * (1 + 1e-9) if lo else np.ones_like(res)
        m = res & above & (x <= hi)
        if m.any():
            medians[name] = float(np.median(ratio[m]))
            measured.append(f"median ratio, {name}: {medians[name]:+.4f} ({m.sum()} points)")
    if res.any():
        neg = np.mean(ratio[res] < 0)
        measured.append(("the ratio is negative at every resolved μ: the two drifts have "
                         "opposite signs (magnitudes plotted)") if neg == 1 else
                        f"ratio negative at {neg:.0%} of resolved points")
    if len(x):
        i01 = int(np.argmin(np.abs(np.log(x / 0.1))))
        measured.append(f"at μ = {fmt(x[i01], 3)}: ratio = {ratio[i01]:+.4f}")
    for name in thesis.FIG6_CLAIMED_BANDS:
        if name in medians:
            measured.append(versus(f"|median ratio|, {name}", abs(medians[name]),
                                   thesis.THESIS_RATIO))
    return measured

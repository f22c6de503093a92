"""Thesis Fig. 5: relative maximum drift δ against μ = ωh, with the fitted model (12).

One panel per amplitude and phase shift ε in the sweep (the thesis's figure is one).
"""

from __future__ import annotations

import numpy as np
from matplotlib.lines import Line2D

from sinscli.drift.models import model11
from sinscli.report import thesis
from sinscli.report.compare import count_verdict, versus
from sinscli.report.format import canonical, colours, fmt, label
from sinscli.report.plotting import new_figure, panels, sign_legend_handles, signed_scatter
from sinscli.report.registry import Output, Sources, figure, parquet, yaml_artefact
from sinscli.report.sweeps import by_mu, facet_label, facets, fit_entry, fit_floor, resolved_rows

#: tolerance on the fitted order N against the thesis's N = 4
N_TOL = 0.1
MID_MU = thesis.FIG5_MID_MU
SAKS4_MU = thesis.FIG5_SAKS4_MU


@figure("fig5_delta_vs_mu", order=20,
        title="Thesis Fig. 5 — relative maximum drift δ against μ = ωh",
        claim=thesis.FIG5_CLAIM,
        sweep=parquet("fig5/sweep.parquet", "coning_sweep"),
        fits=yaml_artefact("fig5/sweep.fits.yaml", "coning_fits", required=False))
def fig5_delta_vs_mu(src: Sources) -> Output:
    tab = src.table("sweep")
    df = tab.data
    cfg = tab.meta.get("config")
    floor = fit_floor(cfg)
    fits = src.yaml("fits") if src.has("fits") else None
    methods = list(dict.fromkeys(df["method"]))
    col = colours(methods)
    with src.about("sweep"):
        groups = facets(df, ("amplitude", "epsilon"))

    fig = new_figure(7.8 if len(groups) == 1 else 5.2 * len(groups), 5.6)
    measured, notes = [], []
    for ax, (key, g) in zip(panels(fig, len(groups)), groups):
        prefix = f"{facet_label(key)}: " if len(groups) > 1 else ""
        measured += _panel(ax, g, key, methods, col, fits, floor, prefix)
        if len(groups) > 1:
            ax.set_title(facet_label(key), fontsize=10)
    if fits is None:
        notes.append("fits artefact fig5/sweep.fits.yaml not found: no fitted lines")
    title = "Thesis Fig. 5 — coning drift vs μ"
    if len(groups) == 1:
        fig.axes[0].set_title(f"{title} ({facet_label(groups[0][0])})", fontsize=11)
    else:
        fig.suptitle(title, fontsize=11)
    caption = ("|δ| against μ, one colour per method; filled markers δ > 0, open δ < 0; faint "
               "markers are below the rounding floor or not resolved from noise (excluded from "
               "the fits). Dashed: fitted model (12) δ = k μ^N over the fit range (shaded); "
               "dotted: its extrapolation."
               + (" One panel per amplitude and phase shift of the sweep." if len(groups) > 1
                  else ""))
    return Output(figure=fig, measured=measured, caption=caption, config=cfg, notes=notes)


def _panel(ax, df, key, methods, col, fits, floor, prefix) -> list[str]:
    """Draw one amplitude/phase facet; return its measured lines."""
    measured = []
    any_unres = False
    fit_range = None
    present = [m for m in methods if (df["method"] == m).any()]
    for m in present:
        g = df[df["method"] == m].sort_values("mu")
        mu, d = g["mu"].to_numpy(float), g["delta"].to_numpy(float)
        res = resolved_rows(g, floor)
        any_unres |= bool((~res).any())
        ax.plot(mu, np.abs(d), color=col[m], lw=0.6, alpha=0.5)
        signed_scatter(ax, mu, d, col[m], res, size=3.8)
        e = fit_entry(fits, m, key["amplitude"], key["epsilon"])
        text = label(m)
        if e is not None and "N" in e:
            lo, hi = e.get("fit_range_mu", [mu.min(), mu.max()])
            lo, hi = max(lo, mu.min()), min(hi, mu.max())
            fit_range = (lo, hi)
            xx = np.geomspace(mu.min(), mu.max(), 100)
            ax.plot(xx, np.abs(model11(xx, e["k"], e["N"])), color=col[m], ls=":", lw=0.8,
                    alpha=0.8)
            xf = np.geomspace(lo, hi, 30)
            ax.plot(xf, np.abs(model11(xf, e["k"], e["N"])), color=col[m], ls="--", lw=1.6)
            text += f": N = {e['N']:.2f}, k = {e['k']:.3g}"
            m13 = e.get("model13") or {}
            measured.append(f"{prefix}{label(m)}: N = {e['N']:.3f}, k = {e['k']:.4g} "
                            f"(rms log10 residual {fmt(e.get('rms_log10_residual'), 2)}, "
                            f"{e.get('points_used', '?')} points); model (13) g = "
                            f"{fmt(m13.get('g'), 4)}")
        ax.plot([], [], color=col[m], marker="o", ms=4, lw=1.2, label=text)
    if fit_range:
        ax.axvspan(*fit_range, color="0.85", alpha=0.35, lw=0)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("μ = ω·h  [rad]   (h = gyro sample interval)")
    ax.set_ylabel("|δ| = |dΔψ/dt| / (θ_m φ_m ω)   [–]")
    ax.grid(True, which="major", alpha=0.3)
    ax.grid(True, which="minor", alpha=0.1)
    leg = ax.legend(loc="upper left", fontsize=8, title="method: fit δ = k μ^N", title_fontsize=8)
    ax.add_artist(leg)
    extra = sign_legend_handles(any_unres)
    extra.append(Line2D([], [], color="k", ls="--", lw=1.6, label="fit (fit range shaded)"))
    ax.legend(handles=extra, loc="lower right", fontsize=8)
    return measured + [prefix + line for line in _claims(df, key, present, fits)]


def _claims(df, key, present, fits) -> list[str]:
    """The thesis's statements about Fig. 5, each judged from this facet's numbers."""
    out = []
    panov, saks3, saks4 = (canonical(a) for a in (thesis.PANOV, thesis.SAKS3, thesis.SAKS4))
    for name in (panov, saks3, saks4):
        e = fit_entry(fits, name, key["amplitude"], key["epsilon"]) if name in present else None
        if e is not None and "N" in e:
            out.append(versus(f"order N of {label(name)}", e["N"], thesis.THESIS_ORDER,
                              digits=4, abs_tol=N_TOL))
    if {panov, saks3}.issubset(present):
        a, b = by_mu(df, panov)["delta"], by_mu(df, saks3)["delta"]
        r = (a / b).dropna()
        mid = r[(r.index >= MID_MU[0]) & (r.index <= MID_MU[1])]
        if len(mid):
            out.append(f"|δ(two-step)| / |δ(SAKS3h4)| for {MID_MU[0]:g} ≤ μ ≤ {MID_MU[1]:g}: "
                       f"{fmt(mid.abs().min(), 3)}…{fmt(mid.abs().max(), 3)} (see Fig. 6)")
            out.append(count_verdict(f"SAKS3h4 has the smaller |δ| (\"even better\") at the "
                                     f"μ of {MID_MU[0]:g}…{MID_MU[1]:g}",
                                     int((mid.abs() > 1).sum()), len(mid)))
    if {saks3, saks4}.issubset(present):
        a, b = by_mu(df, saks4)["delta"].abs(), by_mu(df, saks3)["delta"].abs()
        r = (a / b).dropna()
        hi = r[r.index > SAKS4_MU]
        if len(hi):
            out.append(f"for μ > {SAKS4_MU:g}, |δ(SAKS4h4)| / |δ(SAKS3h4)| ranges "
                       f"{fmt(hi.min(), 3)}…{fmt(hi.max(), 3)}")
    return out

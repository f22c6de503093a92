"""Thesis Figs. 7–8: SAKS3h4 drift in °/h against oscillation frequency, with models (11)
and (13)."""

from __future__ import annotations

import numpy as np

from sinscli.drift.models import drift_rad_s, model11, model13
from sinscli.errors import ArtefactError
from sinscli.report import thesis
from sinscli.report.compare import REL_TOL, count_verdict, verdict, versus
from sinscli.report.format import (RADS2DEGH, canonical, degrees, fmt, fmt_factor, label,
                                   percent, short)
from sinscli.report.plotting import new_figure, sign_legend_handles, signed_scatter
from sinscli.report.registry import Output, Sources, figure, parquet, yaml_artefact
from sinscli.report.sweeps import fit_entry, fit_floor, resolved_rows, single

L = thesis.LASER_GYRO_DEG_H


def _deg_h(delta, amp, w):
    """δ -> drift in °/h at θ_m = φ_m = ``amp`` (rad), ω = ``w`` (rad/s)."""
    return drift_rad_s(delta, amp, amp, w) * RADS2DEGH


@figure("fig7_drift_vs_frequency", order=50,
        title="Thesis Figs. 7–8 — SAKS3h4 drift in °/h against oscillation frequency, "
              "models (11) and (13)",
        claim=thesis.FIG7_CLAIM,
        sweep=parquet("fig7/sweep.parquet", "coning_sweep"),
        fits=yaml_artefact("fig7/sweep.fits.yaml", "coning_fits"),
        fits5=yaml_artefact("fig5/sweep.fits.yaml", "coning_fits", required=False))
def fig7_drift_vs_frequency(src: Sources) -> Output:
    tab = src.table("sweep")
    df = tab.data
    fits = src.yaml("fits")
    methods = list(dict.fromkeys(df["method"]))
    saks3 = canonical(thesis.SAKS3)
    name = saks3 if saks3 in methods else methods[0]
    g = df[df["method"] == name].sort_values("frequency_hz")
    # the models take one h, one amplitude and one ε: several would be mixed on one curve
    with src.about("sweep"):
        h, amp, eps = (float(single(g, c)) for c in ("h", "amplitude", "epsilon"))
    f = g["frequency_hz"].to_numpy(float)
    drift = g["drift_deg_h"].to_numpy(float)
    w = 2 * np.pi * f
    e = fit_entry(fits, name, amp, eps)
    if e is None or "N" not in e:
        raise ArtefactError(f"{src.path('fits')}: no model (11) fit for {name!r}")
    m11 = _deg_h(model11(w * h, e["k"], e["N"]), amp, w)
    m13e = e.get("model13")
    m13 = _deg_h(model13(w * h, m13e["k"], m13e["N"], m13e["g"]), amp, w) if m13e else None
    res = resolved_rows(g, fit_floor(tab.meta.get("config")))

    fig = new_figure(7.8, 6.6)
    ax, axr = fig.subplots(2, 1, sharex=True, height_ratios=[2.3, 1])
    ax.plot(f, np.abs(drift), color="#1f77b4", lw=0.6, alpha=0.5)
    signed_scatter(ax, f, drift, "#1f77b4", res, size=3.8)
    ax.plot([], [], color="#1f77b4", marker="o", ms=4, lw=0.6, label=f"simulation, {label(name)}")
    ff = np.linspace(f.min(), f.max(), 600)
    wf = 2 * np.pi * ff
    ax.plot(ff, np.abs(_deg_h(model11(wf * h, e["k"], e["N"]), amp, wf)),
            color="#ff7f0e", ls="--", lw=1.4,
            label=f"model (11): k = {e['k']:.4g}, N = {e['N']:.3f}")
    if m13e:
        ax.plot(ff, np.abs(_deg_h(model13(wf * h, m13e["k"], m13e["N"], m13e["g"]), amp, wf)),
                color="#2ca02c", ls="-", lw=1.4,
                label=f"model (13): N = {m13e['N']}, k of (11), g = {m13e['g']:.4g} "
                      f"(thesis g = {thesis.THESIS_G_SAKS3H4:.4e})")
    law = g["delta_law"].to_numpy(float) if "delta_law" in g.columns else np.full(len(g), np.nan)
    if np.isfinite(law).any():
        ax.plot(f, np.abs(_deg_h(law, amp, w)), color="k", lw=0.7, ls="-.",
                label="closed-form law (column delta_law)")
    ax.axhline(L, color="#d62728", ls=":", lw=1.3,
               label=f"precision laser gyro accuracy (assumed {L:g} °/h)")
    ax.set_yscale("log")
    ax.set_ylabel("|coning drift of yaw|  [°/h]")
    ax.grid(True, which="major", alpha=0.3)
    ax.grid(True, which="minor", alpha=0.08)
    h1, _ = ax.get_legend_handles_labels()
    ax.legend(handles=h1 + sign_legend_handles(), loc="lower right", fontsize=7.8)
    ax.set_title(f"Thesis Figs. 7–8 — {short(name)}, h = {fmt(h, 3)} s, θ_m = φ_m = "
                 f"{np.degrees(amp):.3g}°, ε = {degrees(eps)}", fontsize=11)
    top = ax.secondary_xaxis("top", functions=(lambda x: 2 * np.pi * x * h, lambda m: m / (2 * np.pi * h)))
    top.set_xlabel("μ = ω·h  [rad]", fontsize=9)

    with np.errstate(divide="ignore", invalid="ignore"):
        r11 = np.abs(m11 - drift) / np.abs(drift)
        r13 = np.abs(m13 - drift) / np.abs(drift) if m13 is not None else None
    axr.plot(f[res], 100 * r11[res], color="#ff7f0e", ls="--", lw=1.2, label="model (11)")
    if r13 is not None:
        axr.plot(f[res], 100 * r13[res], color="#2ca02c", lw=1.2, label="model (13)")
    axr.set_yscale("log")
    axr.axhline(10, color="0.5", lw=0.8, ls=":")
    axr.set_ylabel("|model − sim| / |sim|  [%]", fontsize=9)
    axr.set_xlabel("oscillation frequency f = ω/2π  [Hz]")
    axr.grid(True, which="major", alpha=0.3)
    axr.legend(loc="upper left", fontsize=8)
    axr.set_xlim(0, f.max() * 1.02)

    measured = _measured(f, drift, h, res, r11, r13, m13, m13e)
    measured += _law_implied_g(g, name, amp, eps, e, tab.meta.get("config"), m13e)
    if src.has("fits5"):
        e5 = fit_entry(src.yaml("fits5"), name)
        if e5 and e5.get("model13"):
            measured.append(f"g from the Fig. 5 sweep (θ_m = φ_m = {fmt(e5.get('amplitude'), 3)} rad, "
                            f"μ ≤ {fmt(e5['model13']['mu_range'][1], 3)}) = {e5['model13']['g']:.5g}")
    caption = ("|drift| of yaw in °/h against the oscillation frequency (linear) with "
               "model (11) drift = k θ_m φ_m ω^{N+1} h^N (k, N fitted on μ ≤ "
               f"{fmt(e.get('fit_range_mu', [0, float('nan')])[1], 3)}) and model (13), which adds "
               "g θ_m φ_m ω^{N+3} h^{N+2} (N rounded and k kept from (11), g fitted to the residual "
               "over the whole range, as the thesis builds it). Filled "
               "markers drift > 0, open < 0. The red dotted line is an ASSUMED precision laser "
               f"gyro accuracy of {L:g} °/h (the thesis names no number). Bottom: "
               "relative deviation of each model from the simulation.")
    return Output(figure=fig, measured=measured, caption=caption, config=tab.meta.get("config"))


def _law_implied_g(g, name, amp, eps, e, config, m13e) -> list[str]:
    """Model (13)'s g as the two-term drift law implies it (sinscli.drift.laws_model13):
    the thesis's fit applied to the law's values on this grid (column delta_law), and the
    law's Taylor coefficient of μ^(N+2) at this amplitude and phase."""
    from sinscli.drift.laws_model13 import fitted_on_law, implied_model13
    from sinscli.drift.sweep import FitConfig
    from sinscli.report.format import method

    law = g["delta_law"].to_numpy(float) if "delta_law" in g.columns else np.array([])
    m = method(name)
    if not np.isfinite(law).any() or m is None or m.law is None:
        return []
    lo, hi = e.get("fit_range_mu", [0.0, 0.1])
    fit = FitConfig(mu_min=float(lo), mu_max=float(hi), floor=fit_floor(config))
    on_law = (fitted_on_law(g, fit).get(name) or [{}])[0].get("model13")
    series = implied_model13(m, eps, amp, amp)
    out = []
    if on_law:
        out.append(f"g implied by the two-term law (second + fourth order in the amplitudes), "
                   f"fitted as the thesis fits (model (13) on the law's values over this "
                   f"grid): {on_law['g']:.5g} (k = {on_law['k']:.5g}); from the simulation "
                   f"{m13e['g'] if m13e else float('nan'):.5g}; thesis "
                   f"{thesis.THESIS_G_SAKS3H4:.5g}")
    out.append(f"the two-term law's own series at θ_m = φ_m = {np.degrees(amp):.3g}°: "
               f"δ = {series['k']:.6g} μ^{series['N']} {series['g']:+.6g} μ^{series['N'] + 2} + … "
               f"(second order alone: {series['k2']:.6g}, {series['g2']:+.6g}): the fourth-order "
               "amplitude terms move g by "
               f"{series['g'] - series['g2']:+.2g}; the fitted g is an effective value over the "
               "band (μ up to " + fmt(float(g['mu'].max()), 3) + "), where higher powers of μ "
               "matter, not this coefficient")
    return out


def _measured(f, drift, h, res, r11, r13, m13, m13e) -> list[str]:
    measured = []
    for fq in (2.0, thesis.FIG7_CLAIM_HZ, 20.0, 60.0):
        if f.min() <= fq <= f.max():
            measured.append(f"drift at {fq:g} Hz: {np.interp(fq, f, drift):+.4g} °/h")
    over = np.nonzero(np.abs(drift) >= L)[0]
    if len(over):
        i = over[0]
        fx = f[i] if i == 0 else float(np.exp(np.interp(np.log(L), np.log(np.abs(drift[i - 1:i + 1])),
                                                        np.log(f[i - 1:i + 1]))))
        measured.append(f"|drift| first reaches the assumed {L:g} °/h at ≈ {fx:.3g} Hz")
    fq = thesis.FIG7_CLAIM_HZ
    if f.min() <= fq <= f.max():
        times = abs(np.interp(fq, f, drift)) / L
        ok = 1 / thesis.FIG7_APPROACH_FACTOR <= times <= thesis.FIG7_APPROACH_FACTOR
        measured.append(f"\"approaches laser-gyro accuracy above about {fq:g} Hz\": ours "
                        f"|drift({fq:g} Hz)| = {abs(np.interp(fq, f, drift)):.4g} °/h, "
                        f"{fmt_factor(times)} times the assumed {L:g} °/h (read as: within a "
                        f"factor {thesis.FIG7_APPROACH_FACTOR:g}): {verdict(ok)}")
    sign_change = np.nonzero(np.diff(np.sign(drift)) != 0)[0]
    if len(sign_change):
        i = sign_change[0]
        fz = f[i] - drift[i] * (f[i + 1] - f[i]) / (drift[i + 1] - drift[i])
        measured.append(f"drift changes sign at ≈ {fz:.3g} Hz (μ ≈ {2 * np.pi * fz * h:.3g}); "
                        "model (11) cannot follow the sign")
    bad11 = np.nonzero(res & (r11 > REL_TOL))[0]
    if len(bad11):
        measured.append(f"model (11) departs by more than {percent(REL_TOL)} from ≈ {f[bad11[0]]:.3g} Hz")
    if r13 is not None and res.any():
        low = res & (f <= 10)
        measured.append(f"model (13) as fitted (k = {m13e['k']:.4g}, g = {m13e['g']:.4g}): relative "
                        f"deviation {100 * np.nanmedian(r13[res]):.3g} % median, "
                        f"{100 * np.nanmax(r13[res]):.3g} % max"
                        + (f", {100 * np.nanmax(r13[low]):.3g} % max below 10 Hz" if low.any() else ""))
        measured.append(f"model (13) follows the whole range (within {percent(REL_TOL)} at every "
                        f"resolved frequency): {verdict(bool(np.nanmax(r13[res]) <= REL_TOL))} "
                        f"(max {100 * np.nanmax(r13[res]):.3g} %)")
        same = int(np.sum(np.sign(m13[res]) == np.sign(drift[res])))
        measured.append(count_verdict("model (13) keeps the sign of the simulated drift at "
                                      "the resolved frequencies", same, int(res.sum())))
        measured.append(versus("g (model 13: N, k of model 11 kept, g fitted to the residual)",
                               m13e["g"], thesis.THESIS_G_SAKS3H4, digits=5))
    return measured

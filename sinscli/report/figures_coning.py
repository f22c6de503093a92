"""Coning-drift figures of thesis chapter 4 (Figs. 4–8 and the phase study).

Every figure is one function registered with :func:`sinscli.report.registry.figure`; it
reads artefacts through :class:`~sinscli.report.registry.Sources` and returns an
:class:`~sinscli.report.registry.Output` with the figure, our measured numbers and the
config that produced the data. δ may change sign: magnitudes are plotted on log axes,
filled markers for δ > 0 and open markers for δ < 0.
"""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")  # headless, before anything imports pyplot

import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from sinscli.errors import ArtefactError  # noqa: E402
from sinscli.report.registry import Output, Sources, figure, parquet, yaml_artefact  # noqa: E402

RAD2ARCSEC = 180 / math.pi * 3600
RADS2DEGH = 180 / math.pi * 3600        # rad/s -> °/h

PANOV = "bortz-2sample"                 # stand-in for Panov's two-step method
SAKS3 = "poisson-picard-s3n4"           # SAKS3h4
SAKS4 = "poisson-picard-s4n4"           # SAKS4h4

#: thesis values quoted on the figures
THESIS_G_SAKS3H4 = -5.1994e-3
THESIS_RATIO = 1.35
#: assumed accuracy of a precision laser gyro (the thesis names no number)
LASER_GYRO_DEG_H = 1e-3

_FIXED_COLOURS = {PANOV: "#d62728", SAKS3: "#1f77b4", SAKS4: "#2ca02c",
                  "bortz-opt-s3": "#9467bd", "poisson-rk4": "#ff7f0e"}
_CYCLE = ["#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f", "#393b79", "#637939",
          "#843c39", "#7b4173", "#3182bd"]


# --- shared helpers ----------------------------------------------------------------------

def new_figure(width: float = 7.6, height: float = 4.8) -> Figure:
    """A figure not tied to pyplot (no global state, safe headless)."""
    fig = Figure(figsize=(width, height), dpi=100, layout="constrained")
    return fig


def _method(name: str):
    try:
        from sinscli.integrators import get_method

        return get_method(name)
    except Exception:   # unknown to this sinscli: label it by its stored name
        return None


def canonical(name: str) -> str:
    m = _method(name)
    return m.name if m is not None else name


def label(name: str) -> str:
    """``SAKS3h4 (poisson-picard-s3n4)``, ``bortz-2sample (Panov stand-in)``, or the name."""
    m = _method(name)
    if m is None:
        return name
    if "panov-standin" in m.aliases:
        return f"{m.name} (Panov stand-in)"
    saks = [a for a in m.aliases if a.upper().startswith("SAKS")]
    return f"{saks[0]} ({m.name})" if saks else m.name


def short(name: str) -> str:
    m = _method(name)
    if m is None:
        return name
    saks = [a for a in m.aliases if a.upper().startswith("SAKS")]
    return saks[0] if saks else m.name


def colours(names) -> dict[str, str]:
    out, i = {}, 0
    for n in names:
        if n in _FIXED_COLOURS:
            out[n] = _FIXED_COLOURS[n]
        else:
            out[n] = _CYCLE[i % len(_CYCLE)]
            i += 1
    return out


def fmt(x: float, digits: int = 4) -> str:
    if x is None or not np.isfinite(x):
        return "n/a"
    return f"{x:.{digits}g}"


def _fit_floor(config: dict | None) -> float:
    try:
        return float(config["fit"]["floor"])
    except (TypeError, KeyError, ValueError):
        return 1e-12


def resolved_mask(df, floor: float) -> np.ndarray:
    """Rows whose drift is measured (the criterion of the sweep's fits): |δ| above the
    rounding floor and |drift| above three standard errors."""
    d = df["delta"].to_numpy(dtype=float)
    ok = np.abs(d) > floor
    if "drift_stderr" in df.columns:
        ok &= np.abs(df["drift"].to_numpy(dtype=float)) > 3 * df["drift_stderr"].to_numpy(dtype=float)
    return ok


def signed_scatter(ax, x, y, colour, resolved=None, size=4.5, **kw):
    """|y| with filled markers where y > 0 and open ones where y < 0; unresolved points
    faint."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    resolved = np.ones_like(y, bool) if resolved is None else np.asarray(resolved, bool)
    a = np.abs(y)
    for mask, face in ((y > 0, colour), (y < 0, "white")):
        for res, alpha in ((True, 1.0), (False, 0.3)):
            m = mask & (resolved == res)
            if m.any():
                ax.plot(x[m], a[m], ls="none", marker="o", ms=size, mfc=face, mec=colour,
                        mew=1.0, alpha=alpha, **kw)


def sign_legend_handles(unresolved: bool = False):
    h = [Line2D([], [], ls="none", marker="o", mfc="k", mec="k", ms=5, label="value > 0"),
         Line2D([], [], ls="none", marker="o", mfc="white", mec="k", ms=5, label="value < 0")]
    if unresolved:
        h.append(Line2D([], [], ls="none", marker="o", mfc="k", mec="k", ms=5, alpha=0.3,
                        label="below rounding floor / noise"))
    return h


def _need(df, column_values: dict, where) -> None:
    for col, val in column_values.items():
        if col not in df.columns:
            raise ArtefactError(f"{where}: missing column {col!r}")
        if val is not None and not (df[col] == val).any():
            have = ", ".join(sorted(map(str, df[col].unique()))[:8])
            raise ArtefactError(f"{where}: no rows with {col} = {val!r} (has: {have})")


def _fit_entry(fits: dict | None, method: str) -> dict | None:
    if not fits:
        return None
    entries = (fits.get("fits") or {}).get(method) or []
    ok = [e for e in entries if "N" in e]
    return ok[0] if ok else (entries[0] if entries else None)


# --- Fig. 4 ------------------------------------------------------------------------------

@figure("fig4_yaw_error", order=10,
        title="Thesis Fig. 4 — yaw error of RK4 on the Poisson equation under coning",
        claim="θ_m = φ_m = 0.1 rad, ω = 1 rad/s, ε = 90°, RK4 on the Poisson equation with "
              "step 0.1 s over 100 s gives a significant coning drift of yaw; the (blurred) "
              "thesis figure shows the yaw error reaching ~1e-4…1e-3 rad by 100 s.",
        attitude=parquet("fig4/attitude.parquet", "attitude"),
        sweep=parquet("fig5/sweep.parquet", "coning_sweep", required=False))
def fig4_yaw_error(src: Sources) -> Output:
    return _fig4(src)


@figure("fig4b_yaw_error_rate_held", order=11,
        title="Thesis Fig. 4, second reading — RK4 with the rate held through each 0.1 s step",
        claim="Same motion and step as Fig. 4; here RK4 gets one gyro rate sample per step "
              "(no mid-step rate), a reading that reproduces the thesis's error level.",
        attitude=parquet("fig4/attitude_hold.parquet", "attitude"))
def fig4b_yaw_error_rate_held(src: Sources) -> Output:
    return _fig4(src)


def _fig4(src: Sources) -> Output:
    tab = src.table("attitude")
    df, meta = tab.data, tab.meta
    where = src.path("attitude")
    if "err_yaw" not in df.columns:
        raise ArtefactError(f"{where}: no column 'err_yaw' (the record had no truth)")
    t = df["t"].to_numpy(float)
    ey = df["err_yaw"].to_numpy(float)
    slope, icpt = np.polyfit(t, ey, 1) if len(t) > 1 else (float("nan"), 0.0)

    fig = new_figure(7.6, 5.2)
    ax, ax2 = fig.subplots(2, 1, sharex=True, height_ratios=[2.2, 1])
    ax.plot(t, ey, color="#1f77b4", lw=1.2, label="yaw error ψ̂ − ψ")
    ax.plot(t, slope * t + icpt, color="k", ls="--", lw=0.9,
            label=f"mean drift {fmt(slope, 3)} rad/s = {fmt(slope * RADS2DEGH, 3)} °/h")
    ax.set_ylabel("yaw error [rad]")
    ax.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", fontsize=8.5)
    sec = ax.secondary_yaxis("right", functions=(lambda r: r * RAD2ARCSEC, lambda a: a / RAD2ARCSEC))
    sec.set_ylabel("yaw error [arcsec]")
    for col, c in (("err_pitch", "#2ca02c"), ("err_roll", "#d62728")):
        if col in df.columns:
            ax2.plot(t, df[col].to_numpy(float), color=c, lw=0.9,
                     label=f"{col.split('_')[1]} error")
    ax2.set_ylabel("error [rad]")
    ax2.set_xlabel("time t [s]")
    ax2.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
    ax2.grid(True, alpha=0.3)
    ax2.legend(loc="upper right", fontsize=8, ncol=2, bbox_to_anchor=(1.0, 1.3), frameon=False)
    method = meta.get("method", "?")
    step = meta.get("update_interval_s")
    ax.set_title(f"Thesis Fig. 4 — {method}, step {fmt(step, 3)} s: attitude error under coning",
                 fontsize=11)

    cfg = src.config("attitude")
    motion = ((cfg or {}).get("source_config") or {}).get("motion", {}) if cfg else {}
    if motion:
        try:
            box = (f"θ_m = {motion['theta_m']:.3g} rad, φ_m = {motion['phi_m']:.3g} rad\n"
                   f"ω = {motion['omega']:.3g} rad/s, ε = {np.degrees(motion['epsilon']):.0f}°\n"
                   f"gyro samples every {cfg['source_config']['sample_interval']:.3g} s")
            ax.text(0.98, 0.04, box, transform=ax.transAxes, ha="right", va="bottom", fontsize=8.5,
                    bbox={"boxstyle": "round", "fc": "white", "ec": "0.7"})
        except (KeyError, TypeError, ValueError):
            pass
    measured = [f"yaw error at t = {fmt(t[-1], 4)} s: {fmt(ey[-1], 3)} rad "
                f"({fmt(ey[-1] * RAD2ARCSEC, 3)} arcsec); max |error| {fmt(np.max(np.abs(ey)), 3)} rad",
                f"mean yaw drift (least-squares line): {fmt(slope, 4)} rad/s = "
                f"{fmt(slope * RADS2DEGH, 4)} °/h"]
    if np.isfinite(ey[-1]) and abs(ey[-1]) > 0:
        measured.append(f"thesis order 1e-4…1e-3 rad at 100 s: ours is about "
                        f"{1e-4 / abs(ey[-1]):,.0f}…{1e-3 / abs(ey[-1]):,.0f} times smaller")
    notes = []
    if src.has("sweep") and motion:
        measured += _fig4_crosscheck(src, motion, slope, notes)
    caption = ("Top: yaw error (computed − true) of the integrated attitude with its least-squares "
               "trend; right axis in arcsec. Bottom: pitch and roll errors for context. Step = "
               "update interval of the method (metadata update_interval_s); gyro sample interval "
               "from the IMU record's config.")
    return Output(figure=fig, measured=measured, caption=caption, config=cfg, notes=notes)


def _fig4_crosscheck(src, motion, slope, notes) -> list[str]:
    """Compare the Fig. 4 drift with the Fig. 5 sweep's same method at the same μ."""
    try:
        cfg = src.config("attitude") or {}
        h = float(cfg["source_config"]["sample_interval"])
        w = float(motion["omega"])
        a, b = float(motion["theta_m"]), float(motion["phi_m"])
        method = canonical(src.table("attitude").meta.get("method", ""))
    except (KeyError, TypeError, ValueError):
        return []
    df = src.table("sweep").data
    g = df[df["method"] == method].sort_values("mu")
    if len(g) < 2 or not np.allclose(g["amplitude"], a):
        return []
    mu = w * h
    if not (g["mu"].min() <= mu <= g["mu"].max()):
        return []
    delta = float(np.exp(np.interp(np.log(mu), np.log(g["mu"]), np.log(np.abs(g["delta"])))))
    pred = delta * a * b * w
    return [f"cross-check with fig5/sweep.parquet ({method}, μ = ω·h = {fmt(mu, 3)}): "
            f"|δ| = {fmt(delta, 4)} → |drift| = {fmt(pred, 4)} rad/s vs {fmt(abs(slope), 4)} here"]


# --- Fig. 5 ------------------------------------------------------------------------------

@figure("fig5_delta_vs_mu", order=20,
        title="Thesis Fig. 5 — relative maximum drift δ against μ = ωh",
        claim="Log–log, μ from 1e-3 to 1, θ_m = φ_m = 0.1 rad, ε = 90°: Panov's two-step "
              "method, SAKS3h4 and SAKS4h4 are all 4th order (δ = k μ^N, N = 4); SAKS4h4 "
              "loses accuracy fast once μ > 0.1; SAKS3h4 is close to Panov's method and "
              "even better.",
        sweep=parquet("fig5/sweep.parquet", "coning_sweep"),
        fits=yaml_artefact("fig5/sweep.fits.yaml", "coning_fits", required=False))
def fig5_delta_vs_mu(src: Sources) -> Output:
    tab = src.table("sweep")
    df = tab.data
    cfg = tab.meta.get("config")
    floor = _fit_floor(cfg)
    fits = src.yaml("fits") if src.has("fits") else None
    methods = list(dict.fromkeys(df["method"]))
    col = colours(methods)

    fig = new_figure(7.8, 5.6)
    ax = fig.subplots()
    measured, notes = [], []
    any_unres = False
    fit_range = None
    for m in methods:
        g = df[df["method"] == m].sort_values("mu")
        mu, d = g["mu"].to_numpy(float), g["delta"].to_numpy(float)
        res = resolved_mask(g, floor)
        any_unres |= bool((~res).any())
        ax.plot(mu, np.abs(d), color=col[m], lw=0.6, alpha=0.5)
        signed_scatter(ax, mu, d, col[m], res, size=3.8)
        e = _fit_entry(fits, m)
        text = label(m)
        if e is not None and "N" in e:
            lo, hi = e.get("fit_range_mu", [mu.min(), mu.max()])
            lo, hi = max(lo, mu.min()), min(hi, mu.max())
            fit_range = (lo, hi)
            xx = np.geomspace(mu.min(), mu.max(), 100)
            ax.plot(xx, abs(e["k"]) * xx ** e["N"], color=col[m], ls=":", lw=0.8, alpha=0.8)
            xf = np.geomspace(lo, hi, 30)
            ax.plot(xf, abs(e["k"]) * xf ** e["N"], color=col[m], ls="--", lw=1.6)
            text += f": N = {e['N']:.2f}, k = {e['k']:.3g}"
            m13 = e.get("model13") or {}
            measured.append(f"{label(m)}: N = {e['N']:.3f}, k = {e['k']:.4g} "
                            f"(rms log10 residual {fmt(e.get('rms_log10_residual'), 2)}, "
                            f"{e.get('points_used', '?')} points); model (13) g = "
                            f"{fmt(m13.get('g'), 4)}")
        ax.plot([], [], color=col[m], marker="o", ms=4, lw=1.2, label=text)
    if fits is None:
        notes.append("fits artefact fig5/sweep.fits.yaml not found: no fitted lines")
    if fit_range:
        ax.axvspan(*fit_range, color="0.85", alpha=0.35, lw=0)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("μ = ω·h  [rad]   (h = gyro sample interval)")
    ax.set_ylabel("|δ| = |dΔψ/dt| / (θ_m φ_m ω)   [–]")
    a = df["amplitude"].iloc[0]
    eps = np.degrees(df["epsilon"].iloc[0])
    ax.set_title(f"Thesis Fig. 5 — coning drift vs μ (θ_m = φ_m = {fmt(a, 3)} rad, ε = {eps:.0f}°)",
                 fontsize=11)
    ax.grid(True, which="major", alpha=0.3)
    ax.grid(True, which="minor", alpha=0.1)
    leg = ax.legend(loc="upper left", fontsize=8, title="method: fit δ = k μ^N", title_fontsize=8)
    ax.add_artist(leg)
    extra = sign_legend_handles(any_unres)
    extra.append(Line2D([], [], color="k", ls="--", lw=1.6, label="fit (fit range shaded)"))
    ax.legend(handles=extra, loc="lower right", fontsize=8)

    # SAKS4h4 at μ > 0.1 and SAKS3h4 vs the two-step method
    if {PANOV, SAKS3}.issubset(methods):
        p = df.pivot_table(index="mu", columns="method", values="delta")
        r = (p[PANOV] / p[SAKS3]).dropna()
        mid = r[(r.index >= 0.01) & (r.index <= 0.3)]
        if len(mid):
            measured.append(f"|δ(two-step)| / |δ(SAKS3h4)| for 0.01 ≤ μ ≤ 0.3: "
                            f"{fmt(mid.abs().min(), 3)}…{fmt(mid.abs().max(), 3)} (see Fig. 6)")
    if {SAKS3, SAKS4}.issubset(methods):
        p = df.pivot_table(index="mu", columns="method", values="delta").abs()
        hi = p[p.index > 0.1]
        if len(hi):
            measured.append(f"for μ > 0.1, |δ(SAKS4h4)| / |δ(SAKS3h4)| ranges "
                            f"{fmt((hi[SAKS4] / hi[SAKS3]).min(), 3)}…{fmt((hi[SAKS4] / hi[SAKS3]).max(), 3)}")
    caption = ("|δ| against μ, one colour per method; filled markers δ > 0, open δ < 0; faint "
               "markers are below the rounding floor or not resolved from noise (excluded from "
               "the fits). Dashed: fitted model (12) δ = k μ^N over the fit range (shaded); "
               "dotted: its extrapolation.")
    return Output(figure=fig, measured=measured, caption=caption, config=cfg, notes=notes)


# --- Fig. 6 ------------------------------------------------------------------------------

@figure("fig6_ratio", order=30,
        title="Thesis Fig. 6 — drift of the two-step method relative to SAKS3h4",
        claim=f"In the middle and high μ range SAKS3h4 is \"almost 35 % more accurate\" than "
              f"Panov's two-step method, i.e. drift ratio ≈ {THESIS_RATIO}.",
        sweep=parquet("fig5/sweep.parquet", "coning_sweep"))
def fig6_ratio(src: Sources) -> Output:
    tab = src.table("sweep")
    df = tab.data
    where = src.path("sweep")
    _need(df, {"method": PANOV}, where)
    _need(df, {"method": SAKS3}, where)
    floor = _fit_floor(tab.meta.get("config"))
    a = df[df["method"] == PANOV].set_index("mu").sort_index()
    b = df[df["method"] == SAKS3].set_index("mu").sort_index()
    mu = a.index.intersection(b.index)
    a, b = a.loc[mu], b.loc[mu]
    ratio = (a["drift"] / b["drift"]).to_numpy(float)
    res = resolved_mask(a, floor) & resolved_mask(b, floor)
    x = mu.to_numpy(float)

    fig = new_figure(7.6, 4.6)
    ax = fig.subplots()
    ax.plot(x[res], np.abs(ratio[res]), color="#444", lw=0.8)
    signed_scatter(ax, x, ratio, "#d62728", res, size=5)
    ax.axhline(THESIS_RATIO, color="#1f77b4", ls="--", lw=1.2,
               label=f"thesis: ≈ {THESIS_RATIO} (\"almost 35 % more accurate\")")
    ax.axhline(4 / 3, color="0.4", ls=":", lw=1.2, label="4/3 (expected small-μ ratio)")
    ax.axhline(1.0, color="0.7", ls="-", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlabel("μ = ω·h  [rad]")
    ax.set_ylabel("|drift(two-step) / drift(SAKS3h4)|  [–]")
    ax.set_title("Thesis Fig. 6 — |ratio| of the two-step (Panov stand-in) drift to SAKS3h4's",
                 fontsize=10.5)
    ax.grid(True, which="both", alpha=0.25)
    hi = np.nanmax(np.abs(ratio[res])) if res.any() else 2.0
    ax.set_ylim(0.8, max(1.6, min(hi * 1.08, 10)))
    h1, _ = ax.get_legend_handles_labels()
    ax.legend(handles=h1 + sign_legend_handles(bool((~res).any())), loc="upper left", fontsize=8)
    sec = ax.secondary_yaxis("right", functions=(lambda r: 100 * (r - 1), lambda p: 1 + p / 100))
    sec.set_ylabel("SAKS3h4 more accurate by  [%]")
    if res.any() and np.all(ratio[res] < 0):
        ax.text(0.98, 0.04, "ratio < 0 at every resolved μ: the two drifts have opposite "
                "signs; |ratio| plotted", transform=ax.transAxes, ha="right", va="bottom",
                fontsize=8, color="#b00020")

    measured = []
    neg = np.mean(ratio[res] < 0) if res.any() else float("nan")

    def band(lo, hi):
        m = res & (x >= lo) & (x <= hi)
        if not m.any():
            return None
        return np.median(ratio[m]), m.sum()

    for lo, hi, name in ((0, 0.01, "small μ ≤ 0.01"), (0.01, 0.3, "middle 0.01 < μ ≤ 0.3"),
                         (0.3, np.inf, "high μ > 0.3")):
        bnd = band(lo if lo == 0 else lo * (1 + 1e-9), hi)
        if bnd is not None:
            measured.append(f"median ratio, {name}: {bnd[0]:+.4f} ({bnd[1]} points)")
    if np.isfinite(neg):
        measured.append(("the ratio is negative at every resolved μ: the two drifts have "
                         "opposite signs (magnitudes plotted)") if neg == 1 else
                        f"ratio negative at {neg:.0%} of resolved points")
    i01 = np.argmin(np.abs(np.log(x / 0.1)))
    measured.append(f"at μ = {fmt(x[i01], 3)}: ratio = {ratio[i01]:+.4f}")
    caption = ("Ratio of the drift of bortz-2sample (our stand-in for Panov's two-step method, "
               "not his formula) to that of SAKS3h4 at the same μ. The ratio is negative "
               "(opposite drift sign), so |ratio| is plotted; open markers = negative. Faint "
               "markers: one of the drifts below the rounding floor.")
    return Output(figure=fig, measured=measured, caption=caption, config=tab.meta.get("config"))


# --- phase study -----------------------------------------------------------------------

@figure("phase_delta_vs_epsilon", order=40,
        title="Phase study — |δ| against the phase shift ε (thesis §4)",
        claim="The maximum drift depends strongly on ε: methods of even order peak at "
              "ε = 90°, methods of odd order at ε = 0°.",
        sweep=parquet("phase/sweep.parquet", "coning_sweep"))
def phase_delta_vs_epsilon(src: Sources) -> Output:
    tab = src.table("sweep")
    df = tab.data
    floor = _fit_floor(tab.meta.get("config"))
    methods = list(dict.fromkeys(df["method"]))
    col = colours(methods)
    fig = new_figure(7.6, 5.0)
    ax = fig.subplots()
    measured = []
    verdicts = []
    for m in methods:
        g = df[df["method"] == m].sort_values("epsilon")
        e = np.degrees(g["epsilon"].to_numpy(float))
        d = g["delta"].to_numpy(float)
        res = resolved_mask(g, floor)
        mm = _method(m)
        order = getattr(mm, "order", None)
        lab = label(m) + (f", order {order}" if order else "")
        ax.plot(e, np.maximum(np.abs(d), 1e-300), color=col[m], lw=1.1, label=lab)
        signed_scatter(ax, e, d, col[m], res, size=5)
        if len(e):
            k = int(np.argmax(np.abs(d)))
            measured.append(f"{label(m)}, order {order if order else '?'}: peak |δ| = "
                            f"{fmt(abs(d[k]), 3)} at ε = {e[k]:.0f}°; |δ(0°)| = "
                            f"{fmt(abs(d[np.argmin(np.abs(e))]), 3)}, |δ(90°)| = "
                            f"{fmt(abs(d[np.argmin(np.abs(e - 90))]), 3)}")
            if order:
                d0 = max(abs(d[np.argmin(np.abs(e))]), abs(d[np.argmin(np.abs(e - 180))]))
                d90 = abs(d[np.argmin(np.abs(e - 90))])
                even = order % 2 == 0
                verdicts.append((m, order, (d90 > d0) if even else (d0 > d90), e[k]))
    if verdicts:
        agree = [v for v in verdicts if v[2]]
        measured.append(f"larger at 90° than at 0°/180° for even order, the reverse for odd "
                        f"order: holds for {len(agree)} of {len(verdicts)} methods")
        off = [f"{short(v[0])} (order {v[1]}) peaks at {v[3]:.0f}°" for v in verdicts
               if v[2] and min(abs(v[3] - a) for a in ((90.0,) if v[1] % 2 == 0 else (0.0, 180.0))) > 0.5]
        if off:
            measured.append("but the maximum on this grid is off the claimed angle for: "
                            + "; ".join(off))
        bad = [f"{short(v[0])} (order {v[1]})" for v in verdicts if not v[2]]
        if bad:
            measured.append("claim fails for: " + ", ".join(bad))
    ax.set_yscale("log")
    ax.set_xlabel("phase shift ε  [deg]")
    ax.set_ylabel("|δ|  [–]")
    ax.set_xticks(np.arange(0, 181, 30))
    mu = df["mu"].iloc[0]
    a = df["amplitude"].iloc[0]
    ax.set_title(f"Phase study — drift vs phase shift (μ = {fmt(mu, 3)}, θ_m = φ_m = {fmt(a, 3)} rad)",
                 fontsize=11)
    ax.grid(True, which="major", alpha=0.3)
    ymin = np.nanmin(np.abs(df["delta"][np.abs(df["delta"]) > 0])) if (df["delta"] != 0).any() else 1e-16
    ymax = np.nanmax(np.abs(df["delta"])) if len(df) else 1.0
    ax.set_ylim(max(ymin / 3, 1e-18), ymax * 30)
    leg = ax.legend(loc="lower center", fontsize=8, ncol=2)
    ax.add_artist(leg)
    ax.legend(handles=sign_legend_handles(), loc="upper right", fontsize=8, ncol=2)
    caption = ("|δ| against ε for Poisson Picard methods of order n = 1…4 (three increments per "
               "update) and the two-sample stand-in for Panov's method; filled δ > 0, open "
               "δ < 0. The peak of each curve is listed below.")
    return Output(figure=fig, measured=measured, caption=caption, config=tab.meta.get("config"))


# --- Figs. 7–8 -------------------------------------------------------------------------

@figure("fig7_drift_vs_frequency", order=50,
        title="Thesis Figs. 7–8 — SAKS3h4 drift in °/h against oscillation frequency, "
              "models (11) and (13)",
        claim=f"SAKS3h4, h = 0.005 s (200 Hz), θ_m = φ_m = 1°, ε = 90°, 0–60 Hz: above about "
              f"15 Hz the algorithmic drift approaches the accuracy of precision laser gyros; "
              f"model (11) no longer fits at high frequency; refined model (13) follows the "
              f"whole range and keeps the sign, with g = {THESIS_G_SAKS3H4:.4e} for SAKS3h4.",
        sweep=parquet("fig7/sweep.parquet", "coning_sweep"),
        fits=yaml_artefact("fig7/sweep.fits.yaml", "coning_fits"),
        fits5=yaml_artefact("fig5/sweep.fits.yaml", "coning_fits", required=False))
def fig7_drift_vs_frequency(src: Sources) -> Output:
    tab = src.table("sweep")
    df = tab.data
    fits = src.yaml("fits")
    methods = list(dict.fromkeys(df["method"]))
    method = SAKS3 if SAKS3 in methods else methods[0]
    g = df[df["method"] == method].sort_values("frequency_hz")
    f = g["frequency_hz"].to_numpy(float)
    drift = g["drift_deg_h"].to_numpy(float)
    h = float(g["h"].iloc[0])
    amp = float(g["amplitude"].iloc[0])
    w = 2 * np.pi * f
    e = _fit_entry(fits, method)
    if e is None or "N" not in e:
        raise ArtefactError(f"{src.path('fits')}: no model (11) fit for {method!r}")
    m11 = e["k"] * amp * amp * w ** (e["N"] + 1) * h ** e["N"] * RADS2DEGH
    m13e = e.get("model13")
    m13 = None
    if m13e:
        n = m13e["N"]
        m13 = (m13e["k"] * (w * h) ** n + m13e["g"] * (w * h) ** (n + 2)) * amp * amp * w * RADS2DEGH
    floor = _fit_floor(tab.meta.get("config"))
    res = resolved_mask(g, floor)

    fig = new_figure(7.8, 6.6)
    ax, axr = fig.subplots(2, 1, sharex=True, height_ratios=[2.3, 1])
    ax.plot(f, np.abs(drift), color="#1f77b4", lw=0.6, alpha=0.5)
    signed_scatter(ax, f, drift, "#1f77b4", res, size=3.8)
    ax.plot([], [], color="#1f77b4", marker="o", ms=4, lw=0.6, label=f"simulation, {label(method)}")
    ff = np.linspace(f.min(), f.max(), 600)
    wf = 2 * np.pi * ff
    ax.plot(ff, np.abs(e["k"] * amp * amp * wf ** (e["N"] + 1) * h ** e["N"] * RADS2DEGH),
            color="#ff7f0e", ls="--", lw=1.4,
            label=f"model (11): k = {e['k']:.4g}, N = {e['N']:.3f}")
    if m13e:
        n = m13e["N"]
        mf = (m13e["k"] * (wf * h) ** n + m13e["g"] * (wf * h) ** (n + 2)) * amp * amp * wf * RADS2DEGH
        ax.plot(ff, np.abs(mf), color="#2ca02c", ls="-", lw=1.4,
                label=f"model (13): N = {n}, k of (11), g = {m13e['g']:.4g} (thesis g = {THESIS_G_SAKS3H4:.4e})")
    ax.axhline(LASER_GYRO_DEG_H, color="#d62728", ls=":", lw=1.3,
               label=f"precision laser gyro accuracy (assumed {LASER_GYRO_DEG_H:g} °/h)")
    ax.set_yscale("log")
    ax.set_ylabel("|coning drift of yaw|  [°/h]")
    ax.grid(True, which="major", alpha=0.3)
    ax.grid(True, which="minor", alpha=0.08)
    h1, _ = ax.get_legend_handles_labels()
    ax.legend(handles=h1 + sign_legend_handles(), loc="lower right", fontsize=7.8)
    ax.set_title(f"Thesis Figs. 7–8 — {short(method)}, h = {fmt(h, 3)} s, θ_m = φ_m = "
                 f"{np.degrees(amp):.3g}°, ε = {np.degrees(g['epsilon'].iloc[0]):.0f}°", fontsize=11)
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

    measured = []
    for fq in (2.0, 15.0, 20.0, 60.0):
        if f.min() <= fq <= f.max():
            v = np.interp(fq, f, drift)
            measured.append(f"drift at {fq:g} Hz: {v:+.4g} °/h")
    over = np.nonzero(np.abs(drift) >= LASER_GYRO_DEG_H)[0]
    if len(over):
        i = over[0]
        fx = f[i] if i == 0 else float(np.exp(np.interp(np.log(LASER_GYRO_DEG_H),
                                                      np.log(np.abs(drift[i - 1:i + 1])), np.log(f[i - 1:i + 1]))))
        measured.append(f"|drift| first reaches the assumed {LASER_GYRO_DEG_H:g} °/h at ≈ {fx:.3g} Hz")
    sign_change = np.nonzero(np.diff(np.sign(drift)) != 0)[0]
    if len(sign_change):
        i = sign_change[0]
        fz = f[i] - drift[i] * (f[i + 1] - f[i]) / (drift[i + 1] - drift[i])
        measured.append(f"drift changes sign at ≈ {fz:.3g} Hz (μ ≈ {2 * np.pi * fz * h:.3g}); "
                        "model (11) cannot follow the sign")
    bad11 = np.nonzero(res & (r11 > 0.10))[0]
    if len(bad11):
        measured.append(f"model (11) departs by more than 10 % from ≈ {f[bad11[0]]:.3g} Hz")
    if r13 is not None and res.any():
        low = res & (f <= 10)
        measured.append(f"model (13) as fitted (k = {m13e['k']:.4g}, g = {m13e['g']:.4g}): relative "
                        f"deviation {100 * np.nanmedian(r13[res]):.3g} % median, "
                        f"{100 * np.nanmax(r13[res]):.3g} % max"
                        + (f", {100 * np.nanmax(r13[low]):.3g} % max below 10 Hz" if low.any() else ""))
        measured.append(f"g (model 13: N, k of model 11 kept, g fitted to the residual) = "
                        f"{m13e['g']:.5g} vs thesis {THESIS_G_SAKS3H4:.4e} "
                        f"({100 * (m13e['g'] / THESIS_G_SAKS3H4 - 1):+.1f} %)")
    if src.has("fits5"):
        e5 = _fit_entry(src.yaml("fits5"), method)
        if e5 and e5.get("model13"):
            measured.append(f"g from the Fig. 5 sweep (θ_m = φ_m = {fmt(e5.get('amplitude'), 3)} rad, "
                            f"μ ≤ {fmt(e5['model13']['mu_range'][1], 3)}) = {e5['model13']['g']:.5g}")
    measured = [m for m in measured if m]
    caption = ("|drift| of yaw in °/h against the oscillation frequency (linear) with "
               "model (11) drift = k θ_m φ_m ω^{N+1} h^N (k, N fitted on μ ≤ "
               f"{fmt(e.get('fit_range_mu', [0, float('nan')])[1], 3)}) and model (13), which adds "
               "g θ_m φ_m ω^{N+3} h^{N+2} (N rounded and k kept from (11), g fitted to the residual "
               "over the whole range, as the thesis builds it). Filled "
               "markers drift > 0, open < 0. The red dotted line is an ASSUMED precision laser "
               f"gyro accuracy of {LASER_GYRO_DEG_H:g} °/h (the thesis names no number). Bottom: "
               "relative deviation of each model from the simulation.")
    return Output(figure=fig, measured=measured, caption=caption, config=tab.meta.get("config"))

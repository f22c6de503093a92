"""Fitted drift model (11)/(12) δ = k μ^N of every method in the all-methods sweep, beside
the same fit of its closed-form law (column ``delta_law``: second + fourth order in the
amplitudes, exact in μ)."""

from __future__ import annotations

import math

import numpy as np

from sinscli.report import thesis
from sinscli.report.format import alias_text, canonical, fmt, method, percent, short
from sinscli.report.registry import Output, Sources, parquet, table, yaml_artefact

#: tolerance on N when counting methods "of order 4" and matching the law's exponent
N_TOL = 0.1
#: tolerance on k / k law
K_TOL = 0.05


def _law_fit(g, lo: float, hi: float) -> tuple[float, float]:
    """N and k of the closed-form law δ_law over lo ≤ μ ≤ hi (NaN if < 2 points)."""
    mu = g["mu"].to_numpy(float)
    law = g["delta_law"].to_numpy(float) if "delta_law" in g.columns else np.full(len(g), np.nan)
    sel = np.isfinite(law) & (np.abs(law) > 0) & (mu >= lo) & (mu <= hi)
    if sel.sum() < 2:
        return math.nan, math.nan
    N, logk = np.polyfit(np.log(mu[sel]), np.log(np.abs(law[sel])), 1)
    return float(N), float(np.sign(np.median(law[sel])) * np.exp(logk))


@table("all_methods_fits", order=60,
       title="Fitted drift model (11)/(12) δ = k μ^N of every method",
       claim=thesis.ALL_FITS_CLAIM,
       sweep=parquet("all/sweep.parquet", "coning_sweep"),
       fits=yaml_artefact("all/sweep.fits.yaml", "coning_fits"))
def all_methods_fits(src: Sources) -> Output:
    import pandas as pd

    df = src.table("sweep").data
    fits = src.yaml("fits").get("fits") or {}
    # one row per (method, amplitude, ε) fit; the two columns are shown when they vary
    several = df["amplitude"].nunique() > 1 or df["epsilon"].nunique() > 1
    rows = []
    for name in dict.fromkeys(df["method"]):
        g = df[df["method"] == name]
        m = method(name)
        for e in fits.get(name) or [{}]:
            if e and "amplitude" in e:
                g2 = g[np.isclose(g["amplitude"], e["amplitude"]) & np.isclose(g["epsilon"], e["epsilon"])]
            else:
                g2 = g
            lo, hi = (e.get("fit_range_mu") or [g2["mu"].min(), g2["mu"].max()])
            n_law, k_law = _law_fit(g2, lo, hi)
            m13 = e.get("model13") or {}
            k = e.get("k", math.nan)
            row = {"method": name, "alias": alias_text(name)}
            if several:
                row.update({"amplitude": e.get("amplitude", math.nan),
                            "epsilon [deg]": math.degrees(e.get("epsilon", math.nan))})
            row.update({
                "equation": g["equation"].iloc[0] if "equation" in g.columns else "",
                "samples/update": getattr(m, "span", None),
                "order": getattr(m, "order", None),
                "N": e.get("N", math.nan), "k": k, "rms log10 resid": e.get("rms_log10_residual", math.nan),
                "points": e.get("points_used", 0),
                "N law": n_law, "k law": k_law,
                "k / k law": k / k_law if np.isfinite(k_law) and k_law != 0 else math.nan,
                "g (13)": m13.get("g", math.nan),
                "note": e.get("note", ""),
            })
            rows.append(row)
    out = pd.DataFrame(rows)
    measured = _measured(out)
    cfg = src.table("sweep").meta.get("config")
    fr = (cfg or {}).get("fit", {})
    caption = (f"δ = k μ^N fitted by log–log least squares on {fr.get('mu_min', '?')} ≤ μ ≤ "
               f"{fr.get('mu_max', '?')} (θ_m = φ_m, ε from the config); 'N law', 'k law' fit the "
               "closed-form small-amplitude law δ_law on the same range (blank where no law is "
               "derived); 'g (13)' is the coefficient of model (13) δ = k μ^N + g μ^{N+2}. "
               "samples/update = gyro samples per update (s-step). The law is of second order "
               "in the amplitudes: where a method's second-order drift is small, terms of "
               "fourth order in amplitude dominate at this sweep's amplitude and k / k law "
               "departs from 1 — the item 'Closed-form drift laws against the simulation' "
               "shows δ/δ_law per method and μ; the tests check every law at 1e-4 rad, where "
               "it holds to 1 %.")
    fmts = {"N": ".4f", "k": ".4g", "rms log10 resid": ".2g", "N law": ".4f", "k law": ".4g",
            "k / k law": ".4f", "g (13)": ".4g"}
    return Output(table=out, measured=measured, caption=caption, config=cfg, formats=fmts)


def _measured(out) -> list[str]:
    measured = []
    good = out[np.isfinite(out["N"].astype(float))]
    if len(good):
        ok4 = good[(good["N"] - thesis.THESIS_ORDER).abs() < N_TOL]
        measured.append(f"{len(good)} methods fitted; {len(ok4)} have N = "
                        f"{thesis.THESIS_ORDER} ± {N_TOL:g}")
    for key in (canonical(a) for a in (thesis.PANOV, thesis.SAKS3, thesis.SAKS4)):
        r = out[out["method"] == key]
        if len(r):
            r = r.iloc[0]
            measured.append(f"{short(key)}: N = {fmt(r['N'], 4)}, k = {fmt(r['k'], 4)}; "
                            f"law k = {fmt(r['k law'], 4)}")
    law = out[np.isfinite(out["N law"].astype(float))]
    if len(law):
        same = law[(law["N"] - law["N law"]).abs() < N_TOL]
        close = same[(same["k / k law"] - 1).abs() < K_TOL]
        measured.append(f"{len(law)} methods have a closed-form law; N matches it (±{N_TOL:g}) "
                        f"for {len(same)}, and k within {percent(K_TOL)} for {len(close)} of those")
        differ = law[(law["N"] - law["N law"]).abs() >= N_TOL]
        if len(differ):
            measured.append("fitted N differs from the exponent of the small-amplitude law "
                            "(the law is leading-order in amplitude and μ): " + ", ".join(
                                f"{r.method} (N {r.N:.2f} vs {r['N law']:.2f})"
                                for _, r in differ.iterrows()))
    return measured

"""Where the closed-form drift laws hold: δ/δ_law of every method in the all-methods sweep.

The laws (column ``delta_law``: :func:`sinscli.drift.law_table.delta_law_full`, to eighth
order in the amplitudes, in a sweep of schema version 3; second + fourth order in version
2, second alone in version 1 — :func:`sinscli.report.sweeps.law_order`) are exact in μ, so
at one amplitude a ratio δ/δ_law away from 1 at resolved points is the work of the
amplitude terms the law leaves out; the caption says which the table holds.
"""

from __future__ import annotations

import math

import numpy as np

from sinscli.errors import ArtefactError
from sinscli.report import thesis
from sinscli.report.format import canonical, fmt, fmt_short, percent, short
from sinscli.report.registry import Output, Sources, parquet, table
from sinscli.report.sweeps import facet_label, facets, fit_floor, law_order, resolved_rows

#: |δ/δ_law − 1| up to which the law describes the simulation
LAW_TOL = 0.10
#: μ (rad) at which the ratio is tabulated
MU_SHOWN = (0.01, 0.1, 1.0)
#: column: the largest μ at which the left-out terms exceed the law's term
OVER = "left-out terms > law up to μ"
#: a grid point stands for a tabulated μ within this factor
MU_MATCH = 1.05


def _at(mu, r, x) -> float:
    i = int(np.argmin(np.abs(np.log(mu / x)))) if len(mu) else None
    return float(r[i]) if i is not None and abs(math.log(mu[i] / x)) <= math.log(MU_MATCH) \
        else math.nan


def _taken_over_up_to(mu, r) -> float:
    """Largest μ at which the terms the law leaves out exceed the law's own term,
    |δ/δ_law − 1| > 1 (NaN if at none)."""
    over = np.nonzero(np.abs(r - 1) > 1)[0]
    return float(mu[over[-1]]) if len(over) else math.nan


@table("law_validity", order=65,
       title="Closed-form drift laws against the simulation: δ/δ_law per method",
       claim=thesis.LAW_CLAIM,
       sweep=parquet("all/sweep.parquet", "coning_sweep"))
def law_validity(src: Sources) -> Output:
    import pandas as pd

    tab = src.table("sweep")
    cfg = tab.meta.get("config") or {}
    floor = fit_floor(cfg)
    lo = float((cfg.get("fit") or {}).get("mu_min", 0.01))
    hi = float((cfg.get("fit") or {}).get("mu_max", 0.1))
    if "delta_law" not in tab.data.columns:
        raise ArtefactError("no column 'delta_law' (sweep written without laws)",
                            file=src.path("sweep"))
    order, left_out = law_order(tab.meta, "delta_law2" in tab.data.columns)
    with src.about("sweep"):
        groups = facets(tab.data, ("amplitude", "epsilon"))
    rows, measured = [], []
    for key, df in groups:
        prefix = f"{facet_label(key)}: " if len(groups) > 1 else ""
        facet_rows = []
        for name in dict.fromkeys(df["method"]):
            g = df[df["method"] == name].sort_values("mu")
            law = g["delta_law"].to_numpy(float)
            sel = resolved_rows(g, floor) & np.isfinite(law) & (law != 0)
            mu = g["mu"].to_numpy(float)[sel]
            r = g["delta"].to_numpy(float)[sel] / law[sel]
            in_fit = (mu >= lo) & (mu <= hi)
            row = {"method": name}
            if len(groups) > 1:
                row.update({"amplitude": key["amplitude"],
                            "epsilon [deg]": math.degrees(key["epsilon"])})
            row.update({f"δ/δ_law at μ = {x:g}": _at(mu, r, x) for x in MU_SHOWN})
            row.update({"median δ/δ_law (fit range)": float(np.median(r[in_fit]))
                        if in_fit.any() else math.nan,
                        OVER: _taken_over_up_to(mu, r),
                        "resolved points": int(sel.sum())})
            facet_rows.append(row)
        rows += facet_rows
        measured += [prefix + m for m in _measured(facet_rows, key, lo, hi, left_out)]
    out = pd.DataFrame(rows)
    fmts = {c: ".4g" for c in out.columns if c not in ("method", "resolved points")}
    caption = (f"δ (simulated) over δ_law (closed-form, {order} order in the amplitudes, exact "
               f"in μ) at the resolved points of the all-methods sweep; the ratio at μ = "
               f"{', '.join(f'{x:g}' for x in MU_SHOWN)} (blank where the grid has no such "
               f"point), its median over the fit range {lo:g} ≤ μ ≤ {hi:g}, and the smallest μ "
               f"from which every resolved point is within {percent(LAW_TOL)} of the law (blank: "
               f"not even at the largest μ). A ratio far from 1 means the {left_out}-order amplitude "
               "terms the law leaves out dominate at this amplitude: where the method's "
               "lower-order drift is small, they are of lower order in μ and take over at small μ.")
    return Output(table=out, measured=measured, caption=caption, config=cfg, formats=fmts)


def _measured(rows, key, lo, hi, left_out: str = "sixth") -> list[str]:
    """With δ = δ_law + δ_rest: |r − 1| = |δ_rest / δ_law|; the left-out terms matter where
    it exceeds LAW_TOL and take over where it exceeds 1 (r > 2 or r < 0)."""
    med = "median δ/δ_law (fit range)"
    judged = [r for r in rows if np.isfinite(r[med])]
    within = [r for r in judged if abs(r[med] - 1) <= LAW_TOL]
    matter = [r for r in judged if LAW_TOL < abs(r[med] - 1) <= 1]
    over = [r for r in judged if abs(r[med] - 1) > 1]
    amp = fmt(key["amplitude"], 3)
    out = [f"at θ_m = φ_m = {amp} rad the law is within {percent(LAW_TOL)} of the simulation "
           f"(median δ/δ_law over {lo:g} ≤ μ ≤ {hi:g}) for {len(within)} of {len(judged)} methods"]

    def listing(rs):
        return "; ".join(f"{r['method']} {fmt_short(r[med], 3)}{_upto(r[OVER])}"
                         for r in rs)

    if over:
        out.append(f"the {left_out}-order amplitude terms take over (larger than the law's term: "
                   f"median δ/δ_law > 2 or < 0) for {len(over)} methods: " + listing(over))
    if matter:
        out.append(f"they matter (δ/δ_law off 1 by {percent(LAW_TOL)}…100 %) for {len(matter)} "
                   "methods: " + listing(matter))
    saks4 = canonical(thesis.SAKS4)
    for r in rows:
        if r["method"] == saks4:
            out.append(f"{short(saks4)}: δ/δ_law = " + ", ".join(
                f"{fmt_short(r[f'δ/δ_law at μ = {x:g}'], 3)} at μ = {x:g}" for x in MU_SHOWN))
    return out


def _upto(mu: float) -> str:
    return f" (left-out terms > law up to μ = {fmt(mu, 3)})" if np.isfinite(mu) else ""

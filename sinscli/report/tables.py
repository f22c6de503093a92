"""Report tables: fitted drift models of every method, and thesis Tables 1–2 (calibration).

Calibration study layout
------------------------
The calibration study artefacts (YAML, ``kind: calibration_study``, anywhere under
``calibration/`` in the run folder, one per triad, written by ``sinscli calibrate
--study``) are read by ONE function, :func:`calibration_rows`, which turns a document into
flat rows ``(triad, method, factor, mean, rms, units)``. Adapt that function if the study's
layout changes. The layout it reads (as written by :mod:`sinscli.calibration.study`)::

    kind: calibration_study
    version: 1
    config_file: configs/thesis/calibration_gyro_rl28.yaml
    seed: 1
    triad: gyro                   # accel | gyro
    runs: 200                     # Monte Carlo runs per case
    units: {error: rad/s, ...}    # converted to °/s for the comparison with the thesis
    methods:
      single_axis:                # method label
        method: single_axis       # estimator name, matched loosely to the thesis's methods
        cases:                    # one instrument or stand factor at a time, plus 'all'
          bias_instability:         {mean: ..., rms: ...}
          scale_factor_instability: {mean: ..., rms: ...}
          noise:                    {mean: ..., rms: ...}
          all:                      {mean: ..., rms: ...}    # every factor together
          positioning: {...}        # stand factors: not in the thesis's tables, not shown
        totals_rms: {thesis_factors: ...}   # geometric sum of the three thesis factors
      spatial: {...}

Any other document is read leniently (:func:`_rows_generic`): any nesting of mappings and
lists, leaves are mappings with an RMS key (``rms``, ``err_rms``, ...), and the keys (or
``triad``/``method``/``factor`` fields) on the way name triad, method and factor.
"""

from __future__ import annotations

import math
import re

import numpy as np

from sinscli.errors import ArtefactError
from sinscli.report.registry import Output, Sources, parquet, table, yaml_artefact

# --- thesis Tables 1 and 2 (thesis digest §2) ---------------------------------------------

FACTORS = ("bias instability", "scale-factor instability", "random noise")
TOTAL = "total (geometric sum of the three)"
ALL_TOGETHER = "all factors simulated together"

#: RMS of the method error per single factor, as printed in the thesis
THESIS_TABLES = {
    "accel": {
        "units": "m/s^2",
        "methods": {"test rotations": (1.4104e-5, 1.3488e-5, 9.7663e-4),
                    "spatial": (1.8804e-5, 2.8420e-5, 12.8182e-4)},
        "totals": {"test rotations": 9.7643e-4, "spatial": 12.8210e-4},
    },
    "gyro": {
        "units": "deg/s",
        "methods": {"single-axis": (1.6098e-4, 4.4332e-6, 3.0121e-4),
                    "spatial": (1.0628e-4, 1.4812e-5, 1.9322e-4)},
        "totals": {"single-axis": 3.4155e-4, "spatial": 2.2102e-4},
    },
}

_TRIADS = (("accel", re.compile(r"acc")), ("gyro", re.compile(r"gyr")))
_METHODS = (("spatial", re.compile(r"spatial")),
            ("single-axis", re.compile(r"single|one.?axis|rotary")),
            ("test rotations", re.compile(r"test|rotations")))
_FACTOR_RE = (("bias instability", re.compile(r"bias")),
              ("scale-factor instability", re.compile(r"scale")),
              ("random noise", re.compile(r"noise")),
              (TOTAL, re.compile(r"total|thesis_factors")),
              (ALL_TOGETHER, re.compile(r"^all$|simulated_all")))
_RMS_KEYS = ("rms", "err_rms", "rms_error", "rms_err")
_MEAN_KEYS = ("mean", "err_mean", "mean_error", "mean_err")


def _match(text, table):
    t = str(text).lower()
    for name, rx in table:
        if rx.search(t):
            return name
    return None


def _num(d: dict, keys) -> float:
    k = next((k for k in keys if isinstance(d.get(k), (int, float))), None)
    return float(d[k]) if k is not None else math.nan


def calibration_rows(doc: dict) -> list[dict]:
    """Flatten a calibration_study document into rows
    ``{triad, method, factor, mean, rms, units, label}`` (see the module docstring).

    ``method`` is the thesis's name where one matches ("test rotations", "single-axis",
    "spatial"), else the study's label; ``factor`` is one of :data:`FACTORS`,
    :data:`TOTAL` or :data:`ALL_TOGETHER`. The only place that knows the layout.
    """
    if isinstance(doc.get("triad"), str) and isinstance(doc.get("methods"), dict):
        return _rows_study(doc)
    return _rows_generic(doc)


def _rows_study(doc: dict) -> list[dict]:
    triad = _match(doc["triad"], _TRIADS)
    if triad is None:
        return []
    units = doc.get("units")
    units = units.get("error") if isinstance(units, dict) else units
    units = units if isinstance(units, str) else ("m/s^2" if triad == "accel" else "rad/s")
    rows = []
    for label, ms in doc["methods"].items():
        if not isinstance(ms, dict):
            continue
        method = _match(ms.get("method", label), _METHODS) or str(label)
        for case, st in (ms.get("cases") or {}).items():
            factor = _match(case, _FACTOR_RE)
            if factor is None or factor == TOTAL or not isinstance(st, dict):
                continue
            rows.append({"triad": triad, "method": method, "factor": factor, "units": units,
                         "rms": _num(st, _RMS_KEYS), "mean": _num(st, _MEAN_KEYS),
                         "label": str(label)})
        tot = (ms.get("totals_rms") or {}).get("thesis_factors")
        if isinstance(tot, (int, float)):
            rows.append({"triad": triad, "method": method, "factor": TOTAL, "units": units,
                         "rms": float(tot), "mean": math.nan, "label": str(label)})
    return rows


def _rows_generic(doc: dict) -> list[dict]:
    rows: list[dict] = []

    def walk(node, ctx):
        if isinstance(node, list):
            for v in node:
                walk(v, ctx)
            return
        if not isinstance(node, dict):
            return
        ctx = dict(ctx)
        if isinstance(node.get("units"), str):
            ctx["units"] = node["units"]
        for key in ("triad", "method", "factor"):
            if isinstance(node.get(key), str):
                ctx[key] = node[key]
        if np.isfinite(_num(node, _RMS_KEYS)):
            rows.append({**ctx, "rms": _num(node, _RMS_KEYS), "mean": _num(node, _MEAN_KEYS)})
        for key, value in node.items():
            if isinstance(value, (dict, list)):
                sub = dict(ctx)
                if "triad" not in ctx and _match(key, _TRIADS):
                    sub["triad"] = key
                elif "method" not in ctx and _match(key, _METHODS):
                    sub["method"] = key
                elif "factor" not in ctx and _match(key, _FACTOR_RE):
                    sub["factor"] = key
                walk(value, sub)

    walk({k: v for k, v in doc.items() if k not in ("config", "kind", "version", "reference")}, {})
    out = []
    for r in rows:
        triad = _match(r.get("triad", ""), _TRIADS)
        factor = _match(r.get("factor", ""), _FACTOR_RE)
        if triad is None or factor is None or not r.get("method"):
            continue
        method = _match(r["method"], _METHODS) or str(r["method"])
        units = r.get("units") or ("m/s^2" if triad == "accel" else "rad/s")
        out.append({"triad": triad, "method": method, "factor": factor, "mean": r["mean"],
                    "rms": r["rms"], "units": units, "label": str(r["method"])})
    return out


def _has_triad(triad: str):
    def accept(doc: dict) -> bool:
        return any(r["triad"] == triad for r in calibration_rows(doc))
    return accept


_TO_DEG_S = {"rad/s": 180 / math.pi, "deg/s": 1.0, "°/s": 1.0, "deg/h": 1 / 3600,
             "°/h": 1 / 3600}


def _study_config(doc: dict, src: Sources) -> dict:
    """The study's config: embedded, or the file named by 'config_file' (if it is there)."""
    info = {k: doc[k] for k in ("study", "triad", "runs", "seed", "command", "config_file")
            if k in doc}
    if isinstance(doc.get("config"), dict):
        return {**info, "config": doc["config"]}
    cf = doc.get("config_file")
    if cf:
        from pathlib import Path

        from sinscli.io import read_yaml

        for cand in (Path(cf), src.run_dir.parent.parent / cf):
            if cand.is_file():
                try:
                    return {**info, "config": read_yaml(cand, error=ArtefactError)}
                except ArtefactError:
                    break
    return info


def _calibration_table(src: Sources, triad: str) -> Output:
    import pandas as pd

    doc = src.yaml("study")
    where = src.path("study")
    rows = [r for r in calibration_rows(doc) if r["triad"] == triad]
    if not rows:
        raise ArtefactError(f"{where}: no {triad} results found in the calibration_study "
                            "layout (see sinscli.report.tables.calibration_rows)")
    thesis = THESIS_TABLES[triad]
    units = thesis["units"]
    ours: dict[tuple[str, str], dict] = {}
    labels: dict[str, str] = {}
    for r in rows:
        scale = 1.0
        if triad == "gyro":
            if r["units"] not in _TO_DEG_S:
                raise ArtefactError(f"{where}: gyro error units {r['units']!r} not understood")
            scale = _TO_DEG_S[r["units"]]
        elif r["units"] not in ("m/s^2", "m/s²"):
            raise ArtefactError(f"{where}: accelerometer error units {r['units']!r}, "
                                "expected m/s^2")
        ours[(r["method"], r["factor"])] = {"rms": r["rms"] * scale, "mean": r["mean"] * scale}
        labels[r["method"]] = r["label"]

    found = list(dict.fromkeys(r["method"] for r in rows))
    methods = list(thesis["methods"]) + [m for m in found if m not in thesis["methods"]]
    out, measured, notes = [], [], []
    totals = {}
    for m in methods:
        th = dict(zip(FACTORS, thesis["methods"].get(m, (math.nan,) * 3)))
        th_sum = math.sqrt(sum(v * v for v in th.values())) if m in thesis["methods"] else math.nan
        name = m if labels.get(m, m) in (m, m.replace(" ", "_"), m.replace("-", "_")) \
            else f"{m} ({labels[m]})"
        for f in FACTORS:
            o = ours.get((m, f), {})
            out.append({"method": name, "factor": f, "thesis_rms": th[f],
                        "ours_rms": o.get("rms", math.nan), "ours_mean": o.get("mean", math.nan)})
        ours_f = [ours.get((m, f), {}).get("rms", math.nan) for f in FACTORS]
        ours_sum = math.sqrt(sum(v * v for v in ours_f)) if all(np.isfinite(ours_f)) else math.nan
        tot = ours.get((m, TOTAL), {}).get("rms", ours_sum)
        totals[m] = (thesis["totals"].get(m, math.nan), th_sum, tot)
        out.append({"method": name, "factor": "total as printed in the thesis",
                    "thesis_rms": thesis["totals"].get(m, math.nan), "ours_rms": math.nan,
                    "ours_mean": math.nan})
        out.append({"method": name, "factor": TOTAL, "thesis_rms": th_sum, "ours_rms": tot,
                    "ours_mean": math.nan})
        if (m, ALL_TOGETHER) in ours:
            o = ours[(m, ALL_TOGETHER)]
            out.append({"method": name, "factor": ALL_TOGETHER + " (stand and sensor)",
                        "thesis_rms": math.nan, "ours_rms": o["rms"], "ours_mean": o["mean"]})
        if m in thesis["methods"] and not any((m, f) in ours for f in FACTORS):
            notes.append(f"thesis method {m!r} not found in {where.name}")
    df = pd.DataFrame(out)
    with np.errstate(divide="ignore", invalid="ignore"):
        df["ours/thesis"] = df["ours_rms"] / df["thesis_rms"]
    df = df.rename(columns={"thesis_rms": f"thesis RMS [{units}]",
                            "ours_rms": f"ours RMS [{units}]",
                            "ours_mean": f"ours mean [{units}]"})
    ref = "test rotations" if triad == "accel" else "single-axis"
    if "spatial" in totals and ref in totals:
        pr = 100 * (totals["spatial"][0] / totals[ref][0] - 1)
        ps = 100 * (totals["spatial"][1] / totals[ref][1] - 1)
        po = 100 * (totals["spatial"][2] / totals[ref][2] - 1)
        measured.append(f"spatial total vs {ref}, (spatial − {ref}) / {ref}: thesis printed "
                        f"totals {pr:+.1f} %, geometric sums of the thesis's factors {ps:+.1f} %, "
                        f"ours {po:+.1f} %")
        def rel_larger(a, b):   # the difference relative to the larger total
            return 100 * abs(a - b) / max(a, b) if np.isfinite(a) and np.isfinite(b) else math.nan
        measured.append(f"|difference| relative to the larger total (the convention that "
                        f"reproduces the thesis's 23.8 % for accelerometers): thesis printed "
                        f"{rel_larger(totals['spatial'][0], totals[ref][0]):.1f} %, ours "
                        f"{rel_larger(totals['spatial'][2], totals[ref][2]):.1f} %, spatial "
                        + ("larger" if totals["spatial"][2] > totals[ref][2] else "smaller")
                        + " in ours")
    for m in thesis["methods"]:
        pr, gs, _ = totals[m]
        measured.append(f"thesis {m}: printed total {pr:.5g}, geometric sum of its factors "
                        f"{gs:.5g} {units} ({100 * (pr / gs - 1):+.2f} %)")
    runs = doc.get("runs")
    caption = (f"RMS of the method error (calibrated signals − modelled true projections) over "
               f"the Monte Carlo runs{f' ({runs} per case)' if runs else ''}, one instrument "
               f"factor at a time, in {units}"
               + (" (ours converted from rad/s)" if triad == "gyro" else "")
               + ". Thesis factor magnitudes as printed: "
               + ("bias instability '50 ppm' (likely 50 µg), scale-factor instability 146 ppm, "
                  "noise exponent unreadable." if triad == "accel" else
                  "bias instability 0.005 °/h, scale-factor instability 3 ppm, noise unreadable.")
               + f" The '{TOTAL}' row recomputes √(Σ factor²) for the thesis too rather than "
                 "copy its printed total.")
    return Output(table=df, measured=measured, caption=caption, config=_study_config(doc, src),
                  notes=notes, formats={c: (".3f" if c == "ours/thesis" else ".4e")
                                        for c in df.columns if c not in ("method", "factor")})


@table("table1_calibration_accelerometers", order=70,
       title="Thesis Table 1 — accuracy of accelerometer calibration (test rotations vs spatial)",
       claim="AKS-05 accelerometers: the spatial method's total error is 23.8 % larger than "
             "that of the test rotations (totals 12.8210e-4 vs 9.7643e-4 m/s²).",
       study=yaml_artefact("calibration/**/*.yaml", "calibration_study",
                           accept=_has_triad("accel")))
def table1(src: Sources) -> Output:
    return _calibration_table(src, "accel")


@table("table2_calibration_gyros", order=71,
       title="Thesis Table 2 — accuracy of gyro calibration (single-axis vs spatial)",
       claim="RL-28 ring laser gyros: the spatial method's total error is 35.8 % smaller than "
             "that of the single-axis rotary-stand method (totals 2.2102e-4 vs 3.4155e-4 °/s).",
       study=yaml_artefact("calibration/**/*.yaml", "calibration_study",
                           accept=_has_triad("gyro")))
def table2(src: Sources) -> Output:
    return _calibration_table(src, "gyro")


# --- all methods: fitted N and k ----------------------------------------------------------

def _law_fit(g, lo: float, hi: float):
    """N and k of the closed-form small-amplitude law over the fit range (NaN if none)."""
    mu = g["mu"].to_numpy(float)
    law = g["delta_law"].to_numpy(float) if "delta_law" in g.columns else np.full(len(g), np.nan)
    sel = np.isfinite(law) & (np.abs(law) > 0) & (mu >= lo) & (mu <= hi)
    if sel.sum() < 2:
        return math.nan, math.nan
    N, logk = np.polyfit(np.log(mu[sel]), np.log(np.abs(law[sel])), 1)
    return float(N), float(np.sign(np.median(law[sel])) * np.exp(logk))


@table("all_methods_fits", order=60,
       title="Fitted drift model (11)/(12) δ = k μ^N of every method",
       claim="Model (11)/(12): δ = k μ^N with N the method's order and k a constant, both "
             "found by fitting simulated drifts over μ. The thesis's Panov method, SAKS3h4 and "
             "SAKS4h4 are 4th order (N = 4).",
       sweep=parquet("all/sweep.parquet", "coning_sweep"),
       fits=yaml_artefact("all/sweep.fits.yaml", "coning_fits"))
def all_methods_fits(src: Sources) -> Output:
    import pandas as pd

    from sinscli.report.figures_coning import _method, short

    df = src.table("sweep").data
    fits = src.yaml("fits").get("fits") or {}
    rows = []
    for name in dict.fromkeys(df["method"]):
        g = df[df["method"] == name]
        m = _method(name)
        for e in fits.get(name) or [{}]:
            if e and "amplitude" in e:
                g2 = g[np.isclose(g["amplitude"], e["amplitude"]) & np.isclose(g["epsilon"], e["epsilon"])]
            else:
                g2 = g
            lo, hi = (e.get("fit_range_mu") or [g2["mu"].min(), g2["mu"].max()])
            n_law, k_law = _law_fit(g2, lo, hi)
            m13 = e.get("model13") or {}
            k = e.get("k", math.nan)
            rows.append({
                "method": name, "alias": _alias(m),
                "equation": g["equation"].iloc[0] if "equation" in g.columns else "",
                "samples/update": getattr(m, "span", None), "order": getattr(m, "order", None),
                "N": e.get("N", math.nan), "k": k, "rms log10 resid": e.get("rms_log10_residual", math.nan),
                "points": e.get("points_used", 0),
                "N law": n_law, "k law": k_law,
                "k / k law": k / k_law if np.isfinite(k_law) and k_law != 0 else math.nan,
                "g (13)": m13.get("g", math.nan),
                "note": e.get("note", ""),
            })
    out = pd.DataFrame(rows)
    measured = []
    good = out[np.isfinite(out["N"].astype(float))]
    if len(good):
        ok4 = good[(good["N"] - 4).abs() < 0.1]
        measured.append(f"{len(good)} methods fitted; {len(ok4)} have N = 4 ± 0.1")
    for key in ("bortz-2sample", "poisson-picard-s3n4", "poisson-picard-s4n4"):
        r = out[out["method"] == key]
        if len(r):
            r = r.iloc[0]
            measured.append(f"{short(key) if short(key) != key else key}: N = {fmt_g(r['N'], 4)}, "
                            f"k = {fmt_g(r['k'], 4)}; law k = {fmt_g(r['k law'], 4)}")
    law = out[np.isfinite(out["N law"].astype(float))]
    if len(law):
        same = law[(law["N"] - law["N law"]).abs() < 0.1]
        close = same[(same["k / k law"] - 1).abs() < 0.05]
        measured.append(f"{len(law)} methods have a closed-form law; N matches it (±0.1) for "
                        f"{len(same)}, and k within 5 % for {len(close)} of those")
        differ = law[(law["N"] - law["N law"]).abs() >= 0.1]
        if len(differ):
            measured.append("fitted N differs from the exponent of the small-amplitude law "
                            "(the law is leading-order in amplitude and μ): " + ", ".join(
                                f"{r.method} (N {r.N:.2f} vs {r['N law']:.2f})"
                                for _, r in differ.iterrows()))
    cfg = src.table("sweep").meta.get("config")
    fr = (cfg or {}).get("fit", {})
    caption = (f"δ = k μ^N fitted by log–log least squares on {fr.get('mu_min', '?')} ≤ μ ≤ "
               f"{fr.get('mu_max', '?')} (θ_m = φ_m, ε from the config); 'N law', 'k law' fit the "
               "closed-form small-amplitude law δ_law on the same range (blank where no law is "
               "derived); 'g (13)' is the coefficient of model (13) δ = k μ^N + g μ^{N+2}. "
               "samples/update = gyro samples per update (s-step). The law is of second order "
               "in the amplitudes: where a method's second-order drift is small (Picard n = 2, 3; "
               "SAKS4h4, whose law is O(μ⁶)), terms of fourth order in amplitude dominate at "
               "this sweep's amplitude and k / k law departs from 1; the tests check every law "
               "at 1e-4 rad, where it holds to 1 %.")
    fmts = {"N": ".4f", "k": ".4g", "rms log10 resid": ".2g", "N law": ".4f", "k law": ".4g",
            "k / k law": ".4f", "g (13)": ".4g"}
    return Output(table=out, measured=measured, caption=caption, config=cfg, formats=fmts)


def _alias(m) -> str:
    if m is None:
        return ""
    if "panov-standin" in m.aliases:
        return "Panov stand-in"
    return ", ".join(m.aliases)


def fmt_g(x, digits=4) -> str:
    try:
        x = float(x)
    except (TypeError, ValueError):
        return str(x)
    return f"{x:.{digits}g}" if np.isfinite(x) else "n/a"

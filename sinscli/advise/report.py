"""The advice as text, YAML, Parquet and a log–log figure."""

from __future__ import annotations

import numpy as np

from sinscli.io.schemas import Column, Schema, register_schema
from sinscli.io.yaml_io import YamlKind, register_yaml_kind

#: `sinscli advise --table`: one row per (method, rate, compensated)
OPTIONS = register_schema(Schema(
    name="advise_options", version=1,
    columns=(Column("method", ("-",), kind="str"), Column("alias", ("-",), kind="str"),
             Column("rate_hz", ("Hz",)), Column("compensated", ("-",), kind="int"),
             Column("drift_deg_h", ("deg/h",)), Column("bound_deg_h", ("deg/h",)),
             Column("margin", ("-",)), Column("in_range", ("-",), kind="int"),
             Column("meets", ("-",), kind="int"), Column("law_order", ("-",), kind="int"),
             Column("ns_per_sample", ("ns",)), Column("core_pct", ("%",)),
             Column("pareto", ("-",), kind="int")),
    nan_ok=("ns_per_sample", "core_pct")))
UNITS = OPTIONS.units()


def label(row) -> str:
    name = row["alias"] or row["method"]
    return name + (" + compensation" if row["compensated"] else "")


def advice_line(adv) -> str:
    """The advice in one line."""
    if adv.best is not None:
        b = adv.best
        return (f"advice: {label(b)} at {b['rate_hz']:g} Hz: drift {b['drift_deg_h']:.3g} deg/h "
                f"(bound {b['bound_deg_h']:.3g}, budget {adv.budget_deg_h:.3g}, margin "
                f"{b['margin']:.3g}x), {b['ns_per_sample']:.3g} ns/sample = "
                f"{b['core_pct']:.3g} % of a core")
    c = adv.closest
    text = (f"no method meets {adv.budget_deg_h:.3g} deg/h at the rates given; closest "
            f"{label(c)} at {c['rate_hz']:g} Hz: bound {c['bound_deg_h']:.3g} deg/h "
            f"({1 / c['margin']:.3g}x the budget)")
    if adv.needed is not None and len(adv.needed):
        n = adv.needed.iloc[0]
        text += (f"; it needs {label({'alias': '', **n})} at {n['rate_hz']:.4g} Hz "
                 f"({n['core_pct']:.3g} % of a core)")
    else:
        text += f"; no method meets it below {1e6:g} Hz"
    return text


def table_text(df, rows: int | None = None) -> str:
    """A fixed-width text table of options."""
    head = (f"{'method':<28} {'rate Hz':>8} {'comp':>4} {'drift deg/h':>12} "
            f"{'bound deg/h':>12} {'margin':>9} {'ns/sample':>10} {'% core':>8}")
    lines = [head]
    for _, r in (df if rows is None else df.head(rows)).iterrows():
        lines.append(f"{(r['alias'] or r['method']):<28} {r['rate_hz']:>8g} "
                     f"{'yes' if r['compensated'] else 'no':>4} {r['drift_deg_h']:>12.3e} "
                     f"{r['bound_deg_h']:>12.3e} {r['margin']:>9.3g} "
                     f"{r['ns_per_sample']:>10.3g} {r['core_pct']:>8.3g}")
    return "\n".join(lines)


def _table(adv):
    df = adv.options.copy()
    front = set(zip(adv.pareto["method"], adv.pareto["rate_hz"], adv.pareto["compensated"]))
    df["pareto"] = [int((m, r, c) in front) for m, r, c in
                    zip(df["method"], df["rate_hz"], df["compensated"])]
    df["compensated"] = df["compensated"].astype(int)
    df["meets"] = df["meets"].astype(int)
    df["in_range"] = df["in_range"].astype(int)
    df["margin"] = df["margin"].replace(np.inf, 1e300)
    return df


def write_parquet(path, adv, meta: dict, force: bool = False):
    from sinscli.io.parquet import write_table

    return write_table(path, _table(adv), OPTIONS, UNITS, meta, force=force)


def _rec(row) -> dict:
    return {"method": row["method"], "alias": row["alias"] or None,
            "rate_hz": float(row["rate_hz"]), "compensated": bool(row["compensated"]),
            "drift_deg_h": float(row["drift_deg_h"]), "bound_deg_h": float(row["bound_deg_h"]),
            "margin": float(row["margin"]), "ns_per_sample": float(row["ns_per_sample"]),
            "core_pct": float(row["core_pct"])}


def body(adv, env, costs, extra: dict | None = None) -> dict:
    """The YAML body of ``kind: advise``."""
    out = {"budget_deg_h": adv.budget_deg_h,
           "components": [{"theta_rad": c.theta, "phi_rad": c.phi,
                           "frequency_hz": c.frequency_hz, "epsilon_rad": c.epsilon}
                          for c in env.components],
           "components_from": "psd bands" if env.psd is not None else "components",
           "dominant_component": adv.dominant, "law_tolerance": env.law_tolerance,
           "rates_hz": list(env.rates_hz), "costs": {"source": costs.source,
                                                     "machine": costs.machine},
           "advice": advice_line(adv),
           "best": _rec(adv.best) if adv.best is not None else None,
           "closest": _rec(adv.closest),
           "pareto": [_rec(r) for _, r in adv.pareto.iterrows()]}
    if adv.needed is not None:
        out["needed"] = [{"method": r["method"], "compensated": bool(r["compensated"]),
                          "rate_hz": float(r["rate_hz"]), "core_pct": float(r["core_pct"])}
                         for _, r in adv.needed.head(10).iterrows()]
    out.update(extra or {})
    return out


def figure(path, adv, title: str = ""):
    """Log–log cost (% of a core) against bound (°/h): every option grey, the Pareto
    front joined, the budget dashed, the advice circled."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    o = adv.options[np.isfinite(adv.options["core_pct"]) & (adv.options["bound_deg_h"] > 0)]
    fig, ax = plt.subplots(figsize=(9.5, 5.0))
    for comp, mk in ((False, "o"), (True, "^")):
        s = o[(o["compensated"] == comp) & o["in_range"]]
        ax.scatter(s["core_pct"], s["bound_deg_h"], s=10, marker=mk, color="0.6",
                   label="with compensation" if comp else "options")
    s = o[~o["in_range"]]
    ax.scatter(s["core_pct"], s["bound_deg_h"], s=12, marker="x", color="0.8", lw=0.8,
               label="out of the laws' range")
    p = adv.pareto[adv.pareto["bound_deg_h"] > 0]
    ax.step(p["core_pct"], p["bound_deg_h"], where="post", color="C0", lw=1.2)
    ax.scatter(p["core_pct"], p["bound_deg_h"], s=18, color="C0", label="Pareto front",
               zorder=3)
    ax.axhline(adv.budget_deg_h, color="C3", ls="--", lw=1, label="budget")
    if adv.best is not None:
        b = adv.best
        ax.scatter([b["core_pct"]], [b["bound_deg_h"]], s=120, facecolors="none",
                   edgecolors="C3", lw=1.5, zorder=4,
                   label=f"advice: {label(b)} @ {b['rate_hz']:g} Hz")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("cost, % of one core")
    ax.set_ylabel("drift bound, deg/h")
    ax.set_title("sinscli advise: cost against drift bound" + (f", {title}" if title else ""))
    ax.grid(True, which="both", lw=0.3)
    # outside the axes: the front runs through every corner of them
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    fig.tight_layout()
    from pathlib import Path

    from sinscli.io import atomic_path

    with atomic_path(path, force=True) as tmp:      # the set's member: all files or none
        fig.savefig(tmp, dpi=110, format=Path(path).suffix.lstrip(".") or "png")
    plt.close(fig)


# `sinscli advise -o`: the advice, the Pareto front, and what was verified
register_yaml_kind(YamlKind("advise", required=(
    "budget_deg_h", "components", "advice", "closest", "pareto")))

"""The two-term drift law (second + fourth order in the amplitudes, exact in μ;
:mod:`sinscli.drift.laws_fourth`) against the simulation: per method family at 0.1 rad
(the all-methods sweep), and the range of amplitude in which it holds to 1 % (the sweep
of every method at nine amplitudes and three phases, ``configs/thesis/law_amplitude.yaml``)."""

from __future__ import annotations

import math

import numpy as np

from sinscli.errors import ArtefactError
from sinscli.report import thesis
from sinscli.report.format import fmt, method, percent
from sinscli.report.plotting import new_figure
from sinscli.report.registry import Output, Sources, figure, parquet, table
from sinscli.report.sweeps import fit_floor, law_order, resolved_rows

#: the two-term law "holds" where |δ/δ_law − 1| ≤ this
TOL = 0.01
#: μ range judged in the amplitude table (the tests' range)
MU_RANGE = (0.01, 0.5)
#: a point is near a resonance when some nκ (n ≤ 4, κ = span·μ) is within this of a
#: nonzero multiple of 2π: the per-update error's n-th harmonic then changes little from
#: one update to the next, and a 20-period record does not average it out — the measured
#: slope is not yet the phase average the law gives (seen converging only over hundreds of
#: periods, tests/test_drift_fourth.py); such points are not judged
NEAR_RESONANCE = 0.35


def near_resonance(span: int, mu) -> np.ndarray:
    kappa = span * np.asarray(mu, dtype=float)
    out = np.zeros(kappa.shape, dtype=bool)
    for n in (1, 2, 3, 4):
        m = np.round(n * kappa / (2 * np.pi))
        out |= (m >= 1) & (np.abs(n * kappa - 2 * np.pi * m) < NEAR_RESONANCE)
    return out


def _laws(df):
    for col in ("delta_law", "delta_law2"):
        if col not in df.columns:
            raise ArtefactError(f"no column {col!r} (a sweep written before the "
                                "fourth-order law, coning_sweep version < 2)")
    return df["delta_law"].to_numpy(float), df["delta_law2"].to_numpy(float)


def _family(name) -> str:
    m = method(name)
    return (m.family or m.equation) if m is not None else "other"


@figure("law_fourth_vs_simulation", order=66,
        title="Drift laws of second and of second + fourth order in the amplitudes against "
              "the simulation at 0.1 rad, per method family",
        claim=thesis.LAW4_CLAIM,
        sweep=parquet("all/sweep.parquet", "coning_sweep"))
def law_fourth_vs_simulation(src: Sources) -> Output:
    tab = src.table("sweep")
    df = tab.data
    with src.about("sweep"):
        law4, law2 = _laws(df)
    df = df.assign(_law4=law4, _law2=law2, _family=[_family(n) for n in df["method"]])
    order, left_out = law_order(tab.meta)
    floor = fit_floor(tab.meta.get("config"))
    families = list(dict.fromkeys(df["_family"]))
    cols = min(3, len(families))
    rows_n = math.ceil(len(families) / cols)
    fig = new_figure(4.0 * cols, 3.3 * rows_n + 0.6)
    axes = np.atleast_1d(fig.subplots(rows_n, cols, sharex=True, sharey=True, squeeze=False)).ravel()
    measured = []
    for ax, fam in zip(axes, families):
        part = df[df["_family"] == fam]
        worst2, worst4, n_ok, n_all = 0.0, 0.0, 0, 0
        names = list(dict.fromkeys(part["method"]))
        for i, name in enumerate(names):
            g = part[part["method"] == name].sort_values("mu")
            sel = resolved_rows(g, floor) & np.isfinite(g["_law4"].to_numpy(float))
            mu = g["mu"].to_numpy(float)[sel]
            d = g["delta"].to_numpy(float)[sel]
            with np.errstate(divide="ignore", invalid="ignore"):
                e2 = np.abs(d / g["_law2"].to_numpy(float)[sel] - 1)
                e4 = np.abs(d / g["_law4"].to_numpy(float)[sel] - 1)
            colour = f"C{i % 10}"
            ax.plot(mu, np.maximum(e2, 1e-7), color=colour, ls=":", lw=0.9)
            ax.plot(mu, np.maximum(e4, 1e-7), color=colour, ls="-", lw=1.1,
                    label=name if len(names) <= 8 else None)
            judged = (mu >= MU_RANGE[0]) & (mu <= MU_RANGE[1])
            if judged.any():
                worst2 = max(worst2, float(np.nanmax(e2[judged])))
                worst4 = max(worst4, float(np.nanmax(e4[judged])))
                n_all += int(judged.sum())
                n_ok += int(np.sum(e4[judged] <= TOL))
        ax.axhline(TOL, color="0.3", lw=0.8, ls="--")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_ylim(1e-7, 1e4)
        ax.set_title(f"{fam} ({len(names)} methods)", fontsize=9)
        ax.grid(True, which="major", alpha=0.3)
        if len(names) <= 8:
            ax.legend(fontsize=6, loc="upper right")
        measured.append(f"{fam}: law ({order} order) within {percent(TOL)} at {n_ok} of {n_all} "
                        f"resolved points with {fmt(MU_RANGE[0], 2)} ≤ μ ≤ {fmt(MU_RANGE[1], 2)}; "
                        f"worst |δ/δ_law − 1| = {fmt(worst4, 3)} (second order alone: "
                        f"{fmt(worst2, 3)})")
    for ax in axes[len(families):]:
        ax.set_visible(False)
    for ax in axes[::cols]:
        ax.set_ylabel("|δ_sim / law − 1|", fontsize=8)
    for ax in axes[-cols:]:
        ax.set_xlabel("μ = ω h  [rad]", fontsize=8)
    amp = sorted(set(np.round(df["amplitude"].to_numpy(float), 12)))
    eps = sorted(set(np.round(np.degrees(df["epsilon"].to_numpy(float)), 6)))
    fig.suptitle(f"Laws against simulation, θ_m = φ_m = {', '.join(fmt(a, 3) for a in amp)} rad, "
                 f"ε = {', '.join(f'{e:g}°' for e in eps)}: dotted second order, solid {order}",
                 fontsize=9)
    caption = ("Relative deviation of the simulated drift δ from the closed-form law at the "
               "resolved points of the all-methods sweep, per method family (one colour per "
               "method): dotted, the law of second order in the amplitudes (column delta_law2); "
               f"solid, the law of {order} order (delta_law), both exact in μ. "
               f"The dashed line is {percent(TOL)}. Where the solid line stays above it a term of "
               f"{left_out} order in the amplitudes matters, or the point is near a resonance "
               "or barely measured (tests/test_drift_sixth.py), or, for first-order methods "
               "at large μ, the yaw error over the record is no longer small.")
    return Output(figure=fig, measured=measured, caption=caption, config=tab.meta.get("config"))


def _holds_up_to(g, floor, column, span: int) -> tuple[float, float]:
    """(largest amplitude up to which every resolved point of MU_RANGE, away from the
    resonances, is within TOL of the law ``column``, smallest amplitude at which one is
    not) — NaN where none."""
    good, first_bad = math.nan, math.nan
    for a in sorted(set(g["amplitude"])):
        ga = g[g["amplitude"] == a]
        mu = ga["mu"].to_numpy(float)
        sel = resolved_rows(ga, floor) & (mu >= MU_RANGE[0]) & (mu <= MU_RANGE[1]) \
            & ~near_resonance(span, mu)
        law = ga[column].to_numpy(float)[sel]
        if not sel.any():
            continue
        with np.errstate(divide="ignore", invalid="ignore"):
            ok = bool(np.all(np.abs(ga["delta"].to_numpy(float)[sel] / law - 1) <= TOL))
        if ok and math.isnan(first_bad):
            good = float(a)
        elif not ok and math.isnan(first_bad):
            first_bad = float(a)
    return good, first_bad


@table("law_fourth_amplitude_range", order=67,
       title="The amplitude range in which the drift laws hold to 1 %",
       claim=thesis.LAW4_CLAIM,
       sweep=parquet("law_amplitude/sweep.parquet", "coning_sweep"))
def law_fourth_amplitude_range(src: Sources) -> Output:
    import pandas as pd

    tab = src.table("sweep")
    df = tab.data
    with src.about("sweep"):
        _laws(df)
    floor = fit_floor(tab.meta.get("config"))
    order, left_out = law_order(tab.meta)
    rows = []
    for (name, eps), g in df.groupby(["method", "epsilon"], sort=False):
        m = method(name)
        span = m.span if m is not None else 1
        a4, bad4 = _holds_up_to(g, floor, "delta_law", span)
        a2, bad2 = _holds_up_to(g, floor, "delta_law2", span)
        rows.append({"method": name, "epsilon [deg]": math.degrees(eps),
                     "two-term law holds up to a [rad]": a4, "fails from a [rad]": bad4,
                     "second-order law holds up to a [rad]": a2, "fails from a [rad] (2nd)": bad2})
    out = pd.DataFrame(rows)
    amps = sorted(set(df["amplitude"]))
    fmts = {c: ".3g" for c in out.columns if c != "method"}
    n4 = int(np.sum(np.isfinite(out["two-term law holds up to a [rad]"])))
    ratio = [r4 / r2 for r4, r2 in zip(out["two-term law holds up to a [rad]"],
                                       out["second-order law holds up to a [rad]"])
             if np.isfinite(r4) and np.isfinite(r2)]
    measured = [f"the two-term law holds to {percent(TOL)} over {fmt(MU_RANGE[0], 2)} ≤ μ ≤ "
                f"{fmt(MU_RANGE[1], 2)} at some amplitude of the sweep for {n4} of {len(out)} "
                "(method, ε) cases",
                f"where both laws hold somewhere, the two-term law's range reaches "
                f"{fmt(float(np.median(ratio)), 3)}× the second-order law's amplitude (median)"
                if ratio else "no case where both laws hold"]
    caption = (f"Per method and phase ε of the law_amplitude sweep (θ_m = φ_m = a ∈ "
               f"{', '.join(fmt(a, 3) for a in amps)} rad): the largest a up to which every "
               f"resolved point with {fmt(MU_RANGE[0], 2)} ≤ μ ≤ {fmt(MU_RANGE[1], 2)} is within "
               f"{percent(TOL)} of the law in column delta_law ({order} order in the amplitudes), "
               "the first a at which one is not, and the same for the second-order law alone. "
               "Blank: at no amplitude of the sweep (or no resolved point). Points near a "
               f"resonance (nκ within {NEAR_RESONANCE:g} rad of a multiple of 2π, n ≤ 4, κ = "
               "s·μ) are not judged: a 20-period record does not average the phases there. "
               f"Beyond the range a {left_out}-order term matters — first where δ₂ and δ₄ nearly "
               "cancel (δ changes sign with μ or a), since any left-out term is then large "
               "against δ; for first-order methods at large μ the yaw error over the record "
               "stops being small.")
    return Output(table=out, measured=measured, caption=caption, config=tab.meta.get("config"),
                  formats=fmts)

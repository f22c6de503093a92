"""The options (method × rate × compensation), their Pareto front of cost against drift,
the advice, and the rate a method needs when no candidate meets the budget."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from sinscli.advise.costs import Costs
from sinscli.advise.defect import within_rotations
from sinscli.advise.environment import MAX_MU
from sinscli.advise.environment import DEG_H_PER_RAD_S
from sinscli.advise.checks import check_commensurate, method_list
from sinscli.advise.predict import dominant, drifts, drifts_sixth, law_valid, summarise

#: candidates (cheapest first) whose laws are re-evaluated with the sixth-order term
#: before one is advised
#: the linear regime of the laws: the error after LINEAR_PERIODS periods of the slowest
#: component at most LINEAR_RAD (the sweep's resolved points, sinscli.drift.models)
LINEAR_PERIODS = 20
LINEAR_RAD = 0.05

#: rates (Hz) searched for the rate a method needs: a log grid, then bisection
SOLVE_MAX_HZ = 1e6
SOLVE_POINTS = 25


@dataclass(frozen=True)
class Advice:
    """``options``: one row per (method, rate, compensated); ``pareto``: its front;
    ``best``: the advised row (None if no option meets the budget); ``closest``: the row
    of least bound; ``needed``: per method and compensation, the lowest rate meeting the
    budget and its cost (the cheapest first), when nothing meets it."""

    options: pd.DataFrame
    pareto: pd.DataFrame
    best: pd.Series | None
    closest: pd.Series
    needed: pd.DataFrame | None
    budget_deg_h: float
    dominant: int
    #: rates (Hz) left out (μ > MAX_MU for the fastest component); methods the cost table
    #: lacks (never advised)
    dropped_hz: tuple = ()
    uncosted: tuple = ()


def _in_range(method, comps, rates, bound_deg_h) -> np.ndarray:
    """(n_rates,) bool: the laws hold for ``method`` at ``rates`` (Hz) whose uncompensated
    bound is ``bound_deg_h``: no resonance of the normal form; the error within
    LINEAR_RAD over LINEAR_PERIODS periods of the slowest component (the laws are first
    order in the accumulated error: past it the slope depends on the record); the
    attitude's departure from the rotations as small (a Poisson method's unequal scaling
    of the axes, read as yaw: :mod:`sinscli.advise.defect`)."""
    t_lin = LINEAR_PERIODS / min(c.frequency_hz for c in comps)
    ok = law_valid(method, comps, rates)
    ok &= np.asarray(bound_deg_h) / DEG_H_PER_RAD_S * t_lin <= LINEAR_RAD
    return ok & within_rotations(method, comps, rates, t_lin, LINEAR_RAD)


def _solve_rate(method, comps, k_dom, tol, budget, compensated, f_max):
    """Lowest rate (Hz, ≥ the fastest component's ω so that μ ≤ 1) whose bound (the
    fourth-order law) meets ``budget`` inside the laws' range (:func:`_in_range`), or NaN
    if none up to :data:`SOLVE_MAX_HZ`."""
    key = "bound_comp_deg_h" if compensated else "bound_deg_h"
    lo = f_max / MAX_MU

    def ok(r):
        r = np.atleast_1d(r)
        s = summarise(drifts(method, comps, r), k_dom, tol)
        return (s[key] <= budget) & _in_range(method, comps, r, s["bound_deg_h"])

    grid = np.geomspace(lo, SOLVE_MAX_HZ, SOLVE_POINTS)
    good = np.nonzero(ok(grid))[0]
    if not len(good):
        return float("nan")
    i = good[0]
    if i == 0:
        return float(grid[0])
    a, c = np.log(grid[i - 1]), np.log(grid[i])
    for _ in range(30):                     # bisection on log rate; c stays a rate that is ok
        mid = 0.5 * (a + c)
        if ok(np.exp(mid))[0]:
            c = mid
        else:
            a = mid
    return float(np.exp(c))


def advise(env, costs: Costs, compensation: bool = True) -> Advice:
    """Every option of ``env`` (:class:`~sinscli.advise.environment.Environment`) and the
    advice: the cheapest option (least % of a core) whose bound meets the budget. An
    option at a resonance of the law (:func:`~sinscli.advise.predict.law_valid`) does not
    meet it: its drift is not predicted; commensurate components are refused."""
    comps = env.components
    f_max = max(c.frequency for c in comps)
    rates = np.asarray([r for r in env.rates_hz if f_max / r <= MAX_MU], float)
    check_commensurate(comps)
    k_dom = dominant(comps)
    budget = env.budget_deg_h
    rows = []
    methods = method_list(env.methods)
    for m in methods:
        s = summarise(drifts(m, comps, rates), k_dom, env.law_tolerance)
        in_range = _in_range(m, comps, rates, s["bound_deg_h"])
        ns = costs.of(m)
        for j, r in enumerate(rates):
            for comp in ((False, True) if compensation else (False,)):
                drift = s["drift_comp_deg_h" if comp else "drift_deg_h"][j]
                bound = s["bound_comp_deg_h" if comp else "bound_deg_h"][j]
                cost = ns + (costs.compensation_ns if comp else 0.0)
                rows.append({"method": m.name, "alias": m.aliases[0] if m.aliases else "",
                             "rate_hz": float(r), "compensated": comp,
                             "drift_deg_h": float(drift), "bound_deg_h": float(bound),
                             "margin": budget / bound if bound > 0 else float("inf"),
                             "in_range": bool(in_range[j]),
                             # more than one core cannot run at that rate
                             "meets": bool(bound <= budget and in_range[j]
                                           and Costs.core_pct(cost, r) <= 100.0),
                             "law_order": 4,
                             "ns_per_sample": cost,
                             "core_pct": Costs.core_pct(cost, r)})
    options = pd.DataFrame(rows)
    best = _refine(options, comps, k_dom, env.law_tolerance, budget)
    pareto = pareto_front(options)
    ranked = options[options["in_range"] & np.isfinite(options["core_pct"])]
    closest = (ranked if len(ranked) else options).sort_values(
        ["bound_deg_h", "core_pct"]).iloc[0]
    needed = None
    if best is None:
        out = []
        for m in methods:
            for comp in ((False, True) if compensation else (False,)):
                r = _solve_rate(m, comps, k_dom, env.law_tolerance, budget, comp, f_max)
                cost = costs.of(m) + (costs.compensation_ns if comp else 0.0)
                out.append({"method": m.name, "compensated": comp, "rate_hz": r,
                            "core_pct": Costs.core_pct(cost, r)})
        needed = pd.DataFrame(out).dropna(subset=["rate_hz"]).sort_values("core_pct")
    dropped = tuple(float(r) for r in env.rates_hz if f_max / r > MAX_MU)
    uncosted = tuple(m.name for m in methods if not np.isfinite(costs.of(m)))
    return Advice(options, pareto, best, closest, needed, budget, k_dom, dropped, uncosted)


def _refine(options, comps, k_dom, tol, budget):
    """The advised row: the candidates meeting the budget, cheapest first, re-evaluated
    with the sixth-order term of the laws (:func:`~sinscli.advise.predict.drifts_sixth`;
    at 0.1–0.2 rad it moves some drifts by several %, and decides those whose second and
    fourth-order terms nearly cancel); the first that still meets it (``options`` updated
    in place), or None. A candidate at a resonance of the harmonics the sixth-order mean
    holds (|n|₁ ≤ 5) is not advised (``meets`` and ``in_range`` cleared); one whose
    sixth-order term is incomplete or phase-dependent (frequencies commensurate at
    |n|₁ = 5, 6) keeps its fourth-order law (``law_order`` 4)."""
    from sinscli.integrators import get_method

    while True:                 # every candidate is checked: none is advised unchecked
        meets = options[options["meets"] & np.isfinite(options["core_pct"])]
        if not len(meets):
            return None
        i = meets.sort_values(["core_pct", "margin"], ascending=[True, False]).index[0]
        row = options.loc[i]
        d6, valid = drifts_sixth(get_method(row["method"]), comps, row["rate_hz"])
        if not valid:                       # out of the sixth-order law's range too
            options.loc[i, ["meets", "in_range"]] = False
            continue
        if d6 is None:
            return options.loc[i]
        s = summarise(d6, k_dom, tol)
        key = "_comp_deg_h" if row["compensated"] else "_deg_h"
        drift, bound = float(s["drift" + key][0]), float(s["bound" + key][0])
        options.loc[i, ["drift_deg_h", "bound_deg_h", "margin", "meets", "law_order"]] = [
            drift, bound, budget / bound if bound > 0 else float("inf"), bound <= budget, 6]
        if bound <= budget:
            return options.loc[i]


def pareto_front(options: pd.DataFrame) -> pd.DataFrame:
    """The options in the laws' range (``in_range``) that no other beats on both cost
    (% of a core) and bound (°/h): one out of range has no predicted drift to stand on."""
    o = options[np.isfinite(options["core_pct"]) & options["in_range"]]
    o = o.sort_values(["core_pct", "bound_deg_h"])
    keep, best = [], np.inf
    for i, b in zip(o.index, o["bound_deg_h"]):
        if b < best:
            keep.append(i)
            best = b
    return o.loc[keep].reset_index(drop=True)


def frequency_limit(method, comp, rate_hz: float, budget_deg_h: float, tol: float,
                    f_min_hz: float = 0.01) -> float:
    """Highest frequency (Hz) up to which ``method`` at ``rate_hz`` keeps the bound
    (1 + tol)|D| of a component shaped as ``comp`` (its amplitudes and ε) within the
    budget: the first crossing above ``f_min_hz`` on a log grid up to μ = 1, refined by
    bisection. NaN if it fails already at ``f_min_hz``; the μ = 1 limit if it never does."""
    from dataclasses import replace

    from sinscli.advise.predict import component_drift_deg_h

    def bound(f):
        c = replace(comp, frequency=2 * np.pi * f)
        return (1 + tol) * abs(float(component_drift_deg_h(method, c, [rate_hz])[0]))

    grid = np.geomspace(f_min_hz, rate_hz / (2 * np.pi), 60)
    over = [bound(f) > budget_deg_h for f in grid]
    if over[0]:
        return float("nan")
    if not any(over):
        return float(grid[-1])
    i = over.index(True)
    a, c = np.log(grid[i - 1]), np.log(grid[i])
    for _ in range(40):
        mid = 0.5 * (a + c)
        if bound(np.exp(mid)) > budget_deg_h:
            c = mid
        else:
            a = mid
    return float(np.exp(a))

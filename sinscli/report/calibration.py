"""Thesis Tables 1–2 from the calibration study artefacts (shared by both table items).

A study artefact (YAML, ``kind: calibration_study``, written by ``sinscli calibrate
--study``, :mod:`sinscli.calibration.study`) is read by exact keys::

    triad: gyro                         # one of sinscli.calibration.names.TRIADS
    units: {error: rad/s, ...}
    methods:
      <label>:                          # the study's label of a method
        method: single_axis             # estimator name (sinscli.calibration.names)
        cases:                          # factor name -> statistics of the method error
          bias_instability: {mean: ..., rms: ...}
          ...
          all: {mean: ..., rms: ...}    # every factor together
        totals_rms: {thesis_factors: ...}   # geometric sum of the thesis's three factors

The thesis's name of a method is ``THESIS_LABELS[method]``; factors are matched by their
exact names (:data:`sinscli.report.thesis.FACTORS`). Any other layout is refused.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from sinscli.calibration.names import THESIS_LABELS, TRIADS
from sinscli.errors import ArtefactError
from sinscli.report import thesis
from sinscli.report.compare import REL_TOL, agrees, count_verdict, verdict, versus
from sinscli.report.format import percent
from sinscli.report.registry import Output, Sources

_TO_DEG_S = {"rad/s": 180 / math.pi, "deg/s": 1.0, "°/s": 1.0, "deg/h": 1 / 3600,
             "°/h": 1 / 3600}
_ACCEL_UNITS = ("m/s^2", "m/s²")


def is_study_of(triad: str):
    """An ``accept`` test for a glob input: the study document covers ``triad``."""
    def accept(doc: dict) -> bool:
        return doc.get("triad") == triad and isinstance(doc.get("methods"), dict)
    return accept


def _stat(stats: dict, key: str, at: str) -> float:
    """``stats[key]`` as a number; ``at``: the key path of ``stats`` in the document."""
    value = stats.get(key)
    if not isinstance(value, (int, float)):
        raise ArtefactError(f"{at}: no number {key!r}", key=f"{at}.{key}")
    return float(value)


def calibration_rows(doc: dict) -> list[dict]:
    """Flatten a calibration_study document into rows ``{triad, method, thesis_method,
    label, factor, mean, rms, units}`` (layout in the module docstring).

    ``method`` is the thesis's label ("single-axis"), with the study's label in brackets
    when the study renamed the method; methods the thesis does not name keep their label.
    ``factor`` is a thesis column name, :data:`~sinscli.report.thesis.ALL_TOGETHER` or
    :data:`~sinscli.report.thesis.TOTAL`. Cases outside the thesis (stand factors) are
    left out. Errors name no file (the caller adds it, :meth:`Sources.about`).
    """
    triad = doc.get("triad")
    if triad not in TRIADS or not isinstance(doc.get("methods"), dict):
        raise ArtefactError(f"not a calibration_study of one triad {TRIADS} "
                            "with 'methods'")
    units = doc.get("units")
    units = units.get("error") if isinstance(units, dict) else units
    if not isinstance(units, str):
        raise ArtefactError("no error units ('units: {error: ...}')", key="units")
    factor_names = {**thesis.FACTORS, thesis.ALL_CASE: thesis.ALL_TOGETHER}
    rows = []
    for label, ms in doc["methods"].items():
        here = f"methods.{label}"
        if not isinstance(ms, dict) or not isinstance(ms.get("method"), str):
            raise ArtefactError(f"{here}: no estimator name 'method'", key=f"{here}.method")
        estimator = ms["method"]
        th = THESIS_LABELS.get(estimator)
        if th is None:
            name = str(label)
        else:
            name = th if label == estimator else f"{th} ({label})"
        base = {"triad": triad, "method": name, "thesis_method": th, "label": str(label),
                "units": units}
        for case, stats in (ms.get("cases") or {}).items():
            if case in factor_names and isinstance(stats, dict):
                w = f"{here}.cases.{case}"
                rows.append({**base, "factor": factor_names[case], "rms": _stat(stats, "rms", w),
                             "mean": _stat(stats, "mean", w)})
        total = (ms.get("totals_rms") or {}).get("thesis_factors")
        if isinstance(total, (int, float)):      # "n/a" when a factor was not simulated
            rows.append({**base, "factor": thesis.TOTAL, "rms": float(total), "mean": math.nan})
    return rows


def _study_config(doc: dict, src: Sources) -> dict:
    """The study's config: embedded, or the file named by 'config_file' (if it is there)."""
    info = {k: doc[k] for k in ("study", "triad", "runs", "seed", "command", "config_file")
            if k in doc}
    if isinstance(doc.get("config"), dict):
        return {**info, "config": doc["config"]}
    cf = doc.get("config_file")
    if cf:
        from sinscli.io import read_yaml

        for cand in (Path(cf), src.run_dir.parent.parent / cf):
            if cand.is_file():
                try:
                    return {**info, "config": read_yaml(cand, error=ArtefactError)}
                except ArtefactError:
                    break
    return info


def _scale(units: str, triad: str) -> float:
    """Factor from the study's error units to the thesis's."""
    if triad == "gyro":
        if units not in _TO_DEG_S:
            raise ArtefactError(f"gyro error units {units!r} not understood")
        return _TO_DEG_S[units]
    if units not in _ACCEL_UNITS:
        raise ArtefactError(f"accelerometer error units {units!r}, expected m/s^2")
    return 1.0


def _geometric(values) -> float:
    values = list(values)
    return math.sqrt(sum(v * v for v in values)) if all(np.isfinite(values)) else math.nan


def calibration_table(src: Sources, triad: str) -> Output:
    """Thesis Table 1 (``accel``) or 2 (``gyro``) beside the study input ``study``."""
    import pandas as pd

    doc = src.yaml("study")
    where = src.path("study")
    with src.about("study"):
        rows = [r for r in calibration_rows(doc) if r["triad"] == triad]
    if not rows:
        raise ArtefactError(f"no {triad} results in the calibration_study", file=where)
    ref = thesis.THESIS_TABLES[triad]
    units = ref["units"]
    ours: dict[tuple[str, str], dict] = {}
    thesis_of: dict[str, str | None] = {}
    for r in rows:
        with src.about("study"):
            s = _scale(r["units"], triad)
        ours[(r["method"], r["factor"])] = {"rms": r["rms"] * s, "mean": r["mean"] * s}
        thesis_of[r["method"]] = r["thesis_method"]

    found = list(dict.fromkeys(r["method"] for r in rows))
    # the thesis's methods first, in its order; one without a study entry still shows
    order: list[tuple[str, str | None]] = []
    for t in ref["methods"]:
        names = [m for m in found if thesis_of[m] == t] or [t]
        order += [(m, t) for m in names]
    order += [(m, None) for m in found if thesis_of[m] not in ref["methods"]]

    out, notes, totals = [], [], {}
    for m, t in order:
        th = dict(zip(thesis.FACTORS.values(), ref["methods"].get(t, (math.nan,) * 3)))
        th_sum = _geometric(th.values()) if t else math.nan
        for f in thesis.FACTORS.values():
            o = ours.get((m, f), {})
            out.append({"method": m, "factor": f, "thesis_rms": th[f],
                        "ours_rms": o.get("rms", math.nan), "ours_mean": o.get("mean", math.nan)})
        ours_sum = _geometric(ours.get((m, f), {}).get("rms", math.nan)
                              for f in thesis.FACTORS.values())
        tot = ours.get((m, thesis.TOTAL), {}).get("rms", ours_sum)
        if t:
            totals[t] = (ref["totals"][t], th_sum, tot)
        out.append({"method": m, "factor": thesis.PRINTED_TOTAL,
                    "thesis_rms": ref["totals"].get(t, math.nan), "ours_rms": math.nan,
                    "ours_mean": math.nan})
        out.append({"method": m, "factor": thesis.TOTAL, "thesis_rms": th_sum, "ours_rms": tot,
                    "ours_mean": math.nan})
        if (m, thesis.ALL_TOGETHER) in ours:
            o = ours[(m, thesis.ALL_TOGETHER)]
            out.append({"method": m, "factor": thesis.ALL_TOGETHER + " (stand and sensor)",
                        "thesis_rms": math.nan, "ours_rms": o["rms"], "ours_mean": o["mean"]})
        if t and not any((m, f) in ours for f in thesis.FACTORS.values()):
            notes.append(f"thesis method {t!r} not found in {where.name}")
    df = pd.DataFrame(out)
    with np.errstate(divide="ignore", invalid="ignore"):
        df["ours/thesis"] = df["ours_rms"] / df["thesis_rms"]
    df["verdict"] = [verdict(agrees(o, t)) for o, t in zip(df["ours_rms"], df["thesis_rms"])]
    df = df.rename(columns={"thesis_rms": f"thesis RMS [{units}]",
                            "ours_rms": f"ours RMS [{units}]",
                            "ours_mean": f"ours mean [{units}]"})
    measured = _measured(df, totals, ref, units)
    runs = doc.get("runs")
    caption = (f"RMS of the method error (calibrated signals − modelled true projections) over "
               f"the Monte Carlo runs{f' ({runs} per case)' if runs else ''}, one instrument "
               f"factor at a time, in {units}"
               + (" (ours converted from rad/s)" if triad == "gyro" else "")
               + ". Thesis factor magnitudes as printed: " + ref["factor_note"]
               + f" The '{thesis.TOTAL}' row recomputes √(Σ factor²) for the thesis too rather "
                 f"than copy its printed total. 'verdict': ours within {percent(REL_TOL)} of the "
                 "thesis's value (reproduced) or not.")
    return Output(table=df, measured=measured, caption=caption, config=_study_config(doc, src),
                  notes=notes, formats={c: (".3f" if c == "ours/thesis" else ".4e")
                                        for c in df.columns
                                        if c not in ("method", "factor", "verdict")})


def _measured(df, totals: dict, ref: dict, units: str) -> list[str]:
    measured = []
    base = ref["reference"]
    per_factor = df[df["factor"].isin(list(thesis.FACTORS.values()))]
    judged = per_factor[per_factor["verdict"] != ""]
    measured.append(count_verdict(f"single-factor RMS within {percent(REL_TOL)} of the thesis's "
                                  "entry", int((judged["verdict"] == "reproduced").sum()),
                                  len(judged)))
    if "spatial" in totals and base in totals:
        sp, rf = totals["spatial"], totals[base]
        pr, ps, po = (100 * (sp[i] / rf[i] - 1) for i in range(3))
        measured.append(f"spatial total vs {base}, (spatial − {base}) / {base}: thesis printed "
                        f"totals {pr:+.1f} %, geometric sums of the thesis's factors {ps:+.1f} %, "
                        f"ours {po:+.1f} %")

        def rel_larger(a, b):   # the difference relative to the larger total
            return 100 * abs(a - b) / max(a, b) if np.isfinite(a) and np.isfinite(b) else math.nan

        measured.append(f"|difference| relative to the larger total (the convention that "
                        f"reproduces the thesis's {thesis.THESIS_ACCEL_PERCENT} % for "
                        f"accelerometers): thesis printed {rel_larger(sp[0], rf[0]):.1f} %, ours "
                        f"{rel_larger(sp[2], rf[2]):.1f} %, spatial "
                        + ("larger" if sp[2] > rf[2] else "smaller") + " in ours")
        th_larger = sp[0] > rf[0]
        if np.isfinite(sp[2]) and np.isfinite(rf[2]):
            measured.append(f"spatial total {'larger' if th_larger else 'smaller'} than that of "
                            f"{base} (thesis): ours {'larger' if sp[2] > rf[2] else 'smaller'}: "
                            f"{verdict((sp[2] > rf[2]) == th_larger)}")
            measured.append(versus("|difference| of the totals relative to the larger",
                                   rel_larger(sp[2], rf[2]), rel_larger(sp[0], rf[0]), "%", 3))
    for m in ref["methods"]:
        if m in totals:
            pr, gs, _ = totals[m]
            measured.append(f"thesis {m}: printed total {pr:.5g}, geometric sum of its factors "
                            f"{gs:.5g} {units} ({100 * (pr / gs - 1):+.2f} %)")
    return measured

"""Plain-text tables of a calibration study's summary (``sinscli calibrate --study``)."""

from __future__ import annotations

import math


def format_table(summary: dict, metric: str = "rms", scale: float | None = None,
                 unit: str | None = None) -> str:
    """A plain-text table per method and case, in ``unit`` (default m/s^2 for
    accelerometers, deg/s for gyros).

    ``metric="rms"``: the RMS method error, with the thesis's numbers under each row when
    the config gives them (``reference.values``, in the same display units) and the
    geometric totals; ``metric="check_rms"``: the RMS check error.
    """
    triad = summary["triad"]
    if scale is None:
        scale, unit = (1.0, "m/s^2") if triad == "accel" else (180.0 / math.pi, "deg/s")
    title = "RMS method error" if metric == "rms" else "RMS check error"
    lines = [f"{summary['study']}: {title} [{unit}], {summary['runs']} runs per case"]
    lines.append(f"{'case':<26}" + "".join(f"{m:>16}" for m in summary["methods"]))
    ref = (summary.get("reference") or {}).get("values") or {} if metric == "rms" else {}
    totals_key = "totals_rms" if metric == "rms" else "check_totals_rms"
    rows = list(summary["cases"]) + ["total (sensor factors)", "total (all factors)"]
    if metric == "rms":
        rows.insert(-2, "total (thesis factors)")
    for c in rows:
        line = f"{c:<26}"
        for ms in summary["methods"].values():
            if c.startswith("total"):
                key = {"total (thesis factors)": "thesis_factors",
                       "total (sensor factors)": "sensor",
                       "total (all factors)": "all_factors"}[c]
                v = ms[totals_key][key]
            else:
                v = ms["cases"][c][metric]
            line += f"{v * scale:>16.4e}" if isinstance(v, (int, float)) else f"{v:>16}"
        lines.append(line)
        key = "total" if c == "total (thesis factors)" else c
        refs = [(ref.get(m) or {}).get(key) for m in summary["methods"]]
        if any(isinstance(r, (int, float)) for r in refs):
            lines.append(f"{'  thesis':<26}" + "".join(
                f"{r:>16.4e}" if isinstance(r, (int, float)) else f"{'':>16}" for r in refs))
    lines.append(f"{'procedure time [s]':<26}" + "".join(
        f"{ms['procedure_time_s']:>16.0f}" for ms in summary["methods"].values()))
    return "\n".join(lines)

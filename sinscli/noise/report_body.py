"""The ``noise_terms`` YAML body: identified terms per axis in engineers' units, the
stretches analysed, and the curve's minimum.

Per term: ``value``, ``std`` (standard uncertainty, for resolved terms), ``interval`` at
the run's confidence, ``resolved`` (False: ``interval`` is ``[0, upper limit]`` and
``value`` is the fit's point estimate, possibly 0), ``tau_range_s`` (where the term is at
least half of the fitted σ²; when it never is, the single τ where its share peaks, with
``dominant: false``), the ``slope`` it has on the log–log plot and ``dof`` (its equivalent
degrees of freedom). The bias instability adds ``tau_s``, the τ of the flat part (the
minimum of the fitted curve inside the fitted range).
"""

from __future__ import annotations

import math

import numpy as np

from sinscli.noise.terms import TERMS
from sinscli.noise.units import UNITS


def _r(x: float, digits: int = 4):
    return float(f"{x:.{digits}g}") if x is not None and math.isfinite(x) else None


def axis_body(sensor: str, ident, tau, adev, lo, hi, model, left_out=None) -> dict:
    """YAML entries of one axis and the SI values the config form needs.

    Parameters
    ----------
    sensor : "gyro" or "accel".
    ident : :class:`sinscli.noise.terms.Identification`.
    tau, adev, lo, hi : (P,) the curve and its interval (SI).
    model : (P,) fitted σ² at every τ.
    left_out : term -> {"tau_s", "clusters", "record_needed_s"}: terms the record is too
        short for (:data:`sinscli.noise.analysis.MIN_CLUSTERS`), written without a value.
    """
    terms: dict = {}
    si: dict = {}
    for name, est in ident.terms.items():
        label, unit, factor = UNITS[sensor][name]
        if left_out and name in left_out:
            info = left_out[name]
            terms[label] = {"resolved": False, "left_out": True, "unit": unit,
                            "reason": "record too short", "tau_s": _r(info["tau_s"]),
                            "clusters": int(info["clusters"]),
                            "record_needed_s": _r(info["record_needed_s"])}
            si[name] = {"value": 0.0, "resolved": False}
            continue
        entry = {"value": _r(est.value * factor), "unit": unit, "resolved": est.resolved}
        if est.resolved:
            entry["std"] = _r(est.std * factor, 2)
        entry["interval"] = [_r(est.interval[0] * factor), _r(est.interval[1] * factor)]
        if not est.resolved:
            entry["upper_limit"] = entry["interval"][1]
        entry["slope"] = TERMS[name][2]
        entry["tau_range_s"] = [_r(est.tau_range[0]), _r(est.tau_range[1])]
        entry["dominant"] = est.dominant
        entry["dof"] = _r(est.dof, 3)
        if name == "bias_instability" and est.resolved:
            inside = ident.used & np.isfinite(model)
            if inside.any():
                k = np.flatnonzero(inside)[int(np.argmin(model[inside]))]
                entry["tau_s"] = _r(float(tau[k]))
        terms[label] = entry
        si[name] = {"value": est.value, "resolved": est.resolved}
    ok = np.isfinite(adev)
    if ok.any():
        k = np.flatnonzero(ok)[int(np.argmin(adev[ok]))]
        label, unit, factor = UNITS[sensor]["adev"]
        terms["curve_minimum"] = {"allan_deviation": _r(adev[k] * factor), "unit": unit,
                                  "interval": [_r(lo[k] * factor), _r(hi[k] * factor)],
                                  "tau_s": _r(float(tau[k]))}
    terms["fit"] = {"chi2": _r(ident.chi2), "dof": ident.dof, "p_value": _r(ident.p_value, 3),
                    "terms": list(ident.active)}
    return {"terms": terms, "si": si}


def window_body(how: str, stretches, h: float) -> dict:
    """How the stretches were chosen and what they hold."""
    rows = sum(s.rows for s in stretches)
    return {"how": how, "stretches_s": [[_r(s.t0, 7), _r(s.t1, 7)] for s in stretches],
            "rows": [[s.start, s.stop] for s in stretches], "samples": int(rows),
            "duration_s": _r(rows * h, 6), "longest_s": _r(max(s.rows for s in stretches) * h, 6)}

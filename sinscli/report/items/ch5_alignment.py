"""Chapter 5, initial alignment: predicted vs observed RMS errors of leveling and
gyrocompassing over many simulated fixed-base sessions (`sinscli align --study`)."""

from __future__ import annotations

import math

from sinscli.report.compare import verdict
from sinscli.report.format import as_printed, fmt, fmt_factor, fmt_short
from sinscli.report.registry import Output, Sources, table, yaml_artefact
from sinscli.report.thesis import CH5_CONING_DRIFT_RAD as CONING_DRIFT_RAD
CLAIM = ("Chapter 5: the initial attitude comes from leveling (accelerometers: roll, pitch) "
         "and gyrocompassing (gyros sensing the Earth's rate: heading); the coning drift that "
         f"model (13) predicts for the 1°/2 Hz run, {as_printed(CONING_DRIFT_RAD)} rad, is \"far below "
         "the alignment and gyro errors\". The theoretical limits checked here: tilt error ≈ "
         "accelerometer error / g, heading error ≈ east gyro error / (Ω cos L).")
#: observed / predicted RMS within this factor counts as agreement
FACTOR = 1.5
ANGLES = ("roll", "pitch", "heading")


def _cell(value, unknown=False):
    if value is None:
        return "unknown" if unknown else ""
    if value > 180.0:
        return "> 180"
    return float(value)


@table("ch5_alignment_accuracy", order=90,
       title="Chapter 5 — alignment errors: predicted vs observed RMS over many seeds",
       claim=CLAIM,
       study=yaml_artefact("ch5/alignment_study.yaml", "alignment_study"))
def ch5_alignment_accuracy(src: Sources) -> Output:
    import pandas as pd

    doc = src.yaml("study")
    study = doc["study"]
    rows, ratios = [], []
    for r in doc["rows"]:
        pred, obs, ratio = r["predicted_rms_deg"], r["observed_rms_deg"], \
            r.get("observed_over_predicted") or {}
        row = {"class": r["class"], "window [s]": r["window_s"], "runs": r["runs"],
               "gyrocompassed": r["gyrocompassed"]}
        for a in ANGLES:
            row[f"{a} predicted [°]"] = _cell(pred.get(a))
            row[f"{a} observed [°]"] = _cell(obs.get(a), unknown=a == "heading")
        for a in ANGLES:
            v = ratio.get(a)
            row[f"{a} obs/pred"] = v if v is not None else ""
            if v is not None:
                ratios.append(v)
        rows.append(row)
    out = pd.DataFrame(rows)
    fmts = {c: ".3g" for c in out.columns if c.endswith(("[°]", "obs/pred"))}
    measured = []
    if ratios:
        ok = all(1 / FACTOR < v < FACTOR for v in ratios)
        measured.append(f"observed / predicted RMS: {fmt(min(ratios), 3)}…{fmt(max(ratios), 3)} "
                        f"over {len(ratios)} entries: {'within' if ok else 'NOT within'} a "
                        f"factor {FACTOR:g} of the theoretical limits")
    measured += _trends(doc["rows"])
    tilt = [r["observed_rms_deg"]["roll"] for r in doc["rows"]
            if r["observed_rms_deg"].get("roll") is not None]
    if tilt:
        smallest = math.radians(min(tilt))
        ok = smallest > 100 * CONING_DRIFT_RAD
        measured.append(f"smallest alignment error (RMS roll, best class): {fmt_short(smallest, 3)}"
                        f" rad = {fmt_factor(smallest / CONING_DRIFT_RAD)} × the thesis's "
                        f"coning drift {as_printed(CONING_DRIFT_RAD)} rad — \"far below the alignment "
                        f"errors\": {verdict(ok)} (criterion: over 100×)")
    caption = (f"{study['runs']} simulated fixed-base stand sessions per sensor class at "
               f"latitude {fmt(study['latitude_deg'], 4)}° (random yaw, tilts of "
               f"{fmt(study['tilt_sigma_deg'], 3)}° RMS, residual sensor errors after "
               "calibration), aligned on windows [0, T]: RMS over the runs of the predicted "
               "1σ errors (first-order laws from the sensor errors: bias and scale-factor "
               "instabilities, noise, quantization) beside the RMS of the errors against the "
               "simulation's exact truth. Heading counts only runs whose gyrocompassing was "
               "well conditioned; 'unknown': none was (the predicted figure is what "
               "gyrocompassing would give, '> 180': no heading at all).")
    return Output(table=out, measured=measured, caption=caption, config=doc.get("config"),
                  formats=fmts)


def _trends(rows) -> list[str]:
    out = []
    for cls in dict.fromkeys(r["class"] for r in rows):
        rs = sorted((r for r in rows if r["class"] == cls), key=lambda r: r["window_s"])
        first, last = rs[0], rs[-1]
        h0, h1 = first["observed_rms_deg"].get("heading"), last["observed_rms_deg"].get("heading")
        if h0 is not None and h1 is not None:
            out.append(f"{cls}: heading RMS {fmt(h0, 3)}° over {fmt(first['window_s'], 4)} s, "
                       f"{fmt(h1, 3)}° over {fmt(last['window_s'], 4)} s (predicted "
                       f"{fmt(first['predicted_rms_deg']['heading'], 3)}°, "
                       f"{fmt(last['predicted_rms_deg']['heading'], 3)}°); tilt RMS "
                       f"{fmt(last['observed_rms_deg']['roll'], 3)}°")
        elif all(r["gyrocompassed"] == 0 for r in rs):
            out.append(f"{cls}: heading unknown in every run (gyrocompassing ill-conditioned); "
                       f"leveling RMS {fmt(last['observed_rms_deg']['roll'], 3)}° roll, "
                       f"{fmt(last['observed_rms_deg']['pitch'], 3)}° pitch")
    return out

"""Allan deviation plots of `sinscli noise` (not thesis figures): log–log, per
triad, one curve per axis with its interval, the fitted model, and each resolved term drawn
as its straight line over the τ it rests on, labelled with its slope as engineers draw it.

Three records (mk/noise.mk): a simulated 20-minute static hold of the six-position MEMS
instrument (configs/noise/static_mems.yaml: the identified white terms against what went
in), the real VQF record's rest (found by the detector) and the real Ferraris session's six
holds (pooled).
"""

from __future__ import annotations

import math

import numpy as np

from sinscli.report.plotting import new_figure
from sinscli.report.registry import Output, Sources, figure, parquet, yaml_artefact

CLAIM = ("Sensor noise (not a thesis claim): a sensor's random errors measured from a static "
         "record — the overlapping Allan deviation with intervals from its equivalent degrees "
         "of freedom, and the IEEE Std 952 / 1293 terms with their uncertainty and the τ range "
         "they rest on.")
_AXIS_COLOURS = {"x": "#1f77b4", "y": "#2ca02c", "z": "#d62728"}
_SLOPE_TEXT = {-1.0: "−1", -0.5: "−½", 0.0: "0", 0.5: "+½", 1.0: "+1"}
#: term label in the YAML -> (symbol, ADEV of the term at τ per unit of its value)
_LINES = {
    "quantization": ("Q", lambda t: math.sqrt(3.0) / t),
    "angle_random_walk": ("N", lambda t: 1.0 / np.sqrt(t)),
    "velocity_random_walk": ("N", lambda t: 1.0 / np.sqrt(t)),
    "bias_instability": ("B", lambda t: math.sqrt(2 * math.log(2) / math.pi) * np.ones_like(t)),
    "rate_random_walk": ("K", lambda t: np.sqrt(t / 3.0)),
    "rate_ramp": ("R", lambda t: t / math.sqrt(2.0)),
}
_SENSORS = {"gyro": ("rad/s", "deg/h", "Allan deviation σ(τ)  [°/h]"),
            "accel": ("m/s^2", "ug", "Allan deviation σ(τ)  [µg]")}


def _unit_factor(sensor: str, term: str) -> float:
    """SI -> the YAML's unit, for ``term`` (UNITS label) or the deviation ("adev")."""
    from sinscli.noise.units import UNITS

    for key, (label, _, factor) in UNITS[sensor].items():
        if label == term or key == term:
            return factor
    raise KeyError(term)


def _term_line(sensor: str, label: str, term: dict, tau: np.ndarray) -> np.ndarray:
    """The term's own deviation (display units) at ``tau``."""
    value_si = term["value"] / _unit_factor(sensor, label)
    return _LINES[label][1](tau) * value_si * _unit_factor(sensor, "adev")


def _panel(ax, sensor: str, curve, doc: dict) -> list[str]:
    from sinscli.noise.curve import column

    factor = _unit_factor(sensor, "adev")
    tau = curve["tau"].to_numpy(float)
    measured = []
    labelled: set[str] = set()
    for axis, colour in _AXIS_COLOURS.items():
        col = f"{sensor}_{axis}"
        if column("adev", col) not in curve.columns:
            continue
        adev = curve[column("adev", col)].to_numpy(float) * factor
        lo = curve[column("adev_lo", col)].to_numpy(float) * factor
        hi = curve[column("adev_hi", col)].to_numpy(float) * factor
        model = curve[column("model", col)].to_numpy(float) * factor
        ax.fill_between(tau, lo, hi, color=colour, alpha=0.15, lw=0)
        ax.plot(tau, adev, "o-", color=colour, ms=2.5, lw=1.0, label=f"{axis}")
        ax.plot(tau, model, color=colour, lw=0.8, ls=(0, (1, 1)), alpha=0.9)
        terms = doc.get(sensor, {}).get(axis, {})
        parts = []
        for label, term in terms.items():
            if label not in _LINES or not term.get("resolved"):
                continue
            lo_t, hi_t = term["tau_range_s"]
            span = np.geomspace(max(lo_t / 2, tau[0]), min(hi_t * 2, tau[-1]), 20)
            line = _term_line(sensor, label, term, span)
            ax.plot(span, line, color=colour, lw=1.6, ls="--", alpha=0.7)
            key = f"{_LINES[label][0]} {_SLOPE_TEXT[term['slope']]}"
            if key not in labelled:
                k = len(span) // 2
                ax.annotate(f"{_LINES[label][0]}: slope {_SLOPE_TEXT[term['slope']]}",
                            (span[k], line[k]), textcoords="offset points", xytext=(4, 6),
                            fontsize=8, color="0.15")
                labelled.add(key)
            parts.append(f"{label.replace('_', ' ')} {term['value']:.4g} ± {term['std']:.2g} "
                         f"{term['unit']} (τ {term['tau_range_s'][0]:g}–"
                         f"{term['tau_range_s'][1]:g} s)")
        if parts:
            measured.append(f"{col}: " + "; ".join(parts))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("averaging time τ  [s]")
    ax.set_ylabel(_SENSORS[sensor][2])
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(title=sensor, fontsize=8, title_fontsize=8, loc="lower left")
    return measured


def _build(src: Sources, title: str, what: str) -> Output:
    tab = src.table("curve")
    doc = src.yaml("terms")
    sensors = [s for s in _SENSORS if s in doc]
    fig = new_figure(7.6, 3.9 * len(sensors))
    axes = np.atleast_1d(fig.subplots(len(sensors), 1))
    measured = []
    for ax, sensor in zip(axes, sensors):
        measured += _panel(ax, sensor, tab.data, doc)
    fig.suptitle(title, fontsize=10.5)
    win, grid = doc["window"], doc["tau_grid"]
    measured.insert(0, f"{win['samples']} samples in {len(win['stretches_s'])} stretch(es) "
                       f"({win['how']}, longest {win['longest_s']:g} s): τ "
                       f"{grid['tau_min_s']:g}–{grid['tau_max_s']:g} s, terms fitted up to "
                       f"{grid['fit_max_tau_s']:g} s; every other term is an upper limit "
                       "(in the YAML)")
    measured += [f"note: {n}" for n in doc.get("notes", [])]
    caption = (f"{what} Dots: overlapping Allan deviation per axis (4 points per octave), "
               f"shaded: its {doc['confidence']:.1%} chi-squared interval from the EDF; "
               "dotted: the fitted model (fitted τ only); dashed straight lines: each resolved "
               "term over the τ where it is at least half of the variance (widened ×2 for "
               "legibility), labelled with its log–log slope (Q −1, N −½, B 0, K +½, R +1).")
    return Output(figure=fig, measured=measured, caption=caption, config=doc.get("config"))


@figure("noise_static_mems", order=97,
        title="Noise — Allan deviation of a simulated 20-minute static MEMS hold",
        claim=CLAIM,
        curve=parquet("noise/static_mems_noise.curve.parquet", "allan_curve"),
        terms=yaml_artefact("noise/static_mems_noise.yaml", "noise_terms"),
        session=parquet("noise/static_mems.parquet", "imu", required=False))
def noise_static_mems(src: Sources) -> Output:
    out = _build(src, "Simulated static hold (configs/noise/static_mems.yaml), 100 Hz",
                 "`sinscli simulate calibration` of one 1200 s hold of the six-position MEMS "
                 "instrument, identified by `sinscli noise`.")
    if src.has("session"):
        out.measured += _round_trip(src.table("session").meta, src.yaml("terms"))
    return out


def _round_trip(meta: dict, doc: dict) -> list[str]:
    """What went in (white density and the LSB's white share) against what came out."""
    sched = meta.get("calibration_session", {}).get("schedule", {})
    h = meta["sample_interval_s"]
    lines = []
    for sensor, label in (("gyro", "angle_random_walk"), ("accel", "velocity_random_walk")):
        spec = sched.get(sensor)
        if not spec or sensor not in doc:
            continue
        n_si = math.sqrt(spec["noise_density"] ** 2 + spec["quantization_sample"] ** 2 * h / 12)
        truth = n_si * _unit_factor(sensor, label)
        got = [doc[sensor][a][label] for a in "xyz"]
        z = [(g["value"] - truth) / g["std"] for g in got]
        unit = got[0]["unit"]
        values = ", ".join(f"{g['value']:.4g}" for g in got)
        offsets = ", ".join(f"{v:+.1f}" for v in z)
        lines.append(f"{sensor} white density simulated {truth:.4g} {unit} (density ⊕ LSB "
                     f"q²h/12); identified {values} (x, y, z): {offsets} standard "
                     "uncertainties")
    return lines


@figure("noise_vqf_rest", order=98,
        title="Noise — Allan deviation of the real VQF record's initial rest",
        claim=CLAIM,
        curve=parquet("noise/vqf_noise.curve.parquet", "allan_curve"),
        terms=yaml_artefact("noise/vqf_noise.yaml", "noise_terms"))
def noise_vqf_rest(src: Sources) -> Output:
    return _build(src, "Real VQF record (hand-held MEMS IMU, 285.7 Hz): the rest it starts with",
                  "configs/real/vqf_imu_data.npz imported, its initial rest found by "
                  "`sinscli noise --detect`; about 7.5 s allow the white terms only.")


@figure("noise_ferraris_holds", order=99,
        title="Noise — Allan deviation of the real Ferraris session's six holds, pooled",
        claim=CLAIM,
        curve=parquet("noise/ferraris_noise.curve.parquet", "allan_curve"),
        terms=yaml_artefact("noise/ferraris_noise.yaml", "noise_terms"))
def noise_ferraris_holds(src: Sources) -> Output:
    return _build(src, "Real Ferraris session (BMI160-class MEMS IMU, 102.4 Hz): six hand-made "
                       "holds of 4–7 s, pooled",
                  "configs/real/example_ferraris_session.csv imported; the holds pooled by "
                  "`sinscli noise -c configs/noise/ferraris_holds.yaml` (their EDFs add, "
                  "their length does not: τ stops at a fraction of the longest hold).")

"""`sinscli noise`: Allan deviation and noise terms of a static IMU record."""

from __future__ import annotations

from pathlib import Path

import click

from sinscli.cli.options import PARQUET, YAML
from sinscli.cli.options import (OutputFile, config_option, force_option, input_argument,
                                 output_option, quiet_option, set_option, time_span)


def curve_path(output: Path) -> Path:
    """``noise.yaml`` -> ``noise.curve.parquet`` (any other name: ``.curve.parquet``
    appended)."""
    output = Path(output)
    return output.with_name(output.name.removesuffix(".yaml") + ".curve.parquet")


@click.command(name="noise")
@input_argument("record")
@output_option(help="Noise terms YAML (kind noise_terms).", suffixes=YAML,
               what="a noise-terms YAML")
@click.option("--curve", "curve", type=OutputFile(PARQUET, "an Allan-curve Parquet"),
              default=None,
              help="Allan deviation table [default: OUTPUT with .curve.parquet in place of "
                   ".yaml].")
@click.option("--window", callback=time_span, metavar="T0:T1", default=None,
              help="Analyse the samples with T0 <= t <= T1 (s of the record's time stamps).")
@click.option("--section", "sections", multiple=True, metavar="NAME[,NAME...]",
              help="Analyse these labelled sections, pooled (repeatable).")
@click.option("--detect", is_flag=True,
              help="Analyse the longest static stretch found by the static detector `align` "
                   "uses (window 'block_s', variance factor 'static_factor' over the noise "
                   "measured on the record).")
@config_option
@set_option("per_octave=8")
@force_option
@quiet_option
def noise(record, output, curve, window, sections, detect, config, overrides, force, quiet):
    """Overlapping Allan deviation of every gyro and accelerometer axis of a static record
    (τ grid finer than an octave, chi-squared intervals from the equivalent degrees of
    freedom) and the noise terms read from it — angle / velocity random walk, bias
    instability with the τ of the flat part, rate random walk, quantization, rate ramp —
    each with its uncertainty and the τ range it rests on, in engineers' units and as the
    sensor-config keys that `simulate calibration` and `calibrate --study` take. The
    record is read in chunks: memory stays bounded at any length. By default the whole
    record is analysed (a note says if it seems to move); --window, --section or --detect
    choose the static stretch.

    \b
    Example:
      sinscli simulate calibration -c configs/noise/static_mems.yaml --seed 1 \\
          -o runs/static_mems.parquet
      sinscli noise runs/static_mems.parquet -o runs/static_mems_noise.yaml
      sinscli noise runs/vqf.parquet --detect -o runs/vqf_noise.yaml
      sinscli noise runs/ferraris_session.parquet -c configs/noise/ferraris_holds.yaml \\
          --force -o runs/ferraris_noise.yaml
    """
    from sinscli.cli.options import load_with_set, steps, summary
    from sinscli.cli.outputs import prepare_outputs
    from sinscli.config import merge_overrides
    from sinscli.io import atomic_set, write_table, write_yaml_artefact
    from sinscli.api import noise as analyse
    from sinscli.noise.analysis import load_noise_config

    names = [n.strip() for item in sections for n in item.split(",") if n.strip()]
    if sections and not names:
        raise click.UsageError(f"--section {sections[0]!r}: no section name in it (give "
                               "NAME[,NAME...])")
    chosen = [f for f, v in (("--window", window), ("--section", names), ("--detect", detect))
              if v]
    if len(chosen) > 1:
        raise click.UsageError(f"give {chosen[0]} or {chosen[1]}, not both (each chooses the "
                               "stretch analysed)")
    given = {k: v for k, v in (("window", window), ("sections", names or None),
                               ("detect", detect or None)) if v is not None}
    cfg = load_with_set(overrides, lambda ov: load_noise_config(config, merge_overrides(ov, given)),
                        config)
    curve = curve or curve_path(output)
    prepare_outputs([output, curve], [record, config], force)
    with steps(quiet, "noise", 2) as advance:
        result = analyse(record, config=cfg)
        advance("analysed")
        common = {"command": "noise", "config_file": str(config) if config else None}
        with atomic_set(force):                   # both files or neither
            write_table(curve, result.curve, "allan_curve", result.units,
                        {**result.meta, **common, "terms_file": str(output)}, force=force)
            write_yaml_artefact(output, "noise_terms", result.body, force=force,
                                meta={**common, "curve_file": str(curve)})
        advance("written")
    win = result.body["window"]
    summary(quiet, f"{output}: {win['samples']} samples ({win['how']}, {win['duration_s']:g} s), "
                   f"τ {result.body['tau_grid']['tau_min_s']:g}–"
                   f"{result.body['tau_grid']['tau_max_s']:g} s; curve in {curve}")
    for sensor in ("gyro", "accel"):
        for axis, terms in result.body.get(sensor, {}).items():
            parts = []
            for label, t in terms.items():
                if label in ("curve_minimum", "fit") or not t["resolved"]:
                    continue
                parts.append(f"{label} {t['value']:.4g} ± {t['std']:.2g} {t['unit']}")
            summary(quiet, f"  {sensor}_{axis}: " + ("; ".join(parts) or "no term resolved"))
    for note in result.body.get("notes", []):
        summary(quiet, f"  note: {note}")

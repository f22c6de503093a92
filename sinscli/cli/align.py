"""`sinscli align`: initial attitude on a static window (leveling + gyrocompassing), or the
many-seed study of its errors against the theoretical limits (``--study``)."""

from __future__ import annotations

import click

from pathlib import Path

from sinscli.cli.options import YAML
from sinscli.cli.options import (config_option, force_option, output_option, quiet_option,
                                 seed_option, set_option, time_span)


@click.command(name="align")
@click.argument("record", required=False, type=click.Path(dir_okay=False, path_type=Path))
@output_option(help="Alignment YAML to write (with --study: the study's YAML).", suffixes=YAML,
               what="an alignment YAML")
@config_option
@set_option("detector.min_duration_s=20")
@click.option("--latitude-deg", type=float, default=None,
              help="Site latitude (deg) [default: key 'latitude_deg', else the record's "
                   "metadata].")
@click.option("--window", callback=time_span, metavar="T0:T1", default=None,
              help="Static window (s of the record's time stamps) [default: detected].")
@click.option("--heading-deg", type=float, default=None,
              help="Give the compass heading (deg, clockwise from north) instead of "
                   "gyrocompassing.")
@click.option("--heading", "heading_mode", type=click.Choice(["auto", "gyrocompass", "unknown"]),
              default=None, help="auto: gyrocompass when well conditioned, else heading "
                                 "unknown; gyrocompass: refuse instead; unknown: level only "
                                 "[default: key 'heading', auto].")
@click.option("--calibration", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Calibration YAML: applied to a raw or uncalibrated record before "
                   "leveling (the alignment then belongs to `integrate --calibration` with "
                   "the same file; a record calibrated already must have been corrected "
                   "with it); the standard errors of its coefficients (bias_se, matrix_se) "
                   "are the residual biases the expected accuracy counts [default: key "
                   "'calibration', else the record's metadata 'calibration', else the stated "
                   "biases].")
@click.option("--accel-bias-mg", type=float, default=None,
              help="Stated accelerometer bias (1σ per axis) counted when no calibration is "
                   "given [default: 20 mg, an uncalibrated consumer MEMS IMU's: Bosch "
                   "BMI088 datasheet, typical zero-g offset].")
@click.option("--gyro-bias-deg-h", type=float, default=None,
              help="Stated gyro bias (1σ per axis) likewise [default: 3600 °/h = 1 °/s, "
                   "BMI088 typical zero-rate offset].")
@click.option("--study", is_flag=True, help="Run the many-seed study of -c (no RECORD).")
@seed_option
@force_option
@quiet_option
def align(record, output, config, overrides, latitude_deg, window, heading_deg, heading_mode,
          calibration, accel_bias_mg, gyro_bias_deg_h, study, seed, force, quiet):
    """Initial attitude of a record on a static window: roll and pitch by leveling on the
    accelerometers, heading by gyrocompassing on the gyros' view of the Earth's rate, with
    the gyro bias seen there and the expected accuracy from the sensor errors. The window
    is given or detected (thresholds and measured figures are written); a window that
    moves is refused. The expected accuracy counts the noise measured on the window and
    the biases the calibration leaves (its standard errors, --calibration) or, without
    one, a stated bias (--accel-bias-mg, --gyro-bias-deg-h): the output says which.
    When gyrocompassing is ill-conditioned (gyro noise or bias above the
    Earth's rate, latitude near a pole) the heading is flagged unknown (yaw 0) unless
    --heading-deg gives one.

    \b
    Example:
      sinscli align runs/ch5_fixed_base.parquet --window 0:60 -o runs/ch5_alignment.yaml
      sinscli align runs/ch5_fixed_base.parquet -c configs/alignment/navigation.yaml \\
          --force -o runs/ch5_alignment_nav.yaml
      sinscli align runs/ch5_fixed_base.parquet --heading unknown -o runs/ch5_level.yaml
      sinscli align --study -c configs/alignment/study.yaml --seed 1 --set runs=5 \\
          -o runs/alignment_study.yaml
    """
    if study:
        if record is not None:
            raise click.UsageError("--study runs the config's simulations: give no RECORD")
        if config is None:
            raise click.UsageError("--study needs --config (e.g. configs/alignment/study.yaml)")
        for name, value in (("--latitude-deg", latitude_deg), ("--window", window),
                            ("--heading-deg", heading_deg), ("--heading", heading_mode),
                            ("--calibration", calibration), ("--accel-bias-mg", accel_bias_mg),
                            ("--gyro-bias-deg-h", gyro_bias_deg_h)):
            if value is not None:
                raise click.UsageError(f"{name} does not apply to --study (set it in the config)")
        return _study(config, overrides, seed, output, force, quiet)
    if record is None:
        raise click.UsageError("Missing argument 'RECORD' (an IMU Parquet), or give --study.")
    if heading_deg is not None and heading_mode in ("gyrocompass", "unknown"):
        asks = "gyrocompass it" if heading_mode == "gyrocompass" else "leave it unknown"
        raise click.UsageError(f"--heading-deg {heading_deg:g} gives the heading, --heading "
                               f"{heading_mode} asks to {asks}: give one of them")
    if seed is not None:
        raise click.UsageError("--seed applies to --study only (align draws no random numbers)")
    _check_numbers(latitude_deg, heading_deg, accel_bias_mg, gyro_bias_deg_h)
    from sinscli.alignment import AlignmentConfig
    from sinscli.api import Record, align as level
    from sinscli.cli.options import load_with_set, steps, summary
    from sinscli.cli.outputs import prepare_outputs
    from sinscli.config import load_config, merge_overrides, to_dict

    given = {k: v for k, v in (("latitude_deg", latitude_deg), ("window", window),
                               ("given_heading_deg", heading_deg), ("heading", heading_mode),
                               ("calibration", None if calibration is None else str(calibration)),
                               ("accel_bias_mg", accel_bias_mg),
                               ("gyro_bias_deg_h", gyro_bias_deg_h))
             if v is not None}
    cfg = load_with_set(overrides, lambda ov: load_config(config, AlignmentConfig,
                                                          merge_overrides(ov, given)), config)
    prepare_outputs([output], [record, config, calibration], force)
    from sinscli.memory import align_bytes, parquet_rows, require_memory

    rows = parquet_rows(record)
    if rows is not None:
        require_memory(align_bytes(rows), f"{record}: {rows:.3g} samples read whole",
                       "align on a shorter record (the static stretch cut out)")
    with steps(quiet, "align", 3) as advance:
        rec = Record.load(record)
        advance("read")
        result = level(rec, config=cfg)
        _stated_not_counted(result, accel_bias_mg, gyro_bias_deg_h)
        made_up = _filled_rows(rec, result.window)
        advance("aligned")
        meta = {"command": "align", "config_file": str(config) if config else None,
                "config": to_dict(cfg)}
        result.save(output, force=force, meta=meta)
        advance("written")
    e = result.to_dict()
    acc = e["expected_accuracy_deg"]
    head = "unknown" if acc["heading"] is None else f"{acc['heading']:.3g}°"
    ang = {k: (0.0 if abs(v) < 5e-5 else v) for k, v in e["euler_deg"].items()}  # no "-0.0000"
    summary(quiet, f"{output}: yaw {ang['yaw']:.4f}°, pitch "
                   f"{ang['pitch']:.4f}°, roll {ang['roll']:.4f}° "
                   f"(heading {result.heading}); window {result.window.t_start_s:g}–"
                   f"{result.window.t_end_s:g} s ({result.window.samples} samples, "
                   f"{result.window.found}); expected 1σ roll {acc['roll']:.3g}°, pitch "
                   f"{acc['pitch']:.3g}°, heading {head}"
                   + _counted(e.get("expected_accuracy_counts") or {}))
    if made_up:
        click.echo(f"warning: {made_up} of the window's {result.window.samples} samples were "
                   "interpolated by `import --fill-gaps` (column 'filled'): they lower the "
                   "noise the expected accuracy counts; give a --window without them",
                   err=True)


def _stated_not_counted(result, accel_bias_mg, gyro_bias_deg_h):
    """A stated bias given but not what the expected accuracy counts for its triad (the
    calibration's standard errors are, or the error levels of the config or the record):
    a usage error naming what is counted instead, before anything is written."""
    counts = result.to_dict().get("expected_accuracy_counts") or {}
    for triad, flag, value in (("accel", "--accel-bias-mg", accel_bias_mg),
                               ("gyro", "--gyro-bias-deg-h", gyro_bias_deg_h)):
        if value is None:
            continue
        counted = counts.get(f"{triad}_bias") or counts.get(triad) or ""
        if not str(counted).startswith("stated"):
            raise click.UsageError(f"{flag} {value:g}: not counted: the expected accuracy "
                                   f"counts {counted or 'no ' + triad + ' bias'} for the "
                                   f"{triad}; leave {flag} out")


def _check_numbers(latitude_deg, heading_deg, accel_bias_mg, gyro_bias_deg_h):
    """The numeric options' domains, before anything is read (usage errors naming them)."""
    import math

    if latitude_deg is not None and not (math.isfinite(latitude_deg)
                                         and -90 <= latitude_deg <= 90):
        raise click.UsageError(f"--latitude-deg {latitude_deg:g}: must be a latitude in "
                               "degrees, -90 to 90")
    if heading_deg is not None and not math.isfinite(heading_deg):
        raise click.UsageError(f"--heading-deg {heading_deg:g}: must be a finite heading in "
                               "degrees (clockwise from north)")
    for name, value in (("--accel-bias-mg", accel_bias_mg),
                        ("--gyro-bias-deg-h", gyro_bias_deg_h)):
        if value is not None and not (math.isfinite(value) and value >= 0):
            raise click.UsageError(f"{name} {value:g}: a stated 1σ bias must be finite and "
                                   ">= 0")


def _filled_rows(rec, window) -> int:
    """Rows of the alignment's window that `import --fill-gaps` made up (column 'filled')."""
    if "filled" not in rec.data.columns:
        return 0
    t = rec.data["t"].to_numpy()
    inside = (t >= window.t_start_s) & (t <= window.t_end_s)
    return int(rec.data["filled"].to_numpy()[inside].sum())


def _counted(counts: dict) -> str:
    """What the expected accuracy counts, for the summary line."""
    bias = counts.get("accel_bias", "")
    if bias.startswith("stated"):
        return (f" if the accelerometer bias is as stated ({bias.split(' (')[0]}; "
                "give --calibration, or --accel-bias-mg)")
    if bias.startswith("calibration"):
        return " (the noise and the calibration's standard errors)"
    return ""


def _study(config, overrides, seed, output, force, quiet):
    from sinscli.alignment.study import KIND, AlignmentStudyConfig, run_study
    from sinscli.cli.options import load_with_set, progress, summary
    from sinscli.cli.outputs import prepare_outputs, seeded
    from sinscli.config import load_config
    from sinscli.io import write_yaml_artefact
    from sinscli.memory import require_memory, session_bytes

    cfg = load_with_set(overrides, lambda ov: load_config(config, AlignmentStudyConfig, ov),
                        config)
    prepare_outputs([output], [config], force)
    rng, seed_meta = seeded(seed)
    per_run = cfg.samples // (cfg.runs * len(cfg.classes))
    require_memory(session_bytes(per_run), f"{config}: {per_run:.3g} samples per run",
                   "shorten 'windows_s' or lower 'sample_rate_hz'")
    total = cfg.runs * len(cfg.classes)
    with progress(range(total), quiet, "align --study", total) as bar:
        body = run_study(cfg, rng, getattr(bar, "update", None))
    write_yaml_artefact(output, KIND, body, force=force,
                        meta={"command": "align --study", "config_file": str(config),
                              **seed_meta})
    summary(quiet, f"{output}: {len(body['rows'])} rows ({cfg.runs} runs x "
                   f"{len(cfg.classes)} classes x {len(cfg.windows_s)} windows), seed "
                   f"{seed_meta['seed']}")

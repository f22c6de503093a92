"""`sinscli calibrate`: calibration coefficients from a session, or (``--study``) the
Monte Carlo accuracy study of the calibration methods."""

from __future__ import annotations

from pathlib import Path

import click

from sinscli.calibration.names import METHOD_NAMES, THESIS_LABELS, TRIADS
from sinscli.cli.checks import no_check_option
from sinscli.cli.distributed_options import resume_option, scheduler_option
from sinscli.cli.options import say
from sinscli.cli.options import PARQUET, YAML
from sinscli.cli.options import OutputFile, config_option, force_option, output_option, \
    quiet_option, seed_option, set_option
from sinscli.plausibility.base import CHECKS


class _WithApply(click.Command):
    """``sinscli calibrate SESSION ...``, and ``sinscli calibrate apply CAL RECORD ...``
    dispatched to :func:`apply` (a session file named ``apply`` is ``./apply``)."""

    def make_context(self, info_name, args, parent=None, **extra):
        if args and args[0] == "apply":
            return apply.make_context("calibrate apply", list(args[1:]), parent=parent,
                                      **extra)
        return super().make_context(info_name, args, parent=parent, **extra)

    def format_usage(self, ctx, formatter):
        super().format_usage(ctx, formatter)
        formatter.write_text("   or: sinscli calibrate apply CALIBRATION RECORD -o OUTPUT "
                             "(see sinscli calibrate apply --help)")


@click.command(name="apply")
@click.argument("calibration", type=click.Path(dir_okay=False, path_type=Path))
@click.argument("record", type=click.Path(dir_okay=False, path_type=Path))
@output_option(help="calibrated IMU Parquet (SI units).", suffixes=PARQUET,
               what="an IMU Parquet")
@force_option
@quiet_option
def apply(calibration, record, output, force, quiet):
    """Write RECORD with CALIBRATION applied: gyro rates in rad/s and specific force in
    m/s² along the IMU axes (raw counts converted), K⁻¹ (U − B) per triad (less G f for a
    gyro g-sensitivity), streamed for long records. The calibration must fit the record
    (units, columns, axes): one made for another layout is refused. align, noise and
    integrate then run on the output; integrate on it equals integrate --calibration on
    RECORD.

    \b
    Example:
      sinscli calibrate apply runs/cal.yaml runs/session.parquet -o runs/calibrated.parquet
    """
    from sinscli.cli.outputs import prepare_outputs
    from sinscli.pipeline.apply import apply_to_file

    prepare_outputs([output], [calibration, record], force)
    info = apply_to_file(calibration, record, output, force=force)
    if not quiet:
        from sinscli.pipeline.calibration import applied_line

        say(f"{output}: {info['rows']} samples; {applied_line(calibration, info)}")


@click.command(name="calibrate", cls=_WithApply)
@click.argument("session", required=False, type=click.Path(dir_okay=False, path_type=Path))
@output_option(help="calibration YAML (or, with --study, the per-run Parquet).",
               suffixes=(*YAML, *PARQUET))
@click.option("--method", type=click.Choice(METHOD_NAMES),
              help="Estimator to use instead of the session schedule's (the thesis's "
                   + ", ".join(f"{THESIS_LABELS[m]!r} is {m}" for m in METHOD_NAMES
                               if m in THESIS_LABELS) + ").")
@click.option("--schedule", type=click.Path(dir_okay=False, path_type=Path),
              help="Schedule YAML to use instead of the one in the session's metadata.")
@click.option("--no-static-check", is_flag=True,
              help="Do not refuse static holds that are much noisier than the noise.")
@click.option("--g-sensitivity", is_flag=True,
              help="Also estimate the gyro g-sensitivity (3x3, output per m/s^2) from the "
                   "static holds; applied wherever the calibration is.")
@no_check_option((*CHECKS, "scale-factor"))
@click.option("--study", is_flag=True,
              help="Run the Monte Carlo accuracy study described by --config.")
@click.option("--summary", type=OutputFile(YAML, "a summary YAML"),
              help="With --study: summary YAML [default: OUTPUT with .summary.yaml in "
                   "place of .parquet].")
@config_option
@seed_option
@set_option("runs=20")
@scheduler_option
@resume_option
@click.option("--batch", type=click.IntRange(1), default=None, metavar="N",
              help="With --study: Monte Carlo runs per task [default: all the runs of a "
                   "method x case]. The output does not depend on it.")
@force_option
@quiet_option
def calibrate(session, output, method, schedule, no_static_check, g_sensitivity, no_check, study,
              summary, config, seed, overrides, scheduler, resume, batch, force, quiet):
    """Estimate calibration coefficients (biases, 3x3 matrices, standard errors,
    residuals per position) from a calibration session; the estimator follows the
    session's schedule unless --method says otherwise. The session must be plausible
    (sample rate, gravity at rest, the schedule's turns and their directions) and the
    estimated scale factors near 1; --no-check NAME overrides one check.

    With --study: the accuracy study of the methods (thesis Fig. 1): Monte Carlo runs per
    stand and sensor factor and method; writes a per-run Parquet and a summary YAML (both,
    or neither). The runs are split into tasks (a batch of runs of one method x case, each
    with its own seed from --seed); finished tasks are kept in OUTPUT.parts/ until the
    end, so an interrupted study continues with --resume (its seed too), and --scheduler
    runs the tasks on Dask. The output is the same wherever and however split.

    \b
    Examples:
      sinscli calibrate runs/ferraris_session.parquet -o runs/ferraris_cal.yaml
      sinscli calibrate --study --config configs/thesis/calibration_gyro_rl28.yaml \\
          --seed 1 -o runs/gyro_runs.parquet
      sinscli calibrate --study -c configs/thesis/calibration_accel_aks05.yaml \\
          --set runs=20 --seed 1 -o runs/accel_runs.parquet
      sinscli calibrate --study -c configs/thesis/calibration_accel_aks05.yaml \\
          --seed 1 --scheduler processes --batch 50 -o runs/accel_pool_runs.parquet
    """
    want = PARQUET if study else YAML
    if output.suffix.lower() not in want:
        from sinscli.cli.options import WRONG_SUFFIX, wrong_suffix

        # refused by prepare_outputs, after the check that the output is not an input
        what = "the study's per-run Parquet" if study else "a calibration YAML"
        click.get_current_context().meta.setdefault(WRONG_SUFFIX, []).append(
            ("'-o' / '--output'", wrong_suffix(str(output), want, what)))
    if study:
        if session is not None:
            raise click.UsageError("--study takes no SESSION (the study is described by --config).")
        if config is None:
            raise click.UsageError("--study needs --config (a study YAML, e.g. "
                                   "configs/thesis/calibration_accel_aks05.yaml).")
        if method or schedule or no_static_check or no_check or g_sensitivity:
            raise click.UsageError("--method, --schedule, --no-static-check, --g-sensitivity "
                                   "and --no-check do not apply to --study.")
        _study(config, output, summary, seed, overrides, force, quiet, scheduler, resume, batch)
        return
    if session is None:
        raise click.UsageError("Missing argument 'SESSION' (or use --study --config FILE).")
    # calibrating a recorded session draws no random numbers: a --seed would do nothing
    if config is not None or summary is not None or overrides or seed is not None:
        raise click.UsageError("--config, --summary, --set and --seed apply to --study only.")
    if scheduler is not None or resume or batch is not None:
        raise click.UsageError("--scheduler, --resume and --batch apply to --study only.")
    from sinscli.api import calibrate as estimate
    from sinscli.cli.checks import warn_overrides
    from sinscli.cli.outputs import prepare_outputs
    from sinscli.plausibility.base import summary as checks_summary

    prepare_outputs([output], [session, schedule], force)
    from sinscli.memory import calibrate_bytes, parquet_rows, require_memory

    rows = parquet_rows(session)
    if rows is not None:                  # the session is read whole: refused before reading
        require_memory(calibrate_bytes(rows), f"{session}: {rows:.3g} samples read whole")
    cal = estimate(session, method=method, schedule=schedule, check_static=not no_static_check,
                   no_check=no_check, g_sensitivity=g_sensitivity)
    cal.save(output, force=force, meta={"command": "calibrate", "session": str(session)})
    body = cal.body
    warn_overrides(body["plausibility"])
    if not quiet:
        say(f"{output}: method {body['method']} on {len(body['positions_used'])} positions")
        for triad in TRIADS:
            if triad in body:
                t = body[triad]
                diag = [t["matrix"][i][i] for i in range(3)]
                say(f"  {triad}: bias {_fmt(t['bias'])} [{t['units']['bias']}], "
                           f"matrix diagonal {_fmt(diag)}, residual RMS "
                           f"{t['residual_rms']:.3g} [{t['units']['residuals']}]")
        mp = body.get("multipose")
        if mp:
            d = mp["gravity_direction_residual_rms_rad"]
            say(f"  {mp['poses_found']} poses after a {mp['initial_rest_s']:g} s rest "
                       f"(threshold {mp['threshold_factor']:g} x the rest's noise); "
                       f"|f| - g RMS {mp['norm_error_rms_m_s2']:.3g} m/s^2; gravity direction "
                       f"through the motions {d['before']:.3g} -> {d['after']:.3g} rad RMS")
        elif "hold_norm_error" in body.get("accel", {}):
            n = body["accel"]["hold_norm_error"]
            say(f"  |f| - g over the holds: RMS {n['rms_m_s2']:.3g}, max "
                       f"{n['max_abs_m_s2']:.3g} m/s^2")
        if checks_summary(body["plausibility"]):
            say(f"  {checks_summary(body['plausibility'])}")


def _fmt(values) -> str:
    return "[" + ", ".join(f"{v:.6g}" for v in values) + "]"


def _study(config, output, summary, seed, overrides, force, quiet, scheduler=None,
           resume=False, batch=None):
    from sinscli.calibration.study import cases, format_table, load_study, run_study, \
        study_parts
    from sinscli.cli.distributed_options import kept_hint, prepare, task_progress
    from sinscli.cli.options import load_with_set
    from sinscli.cli.options import summary as note
    from sinscli.cli.outputs import prepare_outputs, seeded, sibling
    from sinscli.config import to_dict
    from sinscli.distributed.store import parts_path, recorded
    from sinscli.io import atomic_set, write_table, write_yaml_artefact
    from sinscli.memory import require_memory, study_bytes

    summary = summary or sibling(output, ".summary.yaml")
    prepare_outputs([output, summary], [config], force)
    if resume and seed is None:               # continue with the interrupted run's seed
        seed = recorded(parts_path(output), "seed")
    rng, seed_meta = seeded(seed)
    cfg = load_with_set(overrides, lambda ov: load_study(config, ov), config)
    rows = cfg.runs * len(cfg.methods) * len(cases(cfg))
    require_memory(study_bytes(rows), f"{config}: {rows:.3g} per-run rows (key 'runs' "
                   f"{cfg.runs} x {len(cfg.methods)} methods x {len(cases(cfg))} cases)",
                   "lower 'runs'")
    prepare(scheduler)
    parts = study_parts(cfg, config, output, seed_meta["seed"], batch, resume, force)
    try:
        with task_progress(quiet, "study") as bar:
            result = run_study(cfg, config, rng, progress=bar, scheduler=scheduler,
                               parts=parts, batch=batch,
                               report=lambda line: note(quiet, f"calibrate --study: {line}"))
    except BaseException as exc:
        if not isinstance(exc, Exception):            # Ctrl-C, SIGTERM
            kept_hint(quiet, parts, "calibrate --study")
        raise
    runs, body = result
    common = {"command": "calibrate --study", "config_file": str(config), **seed_meta}
    parts.discard()                           # every result is in memory
    with atomic_set(force):                   # both files or neither; the runs last
        write_yaml_artefact(summary, "calibration_study", body, force=force,
                            meta={**common, "runs_file": str(output)})
        write_table(output, runs, "calibration_study_runs", result.units,
                    {**common, "config": to_dict(cfg)}, force=force)
    if not quiet:
        say(format_table(body))
        say("")
        say(format_table(body, "check_rms"))
        say(f"{output}: {len(runs)} runs; summary {summary}")

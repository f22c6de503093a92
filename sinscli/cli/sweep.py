"""`sinscli sweep-coning`: drift over μ / frequency, method, phase, amplitude; model fits."""

from __future__ import annotations

import click

from sinscli.cli.distributed_options import resume_option, scheduler_option
from sinscli.cli.options import complete_method
from sinscli.cli.options import PARQUET, YAML
from sinscli.cli.options import (OutputFile, config_option, force_option, output_option,
                                 quiet_option, set_option)


@click.command(name="sweep-coning")
@config_option
@output_option(help="Parquet of drift results, one row per case.", suffixes=PARQUET,
               what="a coning-sweep Parquet")
@click.option("--fits", "fits_path", type=OutputFile(YAML, "a fits YAML"), default=None,
              help="YAML of model fits (11)-(13) [default: OUTPUT with .fits.yaml in place "
                   "of .parquet].")
@click.option("--method", "methods", multiple=True, shell_complete=complete_method, help="Method(s), overriding 'methods'.")
@click.option("--coning-compensation", "coning_compensation", is_flag=False,
              flag_value="law", default=None, metavar="[MODEL.yaml]",
              help="Also estimate the coning from each case's gyros and measure the drift "
                   "left after compensation (columns drift_compensated, delta_compensated), "
                   "by the closed-form law or model (13) of a fits YAML; sets key "
                   "'compensation.model'.")
@set_option("mu.points=21")
@scheduler_option
@resume_option
@force_option
@quiet_option
def sweep_coning(config, output, fits_path, methods, coning_compensation, overrides,
                 scheduler, resume, force, quiet):
    """Coning-drift sweep with fits of the thesis's drift models (11)–(13). The sweep and
    its fits are written together or not at all.

    The work is one task per grid point (all methods at a point share its gyro record);
    each finished point is kept in OUTPUT.parts/ until the end, so an interrupted sweep
    continues with --resume. --scheduler runs the points on Dask; the output is the same.

    \b
    Example:
      sinscli sweep-coning -c configs/thesis/fig5.yaml -o runs/fig5.parquet
      sinscli sweep-coning -c configs/thesis/fig5.yaml --method SAKS3h4 \\
          --set mu.points=21 -o runs/saks.parquet
      sinscli sweep-coning -c configs/thesis/fig5.yaml --scheduler processes \\
          -o runs/fig5_local_pool.parquet
    """
    import math

    from sinscli.cli.distributed_options import kept_hint, prepare, task_progress
    from sinscli.cli.options import load_with_set, summary
    from sinscli.cli.outputs import prepare_outputs, sibling
    from sinscli.config import load_config, merge, to_dict
    from sinscli.drift.sweep import SWEEP_UNITS, SweepConfig, fit_models, run_sweep, sweep_parts
    from sinscli.io import atomic_set, write_table, write_yaml_artefact
    from sinscli.memory import require_memory, sweep_bytes

    def load(ov):
        return load_config(config, SweepConfig, merge(ov, {"methods": list(methods)})
                           if methods else ov)

    cfg = load_with_set(overrides, load, config)
    if coning_compensation is not None:
        import dataclasses
        from pathlib import Path

        from sinscli.drift.sweep import CompensationConfig

        if coning_compensation != "law" and not Path(coning_compensation).is_file():
            raise click.BadParameter(f"{coning_compensation}: no such file",
                                     param_hint="'--coning-compensation'")
        cfg = dataclasses.replace(cfg, compensation=dataclasses.replace(
            cfg.compensation or CompensationConfig(), model=str(coning_compensation)))
    fits_path = fits_path or sibling(output, ".fits.yaml")
    prepare_outputs([output, fits_path], [config], force)
    if cfg.mu is not None:
        mu_min, key = cfg.mu.min, "key 'mu.min'"
    else:
        mu_min, key = cfg.frequency.min * cfg.frequency.h, "keys 'frequency.min' x 'frequency.h'"
    samples = cfg.periods * 2 * math.pi / mu_min
    require_memory(sweep_bytes(samples), f"{config or 'sweep-coning'}: {samples:.3g} gyro "
                   f"samples in the largest case (key 'periods' {cfg.periods}, smallest μ "
                   f"{mu_min:.3g} rad from {key})", "raise the smallest μ or lower 'periods'")

    prepare(scheduler)
    parts = sweep_parts(cfg, output, resume, force)
    try:
        with task_progress(quiet, "sweep") as bar:
            df = run_sweep(cfg, progress=bar, scheduler=scheduler, parts=parts,
                           report=lambda line: summary(quiet, f"sweep-coning: {line}"))
    except BaseException as exc:
        if not isinstance(exc, Exception):            # Ctrl-C, SIGTERM
            kept_hint(quiet, parts, "sweep-coning")
        raise
    meta = {"command": "sweep-coning", "config": to_dict(cfg), "frame": "enu-rfu"}
    fits = fit_models(df, cfg.fit)
    parts.discard()                           # every result is in memory
    with atomic_set(force):                   # both files or neither; the sweep last
        write_yaml_artefact(fits_path, "coning_fits", {"fits": fits}, force=force,
                            meta={"config": to_dict(cfg), "source": str(output)})
        write_table(output, df, "coning_sweep", SWEEP_UNITS, meta, force=force)
    summary(quiet, f"wrote {output} ({len(df)} rows) and {fits_path}", err=True)

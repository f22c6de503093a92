"""`sinscli sweep-coning`: drift over μ / frequency, method, phase, amplitude; model fits."""

from __future__ import annotations

import click

from sinscli.cli.options import (OutputFile, config_option, force_option, output_option,
                                 progress, quiet_option, set_option)


@click.command(name="sweep-coning")
@config_option
@output_option(help="Parquet of drift results, one row per case.")
@click.option("--fits", "fits_path", type=OutputFile(), default=None,
              help="YAML of model fits (11)-(13) [default: OUTPUT with .fits.yaml in place "
                   "of .parquet].")
@click.option("--method", "methods", multiple=True, help="Method(s), overriding 'methods'.")
@set_option("mu.points=21")
@force_option
@quiet_option
def sweep_coning(config, output, fits_path, methods, overrides, force, quiet):
    """Coning-drift sweep with fits of the thesis's drift models (11)–(13). The sweep and
    its fits are written together or not at all.

    \b
    Example:
      sinscli sweep-coning -c configs/thesis/fig5.yaml -o runs/fig5.parquet
      sinscli sweep-coning -c configs/thesis/fig5.yaml --method SAKS3h4 \\
          --set mu.points=21 -o runs/saks.parquet
    """
    import math

    from sinscli.cli.options import load_with_set, summary
    from sinscli.cli.outputs import prepare_outputs, sibling
    from sinscli.config import load_config, merge, to_dict
    from sinscli.drift.sweep import SWEEP_UNITS, SweepConfig, fit_models, run_sweep
    from sinscli.io import atomic_set, write_table, write_yaml_artefact
    from sinscli.memory import require_memory, sweep_bytes

    def load(ov):
        return load_config(config, SweepConfig, merge(ov, {"methods": list(methods)})
                           if methods else ov)

    cfg = load_with_set(overrides, load, config)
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

    def bar(items):
        with progress(items, quiet, "sweep") as it:
            yield from it

    df = run_sweep(cfg, progress=bar)
    meta = {"command": "sweep-coning", "config": to_dict(cfg), "frame": "enu-rfu"}
    fits = fit_models(df, cfg.fit)
    with atomic_set(force):                   # both files or neither; the sweep last
        write_yaml_artefact(fits_path, "coning_fits", {"fits": fits}, force=force,
                            meta={"config": to_dict(cfg), "source": str(output)})
        write_table(output, df, "coning_sweep", SWEEP_UNITS, meta, force=force)
    summary(quiet, f"wrote {output} ({len(df)} rows) and {fits_path}", err=True)

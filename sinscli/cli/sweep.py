"""`sinscli sweep-coning`: drift over μ / frequency, method, phase, amplitude; model fits."""

from __future__ import annotations

from pathlib import Path

import click

from sinscli.cli.options import (config_option, force_option, output_option, progress,
                                 quiet_option, set_option)


@click.command(name="sweep-coning")
@config_option
@output_option(help="Parquet of drift results, one row per case.")
@click.option("--fits", "fits_path", type=click.Path(dir_okay=False, path_type=Path),
              default=None,
              help="YAML of model fits (11)-(13) [default: OUTPUT with .fits.yaml in place "
                   "of .parquet].")
@click.option("--method", "methods", multiple=True, help="Method(s), overriding 'methods'.")
@set_option
@force_option
@quiet_option
def sweep_coning(config, output, fits_path, methods, overrides, force, quiet):
    """Coning-drift sweep with fits of the thesis's drift models (11)–(13).

    \b
    Example:
      sinscli sweep-coning -c configs/thesis/fig5.yaml -o runs/fig5.parquet
      sinscli sweep-coning -c configs/thesis/fig5.yaml --method SAKS3h4 \\
          --set mu.points=21 -o runs/saks.parquet
    """
    from sinscli.cli.options import parse_set
    from sinscli.cli.outputs import prepare_outputs, sibling
    from sinscli.config import load_config, merge, to_dict
    from sinscli.drift.sweep import SWEEP_UNITS, SweepConfig, fit_models, run_sweep
    from sinscli.io import write_table, write_yaml_artefact

    extra = parse_set(overrides)
    if methods:
        extra = merge(extra, {"methods": list(methods)})
    cfg = load_config(config, SweepConfig, extra)
    fits_path = fits_path or sibling(output, ".fits.yaml")
    prepare_outputs([output, fits_path], [config], force)

    def bar(items):
        with progress(items, quiet, "sweep") as it:
            yield from it

    df = run_sweep(cfg, progress=bar)
    meta = {"command": "sweep-coning", "config": to_dict(cfg), "frame": "enu-rfu"}
    fits = fit_models(df, cfg.fit)
    write_table(output, df, "coning_sweep", SWEEP_UNITS, meta, force=force)
    write_yaml_artefact(fits_path, "coning_fits", {"fits": fits}, force=force,
                        meta={"config": to_dict(cfg), "source": str(output)})
    click.echo(f"wrote {output} ({len(df)} rows) and {fits_path}", err=True)

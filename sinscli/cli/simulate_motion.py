"""`sinscli simulate motion`."""

from __future__ import annotations

import click

from sinscli.cli.options import config_option, force_option, output_option, set_option


@click.command(name="motion")
@config_option
@output_option(help="IMU Parquet with exact gyro outputs and truth attitude.")
@set_option
@force_option
def motion(config, output, overrides, force):
    """Exact IMU record of a reference motion (coning, cone, rotation, static).

    The outputs are ideal (no sensor errors, nothing random), so there is no --seed.

    \b
    Example:
      sinscli simulate motion -c configs/thesis/fig4.yaml -o runs/fig4_imu.parquet
      sinscli simulate motion --set motion.kind=cone --set duration=60 -o cone.parquet
    """
    from sinscli.cli.options import parse_set
    from sinscli.cli.outputs import prepare_outputs
    from sinscli.config import load_config, to_dict
    from sinscli.io import write_table
    from sinscli.motion.config import SimulationConfig, simulate_record

    cfg = load_config(config, SimulationConfig, parse_set(overrides))
    prepare_outputs([output], [config], force)
    df, units, meta = simulate_record(cfg)
    meta.update({"command": "simulate motion", "config": to_dict(cfg)})
    write_table(output, df, "imu", units, meta, force=force)
    click.echo(f"wrote {output} ({len(df)} samples)", err=True)

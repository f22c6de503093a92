"""`sinscli simulate motion`."""

from __future__ import annotations

import click

from sinscli.cli.options import PARQUET
from sinscli.cli.options import config_option, force_option, output_option, quiet_option, \
    set_option


@click.command(name="motion")
@config_option
@output_option(help="IMU Parquet with exact gyro outputs and truth attitude.",
               suffixes=PARQUET, what="an IMU Parquet")
@set_option("motion.omega_hz=2")
@force_option
@quiet_option
def motion(config, output, overrides, force, quiet):
    """Exact IMU record of a reference motion (coning, cone, rotation, static).

    The outputs are ideal (no sensor errors, nothing random), so there is no --seed.
    μ = ω h may not exceed 3 rad (as in sweep-coning). The record is written as it is
    computed, so memory stays bounded whatever its length.

    \b
    Example:
      sinscli simulate motion -c configs/thesis/fig4.yaml -o runs/fig4_imu.parquet
      sinscli simulate motion --set motion.kind=cone --set duration=60 -o cone.parquet
      sinscli simulate motion -c configs/thesis/fig4.yaml --set motion.omega_hz=2 \\
          -o runs/fig4_fast.parquet
    """
    from sinscli.cli.options import load_with_set, steps, summary
    from sinscli.cli.outputs import prepare_outputs
    from sinscli.config import load_config
    from sinscli.motion.config import SimulationConfig
    from sinscli.motion.record_stream import part_count, write_record

    cfg = load_with_set(overrides, lambda ov: load_config(config, SimulationConfig, ov), config)
    prepare_outputs([output], [config], force)
    with steps(quiet, "simulate motion", part_count(cfg)) as advance:
        # the file of sinscli.api.simulate_motion(cfg).save(output), byte for byte
        rows = write_record(cfg, output, force=force, command="simulate motion",
                            progress=advance)
    summary(quiet, f"wrote {output} ({rows} samples)", err=True)

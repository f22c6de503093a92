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
    μ = ω h may not exceed 3 rad (as in sweep-coning); a record larger than the memory
    available is refused before anything is computed.

    \b
    Example:
      sinscli simulate motion -c configs/thesis/fig4.yaml -o runs/fig4_imu.parquet
      sinscli simulate motion --set motion.kind=cone --set duration=60 -o cone.parquet
      sinscli simulate motion -c configs/thesis/fig4.yaml --set motion.omega_hz=2 \\
          -o runs/fig4_fast.parquet
    """
    from sinscli.cli.options import load_with_set, steps, summary
    from sinscli.cli.outputs import prepare_outputs
    from sinscli.api import simulate_motion
    from sinscli.config import load_config
    from sinscli.motion.config import SimulationConfig

    cfg = load_with_set(overrides, lambda ov: load_config(config, SimulationConfig, ov), config)
    prepare_outputs([output], [config], force)
    with steps(quiet, "simulate motion", 2) as advance:
        rec = simulate_motion(cfg, name=str(config) if config else "simulate motion")
        advance("simulated")
        rec.meta["command"] = "simulate motion"
        rec.save(output, force=force)
        advance("written")
    summary(quiet, f"wrote {output} ({len(rec)} samples)", err=True)

"""`sinscli simulate calibration`: a calibration session on a stand, from a schedule."""

from __future__ import annotations

from pathlib import Path

import click

from sinscli.cli.options import config_option, force_option, output_option, quiet_option, \
    seed_option, set_option


@click.command(name="calibration")
@config_option
@seed_option
@output_option(help="Session to write (IMU Parquet with section labels).")
@click.option("--stand-states", "stand_states", type=click.Path(dir_okay=False, path_type=Path),
              help="Stand states to write [default: OUTPUT with .stand.parquet in place "
                   "of .parquet].")
@set_option
@force_option
@quiet_option
def calibration(config, seed, output, stand_states, overrides, force, quiet):
    """Simulate a calibration session: raw IMU outputs per sample, labelled by position,
    from a schedule YAML (positions, site, sensor model, stand errors), and the stand
    states of the schedule (commanded and actual, nominal and true inputs).

    \b
    Example:
      sinscli simulate calibration --config configs/calibration/spatial.yaml --seed 1 \\
          -o runs/spatial_session.parquet
      sinscli calibrate runs/spatial_session.parquet -o runs/spatial_cal.yaml
    """
    if config is None:
        raise click.UsageError("Missing option '--config' (a schedule YAML, e.g. "
                               "configs/calibration/spatial.yaml).")
    from sinscli.calibration.schedules import ScheduleSpec
    from sinscli.calibration.session import simulate_session
    from sinscli.cli.options import parse_set
    from sinscli.cli.outputs import prepare_outputs, seeded, sibling
    from sinscli.config import load_config
    from sinscli.io import write_table

    rng, seed_meta = seeded(seed)
    spec = load_config(config, ScheduleSpec, parse_set(overrides))
    states_path = stand_states or sibling(output, ".stand.parquet")
    prepare_outputs([output, states_path], [config], force)
    sim = simulate_session(spec, rng, str(config))
    common = {"command": "simulate calibration", "config_file": str(config), **seed_meta}
    write_table(states_path, sim.stand_states, "calibration_stand_states", sim.stand_units,
                {**common, "session": str(output)}, force=force)
    write_table(output, sim.data, "imu", sim.units, {**sim.meta, **common,
                                                     "stand_states": str(states_path)},
                force=force)
    if not quiet:
        click.echo(f"{output}: {len(sim.data)} samples, {len(sim.schedule.positions)} positions "
                   f"({spec.name}, method {spec.method}), seed {seed_meta['seed']}; stand "
                   f"states in {states_path}")

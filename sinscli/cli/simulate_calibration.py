"""`sinscli simulate calibration`: a calibration session on a stand, from a schedule."""

from __future__ import annotations

import click

from sinscli.cli.options import OutputFile, config_option, force_option, output_option, \
    quiet_option, seed_option, set_option


@click.command(name="calibration")
@config_option
@seed_option
@output_option(help="Session to write (IMU Parquet with section labels).")
@click.option("--stand-states", "stand_states", type=OutputFile(),
              help="Stand states to write [default: OUTPUT with .stand.parquet in place "
                   "of .parquet].")
@set_option("sample_rate_hz=5")
@force_option
@quiet_option
def calibration(config, seed, output, stand_states, overrides, force, quiet):
    """Simulate a calibration session: raw IMU outputs per sample, labelled by position,
    from a schedule YAML (positions, site, sensor model, stand errors), and the stand
    states of the schedule (commanded and actual, nominal and true inputs). Both files are
    written, or neither; a session larger than the memory available is refused first.

    \b
    Example:
      sinscli simulate calibration --config configs/calibration/spatial.yaml --seed 1 \\
          -o runs/spatial_session.parquet
      sinscli calibrate runs/spatial_session.parquet -o runs/spatial_cal.yaml
      sinscli simulate calibration -c configs/calibration/six_position.yaml \\
          --set sample_rate_hz=5 --seed 2 -o runs/six_session.parquet
    """
    if config is None:
        raise click.UsageError("Missing option '--config' (a schedule YAML, e.g. "
                               "configs/calibration/spatial.yaml).")
    from sinscli.calibration.schedules import ScheduleSpec, resolve
    from sinscli.api import simulate_calibration
    from sinscli.cli.options import load_with_set, steps, summary
    from sinscli.cli.outputs import prepare_outputs, seeded, sibling
    from sinscli.config import load_config
    from sinscli.io import atomic_set, write_table
    from sinscli.memory import require_memory, session_bytes

    _, seed_meta = seeded(seed)
    spec = load_with_set(overrides, lambda ov: load_config(config, ScheduleSpec, ov), config)
    states_path = stand_states or sibling(output, ".stand.parquet")
    prepare_outputs([output, states_path], [config], force)
    fs = spec.sample_rate_hz
    n = sum(round(p.duration_s * fs) for p in resolve(spec, str(config)).positions)
    require_memory(session_bytes(n), f"{config}: {n:.3g} samples (key 'sample_rate_hz' "
                   f"{fs:g} Hz over {n / fs:g} s of positions)",
                   "lower 'sample_rate_hz' or shorten the positions")
    with steps(quiet, "simulate calibration", 2) as advance:
        sim = simulate_calibration(spec, seed=seed_meta["seed"], name=str(config))
        advance("simulated")
        rec = sim.record
        common = {"command": "simulate calibration", "config_file": str(config), **seed_meta}
        meta = {k: v for k, v in rec.meta.items() if k not in ("units", "seed")}
        with atomic_set(force):               # both files or neither; the session last
            write_table(states_path, sim.stand_states, "calibration_stand_states",
                        sim.stand_units, {**common, "session": str(output)}, force=force)
            write_table(output, rec.data, "imu", rec.units,
                        {**meta, **common, "stand_states": str(states_path)}, force=force)
        advance("written")
    summary(quiet, f"{output}: {len(rec)} samples, {len(sim.schedule.positions)} positions "
                   f"({spec.name}, method {spec.method}), seed {seed_meta['seed']}; stand "
                   f"states in {states_path}")

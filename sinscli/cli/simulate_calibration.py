"""`sinscli simulate calibration`: a calibration session on a stand, from a schedule."""

from __future__ import annotations

import click

from sinscli.cli.options import PARQUET
from sinscli.cli.options import OutputFile, config_option, force_option, output_option, \
    quiet_option, seed_option, set_option


@click.command(name="calibration")
@config_option
@seed_option
@output_option(help="Session to write (IMU Parquet with section labels).", suffixes=PARQUET,
               what="an IMU Parquet")
@click.option("--stand-states", "stand_states", type=OutputFile(PARQUET, "a Parquet"),
              help="Stand states to write [default: OUTPUT with .stand.parquet in place "
                   "of .parquet].")
@click.option("--csv", "csv_path", type=OutputFile((".csv",), "a CSV"),
              help="Also write the raw words as a logger would (CSV n_samples, gyr_*, acc_*; "
                   "encoding of the config's 'output.encoding'); needs an 'output:' block.")
@set_option("sample_rate_hz=5")
@force_option
@quiet_option
def calibration(config, seed, output, stand_states, csv_path, overrides, force, quiet):
    """Simulate a calibration session: raw IMU outputs per sample, labelled by position,
    from a schedule YAML (positions, site, sensor model, stand errors), and the stand
    states of the schedule (commanded and actual, nominal and true inputs). Both files are
    written, or neither; a session larger than the memory available is refused first.

    A hand-made schedule (``hand: true``, ``method: multipose``) is recorded continuously,
    the moves between positions included; an ``output:`` block (bits, encoding, gyro and
    accelerometer sensitivities) makes the outputs counts, as a raw recording imported.

    \b
    Example:
      sinscli simulate calibration --config configs/calibration/spatial.yaml --seed 1 \\
          -o runs/spatial_session.parquet
      sinscli calibrate runs/spatial_session.parquet -o runs/spatial_cal.yaml
      sinscli simulate calibration -c configs/calibration/six_position.yaml \\
          --set sample_rate_hz=5 --seed 2 -o runs/six_session.parquet
      sinscli simulate calibration -c configs/calibration/ferraris_hand.yaml --seed 1 \\
          -o runs/hand_session.parquet --csv runs/hand_session.csv
    """
    if config is None:
        raise click.UsageError("Missing option '--config' (a schedule YAML, e.g. "
                               "configs/calibration/spatial.yaml).")
    from sinscli.calibration.schedules import ScheduleSpec, resolve
    from sinscli.calibration.session import expected_samples
    from sinscli.api import simulate_calibration
    from sinscli.cli.options import load_with_set, steps, summary
    from sinscli.cli.outputs import prepare_outputs, seeded, sibling
    from sinscli.config import load_config
    from sinscli.io import atomic_set, write_table
    from sinscli.sensors.raw import write_raw_csv
    from sinscli.memory import require_memory, session_bytes

    _, seed_meta = seeded(seed)
    spec = load_with_set(overrides, lambda ov: load_config(config, ScheduleSpec, ov), config)
    states_path = stand_states or sibling(output, ".stand.parquet")
    if csv_path is not None and spec.output is None:
        raise click.UsageError(f"--csv needs an 'output:' block in {config} (raw counts).")
    outputs = [output, states_path] + ([csv_path] if csv_path is not None else [])
    prepare_outputs(outputs, [config], force)
    fs = spec.sample_rate_hz
    n = expected_samples(resolve(spec, str(config)))
    require_memory(session_bytes(n), f"{config}: {n:.3g} samples (key 'sample_rate_hz' "
                   f"{fs:g} Hz over {n / fs:g} s of positions)",
                   "lower 'sample_rate_hz' or shorten the positions")
    with steps(quiet, "simulate calibration", 2) as advance:
        sim = simulate_calibration(spec, seed=seed_meta["seed"], name=str(config))
        advance("simulated")
        rec = sim.record
        common = {"command": "simulate calibration", "config_file": str(config), **seed_meta}
        meta = {k: v for k, v in rec.meta.items() if k not in ("units", "seed")}
        with atomic_set(force):               # all files or none; the session last
            if csv_path is not None:
                write_raw_csv(csv_path, rec, spec.output, force)
            write_table(states_path, sim.stand_states, "calibration_stand_states",
                        sim.stand_units, {**common, "session": str(output)}, force=force)
            write_table(output, rec.data, "imu", rec.units,
                        {**meta, **common, "stand_states": str(states_path)}, force=force)
        advance("written")
    n_pos = len(sim.schedule.positions) or len(sim.record.meta["calibration_session"]
                                                ["truth"]["hand"]["poses"])
    summary(quiet, f"{output}: {len(rec)} samples, {n_pos} positions "
                   f"({spec.name}, method {spec.method}), seed {seed_meta['seed']}; stand "
                   f"states in {states_path}")

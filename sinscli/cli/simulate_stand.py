"""`sinscli simulate stand`: a stand session (fixed base, rotations, coning) with exact truth."""

from __future__ import annotations

import click

from sinscli.cli.options import PARQUET
from sinscli.cli.options import config_option, force_option, output_option, quiet_option, \
    seed_option, set_option


@click.command(name="stand")
@config_option
@seed_option
@output_option(help="IMU Parquet with sensor outputs and the exact truth.", suffixes=PARQUET,
               what="an IMU Parquet")
@set_option("sample_rate_hz=400")
@force_option
@quiet_option
def stand(config, seed, output, overrides, force, quiet):
    """Simulate a stand session at a site on the Earth: segments of fixed base, constant
    rotation and coning (config key 'segments'), the gyros sensing the Earth's rate, the
    outputs through the sensor models (bias, scale factor, cross-coupling, instabilities,
    noise, quantization); gyros as increments or rates, accelerometers as specific force
    or velocity increments. The truth attitude (relative to ENU) is exact.

    \b
    Example:
      sinscli simulate stand -c configs/thesis/ch5_fixed_base.yaml --seed 1 \\
          -o runs/ch5_fixed_base.parquet
      sinscli simulate stand -c configs/thesis/ch5_rotation_z.yaml --seed 1 \\
          --set gyro_kind=rate --set accel_kind=specific_force \\
          -o runs/ch5_rotation_z_rate.parquet
    """
    if config is None:
        raise click.UsageError("Missing option '--config' (a stand-session YAML, e.g. "
                               "configs/thesis/ch5_fixed_base.yaml).")
    from sinscli.cli.options import load_with_set, steps, summary
    from sinscli.cli.outputs import prepare_outputs, seeded
    from sinscli.api import simulate_stand
    from sinscli.config import load_config
    from sinscli.memory import require_memory
    from sinscli.motion.stand import StandSessionConfig, stand_memory_bytes

    cfg = load_with_set(overrides, lambda ov: load_config(config, StandSessionConfig, ov), config)
    prepare_outputs([output], [config], force)
    _, seed_meta = seeded(seed)
    require_memory(stand_memory_bytes(cfg), f"{config}: {cfg.samples:.3g} samples (key "
                   f"'sample_rate_hz' {cfg.sample_rate_hz:g} Hz over the segments)",
                   "lower 'sample_rate_hz' or shorten the segments")
    with steps(quiet, "simulate stand", 2) as advance:
        rec = simulate_stand(cfg, seed=seed_meta["seed"])
        advance("simulated")
        rec.meta.update({"command": "simulate stand", "config_file": str(config)})
        rec.save(output, force=force)
        advance("written")
    summary(quiet, f"wrote {output} ({len(rec)} samples, {len(cfg.segments)} segments, "
                   f"seed {seed_meta['seed']})", err=True)

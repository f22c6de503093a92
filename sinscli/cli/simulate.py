"""`sinscli simulate`: a group, one subcommand per kind of recording."""

from __future__ import annotations

import click

from sinscli.cli.main import LazyGroup

SIMULATIONS = {
    "motion": ("sinscli.cli.simulate_motion", "motion",
               "Coning, cone, rotation or fixed base, with exact truth."),
    "calibration": ("sinscli.cli.simulate_calibration", "calibration",
                    "A calibration session on a stand, from a schedule."),
    "stand": ("sinscli.cli.simulate_stand", "stand", "Stand session: fixed base, rotation, coning."),
}


@click.group(cls=LazyGroup, lazy_commands=SIMULATIONS)
def simulate():
    """Generate IMU recordings with exact truth from a YAML config (and a seed where
    noise is simulated).

    \b
    Example:
      sinscli simulate motion --config configs/thesis/fig4.yaml -o runs/coning.parquet
    """

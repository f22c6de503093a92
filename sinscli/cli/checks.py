"""The ``--no-check NAME`` option of ``import`` and ``calibrate``, and the warning each
override prints (an overridden check never passes silently)."""

from __future__ import annotations

import click

from sinscli.plausibility.base import ACCEL_BAND, CHECKS, RATE_BAND_HZ, TURN_BAND

_WHAT = {
    "sample-rate": f"sample rate within {RATE_BAND_HZ[0]:g} Hz ... {RATE_BAND_HZ[1] / 1e3:g} kHz",
    "accel-units": f"median static |f| within {ACCEL_BAND[0]:g} ... {ACCEL_BAND[1]:g} times "
                   "the local gravity",
    "gyro-units": f"integrated turns within {TURN_BAND[0]:g} ... {TURN_BAND[1]:g} times the "
                  "schedule's (or a static reading under 20 deg/s, or rates under 4000 deg/s)",
    "rotation-direction": "every turn in the schedule's direction, on every axis",
    "hold-durations": "a schedule's labelled sections last 1/3 ... 3 times their scheduled "
                      "durations (median)",
    "gravity-turns": "the gyro, integrated over the time stamps, turns gravity between static "
                     "holds as the accelerometers saw it turn (median miss at most half the tilt)",
    "earth-rate": "the static holds' mean gyro rates change as the Earth's rate in their "
                  "attitudes does, 0.5 ... 2 times (a gyro that resolves it)",
    "scale-factor": "estimated matrix diagonal within 1 +- 0.5 (calibrate only)",
}


def no_check_option(names: tuple[str, ...] = CHECKS):
    """``--no-check NAME`` (repeatable) over the checks ``names`` and ``all``."""
    listing = "; ".join(f"{n}: {_WHAT[n]}" for n in names)
    return click.option(
        "--no-check", "no_check", multiple=True, type=click.Choice((*names, "all")),
        metavar="NAME",
        help="Accept the input although plausibility check NAME fails (repeatable; 'all' for "
             "every check). The override and the measured figure are recorded in the output's "
             f"metadata under 'plausibility' and printed as a warning. Checks: {listing}.")


def warn_overrides(records: dict) -> None:
    """One warning line on stderr per overridden check."""
    for name, r in records.items():
        if r.get("status") == "overridden":
            click.echo(f"warning: check {name} overridden ({r.get('override')}): "
                       f"{r.get('message')}", err=True)

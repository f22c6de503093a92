"""`sinscli import`: a CSV recording into the IMU Parquet schema."""

from __future__ import annotations

from pathlib import Path

import click

from sinscli.cli.checks import no_check_option
from sinscli.cli.options import force_option, input_argument, output_option, quiet_option


@click.command(name="import")
@input_argument("recording")
@click.option("--map", "mapping", required=True,
              type=click.Path(dir_okay=False, path_type=Path),
              help="YAML mapping: columns, units, sample rate or time column, sections, "
                   "schedule.")
@output_option(help="IMU Parquet to write.")
@no_check_option()
@force_option
@quiet_option
def import_cmd(recording, mapping, output, no_check, force, quiet):
    """Turn a CSV recording into an IMU Parquet through a YAML mapping (columns, units,
    sample rate or time column, rate or increment outputs, section labels from a column or
    a JSON of sample ranges, and the calibration schedule it followed). Before anything is
    written the declared units must fit the data (sample rate, gravity at rest, the
    schedule's turns and their directions); --no-check NAME overrides one check.

    \b
    Example:
      sinscli import configs/real/example_ferraris_session.csv \\
          --map configs/real/ferraris_mapping.yaml -o runs/ferraris_session.parquet
    """
    from sinscli.cli.checks import warn_overrides
    from sinscli.cli.outputs import prepare_outputs
    from sinscli.importing import import_csv
    from sinscli.io import write_table
    from sinscli.plausibility.base import summary

    prepare_outputs([output], [recording, mapping], force)
    if recording.is_file():
        from sinscli.memory import import_bytes, require_memory

        size = recording.stat().st_size
        require_memory(import_bytes(size), f"{recording}: {size / 1e6:.4g} MB of CSV text",
                       "split the recording")
    data, units, meta = import_csv(recording, mapping, no_check)
    write_table(output, data, "imu", units, {**meta, "command": "import"}, force=force)
    warn_overrides(meta["plausibility"])
    if not quiet:
        n_sec = data["section"].nunique() - int((data["section"] == "").any()) \
            if "section" in data else 0
        click.echo(f"{output}: {len(data)} samples at {1.0 / meta['sample_interval_s']:g} Hz, "
                   f"{n_sec} section(s)")
        if summary(meta["plausibility"]):
            click.echo(f"  {summary(meta['plausibility'])}")

"""`sinscli export`: a Parquet artefact as CSV or JSON lines."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from sinscli.cli.options import force_option, input_argument, quiet_option


@click.command(name="export")
@input_argument("artefact")
@click.option("-o", "--output", "output", required=True,
              help="CSV or JSON-lines file (.csv, .jsonl), or - for standard output.")
@click.option("--columns", default=None, metavar="A,B,...",
              help="Columns to write, in this order [default: all].")
@click.option("--angles", type=click.Choice(["rad", "deg"]), default="rad", show_default=True,
              help="Unit of angles and angular rates (columns in rad or rad/s).")
@click.option("--format", "fmt", type=click.Choice(["csv", "jsonl"]), default=None,
              help="Format [default: from the extension; csv for -].")
@force_option
@quiet_option
def export(artefact, output, columns, angles, fmt, force, quiet):
    """Write a sinscli Parquet artefact (attitude, IMU record, sweep, Allan curve, ...) as
    CSV or JSON lines: the chosen columns, each named with its unit (yaw_deg, t_s), every
    value in the shortest form that reads back the same number.

    \b
    Example:
      sinscli export runs/fig4_attitude.parquet -o runs/fig4_attitude.csv --angles deg \\
          --columns t,yaw,pitch,roll,err_angle
      sinscli export runs/fig4_imu.parquet -o runs/fig4_imu.jsonl
    """
    from sinscli.cli.options import summary
    from sinscli.io import atomic_path
    from sinscli.io.export import format_of, plan, write

    cols = [c.strip() for c in columns.split(",") if c.strip()] if columns is not None else None
    if cols is not None and not cols:
        raise click.BadParameter(f"{columns!r} names no column (give A,B,...; leave "
                                 "--columns out for all)", param_hint="'--columns'")
    twice = sorted({c for c in cols or () if cols.count(c) > 1})
    if twice:
        raise click.BadParameter(f"{', '.join(map(repr, twice))} given twice (each column is "
                                 "written once)", param_hint="'--columns'")
    if output == "-":
        from sinscli.cli.main import data_on_stdout

        data_on_stdout()
        pf, spec = plan(artefact, cols, angles)
        write(sys.stdout, pf, spec, fmt or "csv", artefact)
        return
    fmt = format_of(output, fmt)
    pf, spec = plan(artefact, cols, angles)
    from sinscli.cli.outputs import prepare_outputs

    prepare_outputs([Path(output)], [artefact], force)
    with atomic_path(output, force) as tmp, open(tmp, "w", encoding="utf-8", newline="") as f:
        rows = write(f, pf, spec, fmt, artefact)
    summary(quiet, f"wrote {output} ({rows} rows, {len(spec)} columns, {fmt})", err=True)

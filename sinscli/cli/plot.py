"""`sinscli plot`: the figure of an artefact."""

from __future__ import annotations

import click

from sinscli.cli.options import OutputFile, force_option, input_argument, quiet_option


@click.command(name="plot")
@input_argument("artefact")
@click.option("-o", "--output", "output", required=True,
              type=OutputFile((".png", ".svg", ".pdf"), "a figure"),
              help="Figure to write (.png, .svg or .pdf, as the extension says).")
@click.option("--title", default=None, help="Title [default: the file and its schema].")
@force_option
@quiet_option
def plot(artefact, output, title, force, quiet):
    """Draw an artefact: an attitude (angles in degrees, errors against truth or the
    reference when present), an IMU record (rates, specific force, sections, the static
    windows the detector finds), an Allan deviation curve (or a noise YAML's), a coning
    sweep, a calibration YAML (per position: |calibrated f| - g, and each triad's mean
    error before and after).

    \b
    Example:
      sinscli plot runs/fig4_attitude.parquet -o runs/fig4_attitude.png
      sinscli plot runs/fig4_imu.parquet -o runs/fig4_imu.svg
    """
    from sinscli.cli.options import summary
    from sinscli.cli.outputs import prepare_outputs
    from sinscli.plot import figure_of, save

    prepare_outputs([output], [artefact], force)
    save(figure_of(artefact, title), output)
    summary(quiet, f"wrote {output}", err=True)

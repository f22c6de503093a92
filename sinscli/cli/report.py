"""`sinscli report`: figures and tables of a run folder, with an index.html."""

from __future__ import annotations

from pathlib import Path

import click

from sinscli.cli.options import force_option, output_dir_option


@click.command(name="report")
@click.argument("run_dir", type=click.Path(path_type=Path))
@output_dir_option(help="Report folder to write (created if absent).")
@click.option("--item", "items", multiple=True, metavar="NAME",
              help="Build only this item (repeatable); default: every registered item.")
@force_option
def report(run_dir, output, items, force):
    """Build every figure (PNG + SVG) and table (Markdown + CSV) whose artefacts exist in
    RUN_DIR, and an index.html that shows each next to the thesis's claim.

    Missing or damaged artefacts do not stop the report: the items that need them are
    listed in the index with the reason, and on stderr.

    \b
    Example:
      sinscli report runs/thesis -o runs/thesis/report --force
    """
    from sinscli.cli.outputs import refuse_shared

    # whether the folder may be written (empty, or --force) is build_report's check
    refuse_shared([output], [run_dir])
    from sinscli.report.build import build_report

    summary = build_report(run_dir, output, force=force, items=list(items) or None)
    for line in summary.problems():
        click.echo(f"  {line}", err=True)
    click.echo(summary.line())

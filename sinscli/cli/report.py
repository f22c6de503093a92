"""`sinscli report`: figures and tables of a run folder, with an index.html."""

from __future__ import annotations

from pathlib import Path

import click

from sinscli.cli.options import force_option, output_dir_option, quiet_option


@click.command(name="report")
@click.argument("run_dir", type=click.Path(path_type=Path))
@output_dir_option(help="Report folder to write (created if absent).")
@click.option("--item", "items", multiple=True, metavar="NAME",
              help="Build only this item (repeatable); default: every registered item.")
@force_option
@quiet_option
def report(run_dir, output, items, force, quiet):
    """Build every figure (PNG + SVG) and table (Markdown + CSV) whose artefacts exist in
    RUN_DIR, and an index.html that shows each next to the thesis's claim.

    Missing or damaged artefacts do not stop the report: the items that need them are
    listed in the index with the reason, and on stderr; the command then exits 1 if an
    item was damaged or failed (or an item asked for with --item was not built), naming
    it, and 0 if items were only missing their artefacts. The report's files are written
    all or none: if one cannot be written (disk full, interrupted), the previous report
    stays as it was and the command exits 1.

    \b
    Example:
      sinscli report runs/thesis -o runs/thesis/report --force
    """
    from sinscli.cli.options import progress, summary
    from sinscli.cli.outputs import refuse_shared
    from sinscli.errors import ArtefactError
    from sinscli.io import clean_stale_temporaries

    # whether the folder may be written (empty, or --force) is build_report's check
    refuse_shared([output], [run_dir])
    from sinscli.report.build import build_report

    created = not output.exists()
    if output.is_dir():
        clean_stale_temporaries(output)      # a killed run's, before the "not empty" check

    def bar(things):
        with progress(things, quiet, "report") as it:
            yield from it

    result = _build(build_report, run_dir, output,
                    {"force": force, "items": list(items) or None, "progress": bar}, created)
    for line in result.problems():
        click.echo(f"  {line}", err=True)
    summary(quiet, result.line())
    # the index is written either way; an item that could not be built (damaged or
    # failed, or missing when asked for by --item) makes the run a failure
    bad = [r for r in result.results
           if r.status in ("damaged", "failed") or (items and r.status != "built")]
    if bad:
        names = ", ".join(f"{r.item.name} ({r.status})" for r in bad)
        raise ArtefactError(f"{output}: {len(bad)} report item(s) not built: {names}; "
                            f"the rest is in {result.index}")


def _build(build_report, run_dir, output, kwargs, created):
    from sinscli.io import atomic_set

    try:
        with atomic_set(force=True) as files:    # every file of the report, or none
            if output.is_dir():
                files.protect(output)            # what the report deletes comes back on failure
            return build_report(run_dir, output, **kwargs)
    except BaseException:
        if created and output.is_dir() and not any(output.iterdir()):
            output.rmdir()                    # no empty folder left by a failed first run
        raise

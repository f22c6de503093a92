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
    listed in the index with the reason, and on stderr. The report's files are written
    all or none: if one cannot be written (disk full, interrupted), the previous report
    stays as it was and the command exits 1.

    \b
    Example:
      sinscli report runs/thesis -o runs/thesis/report --force
    """
    import inspect

    from sinscli.cli.options import progress, steps, summary
    from sinscli.cli.outputs import refuse_shared
    from sinscli.io import clean_stale_temporaries

    # whether the folder may be written (empty, or --force) is build_report's check
    refuse_shared([output], [run_dir])
    from sinscli.report.build import build_report

    created = not output.exists()
    if output.is_dir():
        clean_stale_temporaries(output)      # a killed run's, before the "not empty" check
    kwargs = {"force": force, "items": list(items) or None}
    if "progress" in inspect.signature(build_report).parameters:
        def bar(things):
            with progress(things, quiet, "report") as it:
                yield from it
        kwargs["progress"] = bar
        result = _build(build_report, run_dir, output, kwargs, created)
    else:
        with steps(quiet, "report", 1) as advance:
            result = _build(build_report, run_dir, output, kwargs, created)
            advance("written")
    for line in result.problems():
        click.echo(f"  {line}", err=True)
    summary(quiet, result.line())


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

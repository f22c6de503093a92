"""The report: figures and tables of a run folder, with an index.html, and their analysis.

Each figure or table is one module of :mod:`sinscli.report.items`, registered with
:mod:`sinscli.report.registry` with the artefacts it reads; the thesis's numbers and claims
are in :mod:`sinscli.report.thesis`. :func:`sinscli.report.build.build_report` runs every
item whose inputs exist. Importing this package does not import matplotlib.
"""


def build_report(run_dir, out_dir, force=False, items=None):
    """See :func:`sinscli.report.build.build_report`."""
    from sinscli.report.build import build_report as _build

    return _build(run_dir, out_dir, force=force, items=items)


__all__ = ["build_report"]

"""Which figure an artefact gets: a Parquet by its schema (:data:`.figures.DRAWERS`), a
YAML by its kind (:mod:`.yaml_figures`)."""

from __future__ import annotations

from pathlib import Path

from sinscli.errors import ArtefactError
from sinscli.plot.figures import DRAWERS

#: YAML artefact kinds with a figure (:mod:`sinscli.plot.yaml_figures`)
YAML_KINDS = ("calibration", "noise_terms", "coning_fits")


def figure_of(path, title: str | None = None):
    """The figure of the artefact at ``path``: a Parquet's schema's drawer, or a
    calibration's residuals per position, or a noise analysis's Allan curve."""
    from sinscli.io import read_table

    if Path(path).suffix.lower() in (".yaml", ".yml"):
        return _yaml_figure(path, title)
    table = read_table(path)
    name = table.meta.get("schema")
    if name not in DRAWERS:
        raise ArtefactError(f"{path}: schema {name!r} has no figure; `sinscli plot` draws "
                            f"{', '.join(sorted(DRAWERS))} tables and {', '.join(YAML_KINDS)} "
                            "YAMLs")
    return DRAWERS[name](table, title or f"{Path(path).name} ({name})")


def _yaml_figure(path, title):
    from sinscli.io.yaml_io import read_yaml
    from sinscli.plot import yaml_figures

    doc = read_yaml(path)
    kind = doc.get("kind") if isinstance(doc, dict) else None
    if kind not in YAML_KINDS:
        raise ArtefactError(f"{path}: a YAML of kind {kind!r} has no figure; `sinscli plot` "
                            f"draws {', '.join(YAML_KINDS)} YAMLs and "
                            f"{', '.join(sorted(DRAWERS))} tables")
    from sinscli.io import read_yaml_artefact

    doc = read_yaml_artefact(path, kind)          # checked whole (end marker, version)
    label = title or f"{Path(path).name} ({kind})"
    try:
        if kind == "calibration":
            return yaml_figures.calibration(doc, label)
        if kind == "coning_fits":
            return yaml_figures.coning_fits(doc, Path(path), label)
        return yaml_figures.noise_curve(doc, Path(path), label)
    except ArtefactError as exc:
        raise exc.located(path)



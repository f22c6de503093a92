"""Figures of a user's own artefacts (``sinscli plot``): one drawing per kind of artefact,
chosen by the file's schema (Parquet) or kind (YAML)."""

from sinscli.plot.dispatch import YAML_KINDS, figure_of
from sinscli.plot.figures import DRAWERS, save

__all__ = ["DRAWERS", "YAML_KINDS", "figure_of", "save"]

"""Figures of a user's own artefacts (``sinscli plot``): one drawing per kind of artefact,
chosen by the file's schema (Parquet) or kind (YAML)."""

from sinscli.plot.figures import DRAWERS, figure_of, save

__all__ = ["DRAWERS", "figure_of", "save"]

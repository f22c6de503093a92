"""Algorithmic drift under coning: measurement, closed-form laws, sweeps and model fits."""

from sinscli.drift.measure import DriftResult, coning_drift, drift_slope

__all__ = ["DriftResult", "coning_drift", "drift_slope"]

"""Reading coning sweeps (schema ``coning_sweep``) and their fits (``coning_fits``) for the
figure and table items: which points are resolved, which fit belongs to which rows, and
how rows of several amplitudes or phases are kept apart (never averaged together).
"""

from __future__ import annotations

import math

import numpy as np

from sinscli.drift.models import resolved
from sinscli.errors import ArtefactError
from sinscli.report.format import canonical, degrees, fmt

#: rounding floor of |δ| when the sweep's config does not record one
DEFAULT_FLOOR = 1e-12


def fit_floor(config: dict | None) -> float:
    """The sweep's rounding floor of |δ| (config ``fit.floor``)."""
    try:
        return float(config["fit"]["floor"])
    except (TypeError, KeyError, ValueError):
        return DEFAULT_FLOOR


def law_order(meta: dict | None, has_law2: bool = True) -> tuple[str, str]:
    """(orders the column ``delta_law`` holds, the first order it leaves out), by the
    coning_sweep schema version: 3, to eighth order; 2, second + fourth; 1 (or no
    ``delta_law2`` column), second."""
    version = (meta or {}).get("schema_version", 3)
    if not has_law2 or version == 1:
        return "second", "fourth"
    if version == 2:
        return "second + fourth", "sixth"
    return "second to eighth", "tenth"


def resolved_rows(df, floor: float) -> np.ndarray:
    """(n,) bool: the rows of a sweep whose drift is measured (:func:`sinscli.drift.models.
    resolved`); without a ``drift_stderr`` column only the floor applies."""
    d = df["delta"].to_numpy(dtype=float)
    if "drift_stderr" not in df.columns:
        return np.abs(d) > floor
    return resolved(d, df["drift"].to_numpy(dtype=float),
                    df["drift_stderr"].to_numpy(dtype=float), floor)


def need(df, column_values: dict) -> None:
    """Refuse a sweep without a column, or without rows of a given value in it (the
    errors here name no file: the caller adds it, e.g. :meth:`Sources.about`)."""
    for col, val in column_values.items():
        if col not in df.columns:
            raise ArtefactError(f"missing column {col!r}")
        if val is not None and not (df[col] == val).any():
            have = ", ".join(sorted(map(str, df[col].unique()))[:8])
            raise ArtefactError(f"no rows with {col} = {val!r} (has: {have})")


def thesis_method(df, alias: str) -> str:
    """The registry name, as found in the sweep, of a method the thesis names (alias)."""
    name = canonical(alias)
    need(df, {"method": None})
    if not (df["method"] == name).any():
        have = ", ".join(sorted(map(str, df["method"].unique()))[:8])
        raise ArtefactError(f"no rows of {alias} ({name}) in column 'method' "
                            f"(has: {have})")
    return name


def single(df, column: str):
    """The one value of ``column`` in a sweep; ArtefactError naming the column if the rows
    hold several (an item that cannot show them apart must not average them)."""
    need(df, {column: None})
    values = df[column].unique()
    if len(values) != 1:
        shown = ", ".join(fmt(v, 4) for v in sorted(values)[:6])
        raise ArtefactError(f"column {column!r} holds {len(values)} values ({shown}); "
                            "this item shows one — sweep one value per artefact")
    return values[0]


_FACET_TEXT = {"amplitude": lambda v: f"θ_m = φ_m = {fmt(v, 3)} rad",
               "epsilon": lambda v: f"ε = {degrees(v)}",
               "mu": lambda v: f"μ = {fmt(v, 3)}",
               "h": lambda v: f"h = {fmt(v, 3)} s"}


def facet_label(key: dict) -> str:
    """``θ_m = φ_m = 0.1 rad, ε = 90°`` for a facet's column values."""
    return ", ".join(_FACET_TEXT.get(c, lambda v, c=c: f"{c} = {v}")(v) for c, v in key.items())


def facets(df, columns) -> list[tuple[dict, object]]:
    """The sweep split by every distinct combination of ``columns`` (in order of first
    appearance): a list of (``{column: value}``, rows)."""
    for c in columns:
        need(df, {c: None})
    out = []
    for values, g in df.groupby(list(columns), sort=False):
        values = values if isinstance(values, tuple) else (values,)
        out.append((dict(zip(columns, (float(v) for v in values))), g))
    return out


def fit_entry(fits: dict | None, method: str, amplitude: float | None = None,
              epsilon: float | None = None) -> dict | None:
    """The fit of ``method`` at ``amplitude`` and ``epsilon`` (rad) from a coning_fits
    document (the first with a fitted N if several match), or None."""
    if not fits:
        return None
    entries = (fits.get("fits") or {}).get(method) or []

    def at(e, key, value):
        return value is None or key not in e or math.isclose(float(e[key]), float(value),
                                                             rel_tol=1e-9, abs_tol=1e-12)

    entries = [e for e in entries if at(e, "amplitude", amplitude) and at(e, "epsilon", epsilon)]
    ok = [e for e in entries if "N" in e]
    return ok[0] if ok else (entries[0] if entries else None)


def by_mu(df, method: str):
    """One method's rows indexed by μ (sorted); ArtefactError if a μ repeats (several
    amplitudes or phases left in ``df``)."""
    g = df[df["method"] == method].set_index("mu").sort_index()
    if g.index.has_duplicates:
        raise ArtefactError(f"method {method}: several rows per μ; split by amplitude and "
                            "epsilon first")
    return g

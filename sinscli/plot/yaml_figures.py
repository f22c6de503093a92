"""Figures of the YAML artefacts: a calibration's residuals per position, a noise
analysis's Allan curve (its ``curve_file``), and a sweep's model fits over the sweep they
were fitted to (its ``source``).

The calibration figure is the check an engineer makes of a calibration: per position of
the session, ``|calibrated mean f| − g`` (mm/s²; zero for a perfect accelerometer
calibration whatever the pose), and where the calibration reports them, the mean error of
each triad's outputs against the position's nominal input before and after calibration
(log scale: the calibration should take it down by orders of magnitude).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sinscli.errors import ArtefactError


def calibration(doc: dict, title: str):
    """Residuals per position of a calibration document (``sinscli calibrate``'s YAML)."""
    from sinscli.plot.figures import legend_outside, pyplot

    positions = doc.get("positions")
    if not isinstance(positions, dict) or not positions:
        raise ArtefactError("the calibration has no 'positions' to draw")
    names = list(positions)
    x = np.arange(len(names))

    def values(triad, key):
        return np.array([float((positions[n].get(triad) or {}).get(key, np.nan))
                         for n in names])

    norm = values("accel", "norm_error_m_s2") * 1e3
    panels = [("norm", norm)] if np.isfinite(norm).any() else []
    for triad, scale, unit in (("accel", 1.0, "m/s²"), ("gyro", np.degrees(1.0), "deg/s")):
        before, after = values(triad, "mean_error_before"), values(triad, "mean_error_after")
        units = ((doc.get(triad) or {}).get("units") or {}).get("residuals")
        if units not in ("m/s^2", "rad/s"):
            # the errors are in the session's own units (raw counts): not on an SI axis
            continue
        if np.isfinite(before).any() or np.isfinite(after).any():
            panels.append((triad, (before * scale, after * scale, unit)))
    if not panels:
        raise ArtefactError("the calibration's positions hold no residuals to draw")
    plt = pyplot()
    fig, axs = plt.subplots(len(panels), 1, figsize=(max(10.0, 0.35 * len(names) + 6.0),
                                                     2.6 * len(panels) + 0.8),
                            sharex=True, squeeze=False)
    for ax, (kind, data) in zip(axs[:, 0], panels):
        if kind == "norm":
            ok = np.isfinite(data)
            ax.bar(x[ok], data[ok], color="C0", width=0.6, label="|calibrated f| − g")
            ax.axhline(0.0, color="k", lw=0.6)
            ax.set_ylabel("|f| − g, mm/s²")
        else:
            before, after, unit = data
            # a position the estimator fits exactly (three rotations for nine gyro
            # coefficients) has a residual at the rounding floor: not drawn, but said
            exact = np.isfinite(after) & (after <= 1e-9 * np.nanmax(before))
            shown = np.where(exact, np.nan, after)
            ax.semilogy(x, before, "o", color="C3", ms=4, label=f"{kind}: before")
            fitted = [n for n, e in zip(names, exact) if e]
            note = f" ({', '.join(fitted)}: fitted exactly, not drawn)" if fitted else ""
            ax.semilogy(x, shown, "s", color="C2", ms=4, label=f"{kind}: after{note}")
            ax.set_ylabel(f"{kind} mean error, {unit}")
        ax.grid(True, which="both", lw=0.3)
        legend_outside(ax)
    axs[-1, 0].set_xticks(x, names, rotation=60 if len(names) > 6 else 0, fontsize=8)
    axs[-1, 0].set_xlabel("position")
    axs[0, 0].set_title(f"{title}: method {doc.get('method')}")
    fig.tight_layout()
    return fig


def linked(path: Path, name: str, key: str) -> Path:
    """The file a YAML artefact names under ``key``: as written (the commands store it as
    given on their command line, relative to where they ran), else beside the YAML."""
    given = Path(name)
    for candidate in (given, Path(path).parent / given.name, Path(path).parent / given):
        if candidate.is_file():
            return candidate
    raise ArtefactError(f"its {key} {name!r} is neither at {given} nor beside it "
                        f"({Path(path).parent / given.name}): move it back, or plot that "
                        "file itself")


def noise_curve(doc: dict, path: Path, title: str):
    """The Allan curve a noise-terms YAML names (``curve_file``, beside it)."""
    from sinscli.io import read_table
    from sinscli.plot.figures import allan

    name = doc.get("curve_file")
    if not isinstance(name, str):
        raise ArtefactError("the noise analysis names no 'curve_file' to draw")
    return allan(read_table(linked(path, name, "curve_file"), "allan_curve"), title)


def coning_fits(doc: dict, path: Path, title: str):
    """The sweep a fits YAML was fitted to (``source``, beside it), with each fit's model
    (13), ``δ = k μ^N + g μ^(N+2)``, dotted over the μ range it was checked on, as drift
    ``|δ| θ_m φ_m ω`` in deg/h (θ_m = φ_m = the amplitude, as the sweep's)."""
    from sinscli.drift.models import model13
    from sinscli.io import read_table
    from sinscli.plot.figures import legend_outside, sweep

    name = doc.get("source")
    if not isinstance(name, str):
        raise ArtefactError("the fits name no 'source' sweep to draw")
    table = read_table(linked(path, name, "source"), "coning_sweep")
    fig = sweep(table, title)
    ax = fig.axes[0]
    d = table.data
    for entries in (doc.get("fits") or {}).values():
        for e in entries:
            m13 = e.get("model13")
            if not m13:
                continue
            rows = d[(d["method"] == e["method"]) & np.isclose(d["epsilon"], e["epsilon"])
                     & np.isclose(d["amplitude"], e["amplitude"])].sort_values("mu")
            lo, hi = m13["mu_range"]
            rows = rows[(rows["mu"] >= lo) & (rows["mu"] <= hi)]
            if rows.empty:
                continue
            mu = rows["mu"].to_numpy()
            drift = np.abs(model13(mu, m13["k"], m13["N"], m13["g"])) * e["amplitude"] ** 2 \
                * rows["omega"].to_numpy() * np.degrees(1.0) * 3600
            color = next((ln.get_color() for ln in ax.get_lines()
                          if ln.get_label().startswith(e["method"])), "k")
            ax.loglog(mu, drift, ls=":", lw=1.6, color=color,
                      label=f"{e['method']} model (13): k {m13['k']:.4g}, N {m13['N']:g}, "
                            f"g {m13['g']:.3g}")
    legend_outside(ax)
    fig.tight_layout()
    return fig

"""Plot helpers shared by the figure items: headless figures, signed values on log axes.

δ may change sign, so magnitudes go on log axes with filled markers for values > 0 and
open ones for values < 0; points not resolved from rounding or noise are drawn faint.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")  # headless, before anything imports pyplot

import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402


def new_figure(width: float = 7.6, height: float = 4.8) -> Figure:
    """A figure not tied to pyplot (no global state, safe headless); size in inches."""
    return Figure(figsize=(width, height), dpi=100, layout="constrained")


def signed_scatter(ax, x, y, colour, resolved=None, size=4.5, **kw) -> None:
    """Plot |y| against x: filled markers where y > 0, open where y < 0, faint where not
    ``resolved``.

    Parameters
    ----------
    x, y : (n,) values on the axes' units.
    resolved : (n,) bool or None (all resolved).
    size : marker size in points.
    """
    x, y = np.asarray(x, float), np.asarray(y, float)
    resolved = np.ones_like(y, bool) if resolved is None else np.asarray(resolved, bool)
    a = np.abs(y)
    for mask, face in ((y > 0, colour), (y < 0, "white")):
        for res, alpha in ((True, 1.0), (False, 0.3)):
            m = mask & (resolved == res)
            if m.any():
                ax.plot(x[m], a[m], ls="none", marker="o", ms=size, mfc=face, mec=colour,
                        mew=1.0, alpha=alpha, **kw)


def sign_legend_handles(unresolved: bool = False) -> list:
    """Legend entries explaining the filled / open / faint markers of :func:`signed_scatter`."""
    h = [Line2D([], [], ls="none", marker="o", mfc="k", mec="k", ms=5, label="value > 0"),
         Line2D([], [], ls="none", marker="o", mfc="white", mec="k", ms=5, label="value < 0")]
    if unresolved:
        h.append(Line2D([], [], ls="none", marker="o", mfc="k", mec="k", ms=5, alpha=0.3,
                        label="below rounding floor / noise"))
    return h


def panels(fig: Figure, n: int, sharey: bool = True) -> list:
    """``n`` side-by-side axes (one per facet), as a list."""
    axes = fig.subplots(1, n, sharey=sharey, squeeze=False)[0]
    return list(axes)

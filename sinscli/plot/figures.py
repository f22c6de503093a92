"""The figure of each artefact kind, as navigation engineers draw them: angles in degrees
against time, errors in their own panel (arcseconds when they are small), rates in deg/s,
specific force in m/s², Allan deviation log–log with its confidence band, drift against μ
log–log per method; units on every axis, legends outside the data.

Each drawer takes the validated :class:`sinscli.io.parquet.Table` (or YAML document) and
returns a matplotlib Figure whose lines hold exactly the values shown (the tests read them
back); :func:`save` writes it atomically in the format the extension names.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sinscli.errors import SinsError, UsageError

#: formats matplotlib writes that a user asks for by extension
FORMATS = (".png", ".svg", ".pdf")
#: a window turning faster than this (deg/s, any axis) is not drawn static whatever the
#: detector says: the largest zero-rate offset of a consumer MEMS gyro's datasheet
#: (InvenSense MPU-6050, ±20 °/s), so an uncalibrated one at rest still counts as at rest
MAX_REST_RATE_DEG_S = 20.0
#: errors below this many degrees are drawn in arcseconds
ARCSEC_BELOW_DEG = 0.05


def pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def legend_outside(ax):
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)


def _error_scale(values_rad) -> tuple[float, str]:
    finite = np.asarray(values_rad, float)
    finite = finite[np.isfinite(finite)]
    big = np.degrees(np.abs(finite)).max() if finite.size else 0.0
    return (np.degrees(1.0) * 3600, "arcsec") if big < ARCSEC_BELOW_DEG else \
        (np.degrees(1.0), "deg")


def attitude(table, title):
    """yaw, pitch, roll (deg) against t; the errors against truth and against the
    reference, when the table holds them, in a panel below."""
    plt = pyplot()
    d = table.data
    errs = [c for c in ("err_yaw", "err_pitch", "err_roll", "err_angle") if c in d]
    refs = [c for c in ("ref_err_yaw", "ref_err_pitch", "ref_err_roll", "ref_err_angle")
            if c in d]
    rows = 1 + bool(errs) + bool(refs)
    fig, axes = plt.subplots(rows, 1, figsize=(9.5, 2.8 * rows + 0.6), sharex=True,
                             squeeze=False)
    axes = axes[:, 0]
    t = d["t"].to_numpy()
    for c in ("yaw", "pitch", "roll"):
        if c in d:
            axes[0].plot(t, np.degrees(d[c].to_numpy()), lw=0.9, label=c)
    axes[0].set_ylabel("angle, deg")
    legend_outside(axes[0])
    for ax, cols, what in ((axes[1] if errs else None, errs, "error against truth"),
                           (axes[-1] if refs else None, refs, "error against reference")):
        if ax is None:
            continue
        k, unit = _error_scale(d[cols].to_numpy())
        for c in cols:
            ax.plot(t, d[c].to_numpy() * k, lw=0.9, label=c)
        ax.set_ylabel(f"{what}, {unit}")
        legend_outside(ax)
    axes[-1].set_xlabel("time, s")
    for ax in axes:
        ax.grid(True, lw=0.3)
    axes[0].set_title(title)
    fig.tight_layout()
    return fig


def _spans(ax, t, runs, color, label):
    for i, (a, b) in enumerate(runs):
        ax.axvspan(t[a], t[min(b, len(t)) - 1], color=color, alpha=0.15, lw=0,
                   label=label if i == 0 else None)


def imu(table, title):
    """Gyro rates (deg/s; increments divided by the sample interval) and specific force
    (m/s²) against t; the sections of a session and the static windows the detector finds
    shaded."""
    from sinscli.io.schemas import ACCEL, GYRO

    plt = pyplot()
    d, units = table.data, table.units
    t = d["t"].to_numpy()
    dt = float(table.meta.get("sample_interval_s") or np.median(np.diff(t)))
    has_acc = all(c in d for c in ACCEL)
    fig, axes = plt.subplots(1 + has_acc, 1, figsize=(9.5, 3.0 * (1 + has_acc) + 0.6),
                             sharex=True, squeeze=False)
    axes = axes[:, 0]
    g = d[list(GYRO)].to_numpy(float)
    gunit = units.get(GYRO[0], "rad/s")
    if gunit == "rad":
        g, glabel = np.degrees(g / dt), "angular rate (increments / dt), deg/s"
    elif gunit == "rad/s":
        g, glabel = np.degrees(g), "angular rate, deg/s"
    else:
        glabel = f"gyro, {gunit}"
    for k, c in enumerate(GYRO):
        axes[0].plot(t, g[:, k], lw=0.7, label=c)
    axes[0].set_ylabel(glabel)
    a = None
    if has_acc:
        a = d[list(ACCEL)].to_numpy(float)
        aunit = units.get(ACCEL[0], "m/s^2")
        if aunit == "m/s":
            a, alabel = a / dt, "specific force (increments / dt), m/s²"
        else:
            alabel = "specific force, m/s²" if aunit == "m/s^2" else f"accelerometer, {aunit}"
        for k, c in enumerate(ACCEL):
            axes[1].plot(t, a[:, k], lw=0.7, label=c)
        axes[1].set_ylabel(alabel)
    if "section" in d:
        sec = d["section"].astype(str).to_numpy()
        change = np.flatnonzero(sec[1:] != sec[:-1]) + 1
        starts = np.concatenate([[0], change])
        stops = np.concatenate([change, [len(sec)]])
        for a0, b0 in zip(starts, stops):
            for ax in axes:
                ax.axvline(t[a0], color="0.6", lw=0.5)
            axes[0].text(t[a0], 1.0, sec[a0], transform=axes[0].get_xaxis_transform(),
                         fontsize=7, va="bottom", rotation=30)
    try:
        from sinscli.static_intervals import static_intervals

        runs = static_intervals(d[list(GYRO)].to_numpy(float), a, 1.0 / dt)
    except SinsError:              # a record the detector cannot judge: no shading
        runs = []
    if gunit in ("rad", "rad/s"):
        # the detector judges a window against the record's own rest; in a record that
        # never rests (a constant turn) that "rest" turns too: no window whose mean rate
        # exceeds any gyro's zero-rate offset is shown static
        runs = [(a0, b0) for a0, b0 in runs
                if np.abs(g[a0:b0].mean(axis=0)).max() <= MAX_REST_RATE_DEG_S]
    for ax in axes:
        _spans(ax, t, runs, "C2", "static (detector)")
        ax.grid(True, lw=0.3)
        legend_outside(ax)
    axes[-1].set_xlabel("time, s")
    axes[0].set_title(title, pad=18 if "section" in d else 6)
    fig.tight_layout()
    return fig


def allan(table, title):
    """Overlapping Allan deviation per axis, log–log, with its confidence band and the
    fitted model where the curve holds it; gyros and accelerometers apart."""
    from sinscli.noise.curve import axes_in, column

    plt = pyplot()
    d = table.data
    axes_have = axes_in(table)
    groups = [[a for a in axes_have if a.startswith("gyro")],
              [a for a in axes_have if a.startswith("accel")]]
    groups = [g for g in groups if g]
    fig, axs = plt.subplots(1, len(groups), figsize=(6.0 * len(groups) + 1.5, 4.6),
                            squeeze=False)
    tau = d["tau"].to_numpy()
    for ax, group in zip(axs[0], groups):
        for k, a in enumerate(group):
            y = d[column("adev", a)].to_numpy()
            ax.loglog(tau, y, color=f"C{k}", lw=1.0, label=a)
            lo, hi = column("adev_lo", a), column("adev_hi", a)
            if lo in d and hi in d:
                ax.fill_between(tau, d[lo], d[hi], color=f"C{k}", alpha=0.15, lw=0)
            if column("model", a) in d:
                ax.loglog(tau, d[column("model", a)], color=f"C{k}", lw=0.8, ls="--",
                          label=f"{a} model")
        unit = table.units.get(column("adev", group[0]), "")
        ax.set_xlabel("averaging time τ, s")
        ax.set_ylabel(f"Allan deviation, {unit}")
        ax.grid(True, which="both", lw=0.3)
        legend_outside(ax)
    axs[0][0].set_title(title)
    fig.tight_layout()
    return fig


def sweep(table, title):
    """|drift| (deg/h) against μ, log–log, one line per method (and ε), the law's
    prediction dashed where the sweep holds it."""
    plt = pyplot()
    d = table.data
    fig, ax = plt.subplots(figsize=(9.5, 5.2))
    groups = list(d.groupby(["method", "epsilon"], sort=False))
    for k, ((method, eps), g) in enumerate(groups):
        g = g.sort_values("mu")
        mu = g["mu"].to_numpy()
        label = method if d["epsilon"].nunique() == 1 else \
            f"{method}, ε = {np.degrees(eps):.0f}°"
        ax.loglog(mu, np.abs(g["drift_deg_h"].to_numpy()), "o-", ms=3, lw=0.9,
                  color=f"C{k % 10}", label=label)
        law = g["delta_law"].to_numpy() * g["amplitude"].to_numpy() ** 2 \
            * g["omega"].to_numpy() * np.degrees(1.0) * 3600
        if np.isfinite(law).any():
            ax.loglog(mu, np.abs(law), ls="--", lw=0.8, color=f"C{k % 10}")
    ax.set_xlabel("μ = ω h, rad")
    ax.set_ylabel("|drift|, deg/h (dashed: the law)")
    ax.grid(True, which="both", lw=0.3)
    if len(groups) <= 24:
        legend_outside(ax)
    ax.set_title(title)
    fig.tight_layout()
    return fig


#: schema or YAML kind -> drawer
DRAWERS = {"attitude": attitude, "imu": imu, "allan_curve": allan, "coning_sweep": sweep}


def save(fig, path) -> Path:
    """Write ``fig`` in the format ``path``'s extension names, atomically."""
    from sinscli.io import atomic_path

    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        raise UsageError(f"option '-o': {str(path)!r}: the extension says the format, one of "
                         f"{', '.join(FORMATS)}")
    with atomic_path(path, force=True) as tmp:
        fig.savefig(tmp, format=suffix[1:], dpi=120)
    pyplot().close(fig)
    return Path(path)

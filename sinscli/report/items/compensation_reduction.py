"""Reduction factor of coning-drift compensation over frequency, amplitude and phase
shift, with exact gyros and with RL-28-class gyro errors seen by the estimator (two
`sweep-coning --coning-compensation` sweeps)."""

from __future__ import annotations

import numpy as np

from sinscli.errors import ArtefactError
from sinscli.report import thesis
from sinscli.report.plotting import new_figure
from sinscli.report.registry import Output, Sources, figure, parquet

#: the frequencies (Hz) shown as columns: the nearest grid point to each
COLUMNS_HZ = (1, 5, 10, 15, 20, 30, 40, 50, 60)


def reduction(df):
    """(factor, is_lower_bound, off): |drift| / |drift_compensated|; where the compensated
    drift is under 3 standard errors, |drift| / (3 σ) as a lower bound; ``off`` where
    nothing was subtracted (no coning, or no drift resolved): the factor is 1 there."""
    d = np.abs(df["drift"].to_numpy(float))
    c = np.abs(df["drift_compensated"].to_numpy(float))
    s = 3 * df["drift_compensated_stderr"].to_numpy(float)
    off = df["drift_predicted"].to_numpy(float) == 0
    low = (c < s) & ~off
    r = d / np.where(low, s, c)
    return np.where(off, 1.0, r), low, off


def grid(df):
    """Rows (amplitude, ε), columns COLUMNS_HZ: log10 factor, factor, lower-bound flags."""
    if "drift_compensated" not in df.columns:
        raise ArtefactError("no drift_compensated column (run sweep-coning with "
                            "--coning-compensation)")
    r, low, off = reduction(df)
    df = df.assign(_r=r, _lb=low, _off=off)
    f = np.unique(df["frequency_hz"].to_numpy(float))
    cols = [float(f[np.argmin(np.abs(f - c))]) for c in COLUMNS_HZ]
    rows = sorted({(a, e) for a, e in zip(df["amplitude"], df["epsilon"])})
    val = np.full((len(rows), len(cols)), np.nan)
    lb = np.zeros_like(val, dtype=bool)
    nothing = np.zeros_like(val, dtype=bool)
    for i, (a, e) in enumerate(rows):
        for j, fc in enumerate(cols):
            x = df[(df["amplitude"] == a) & (df["epsilon"] == e) & (df["frequency_hz"] == fc)]
            if len(x):
                val[i, j], lb[i, j] = float(x["_r"].iloc[0]), bool(x["_lb"].iloc[0])
                nothing[i, j] = bool(x["_off"].iloc[0])
    return rows, cols, val, lb, nothing


def _panel(ax, rows, cols, val, lb, nothing, title):
    im = ax.imshow(np.log10(np.clip(val, 1e-3, None)), cmap="RdYlGn", vmin=-1, vmax=6,
                   aspect="auto")
    for i in range(len(rows)):
        for j in range(len(cols)):
            v = val[i, j]
            if np.isfinite(v):
                txt = "off" if nothing[i, j] else \
                    (f"{v:.2g}" if v < 100 else f"{v:.0e}".replace("e+0", "e"))
                ax.text(j, i, ("≥" if lb[i, j] else "") + txt, ha="center", va="center",
                        fontsize=5.6)
    ax.set_xticks(range(len(cols)), [f"{c:g}" for c in cols], fontsize=7)
    ax.set_yticks(range(len(rows)), [f"{np.degrees(a):.2g}°, ε {np.degrees(e):.0f}°"
                                     for a, e in rows], fontsize=6.5)
    ax.set_xlabel("oscillation frequency  [Hz]", fontsize=8)
    ax.set_title(title, fontsize=9)
    return im


@figure("compensation_reduction", order=53,
        title="Coning compensation — reduction factor over frequency, amplitude and phase "
              "shift (SAKS3h4, 200 Hz)",
        claim=thesis.REDUCTION_CLAIM,
        exact=parquet("compensation/grid/sweep.parquet", "coning_sweep"),
        noisy=parquet("compensation/grid_noise/sweep.parquet", "coning_sweep", required=False))
def compensation_reduction(src: Sources) -> Output:
    sets = [("exact", "exact gyros")]
    if src.has("noisy"):
        sets.append(("noisy", "estimator sees RL-28-class gyro errors"))
    fig = new_figure(6.2 * len(sets), 7.4)
    axes = fig.subplots(1, len(sets), squeeze=False)[0]
    measured = []
    im = None
    for ax, (name, title) in zip(axes, sets):
        df = src.table(name).data
        with src.about(name):
            rows, cols, val, lb, nothing = grid(df)
        im = _panel(ax, rows, cols, val, lb, nothing, title)
        r, low, off = reduction(df)
        eps = np.degrees(df["epsilon"].to_numpy(float))
        coned = np.abs(np.sin(np.radians(eps))) > 0.1
        measured.append(f"{title}: reduction over ε ∉ {{0°, 180°}}: min {np.min(r[coned]):.3g}×, "
                        f"median {np.median(r[coned]):.3g}×; above {thesis.FIG9_REDUCTION:g}× at "
                        f"{int(np.sum(r[coned] > thesis.FIG9_REDUCTION))}/{int(coned.sum())} points")
        if (~coned).any():
            measured.append(f"{title}: at ε = 0°/180° nothing is subtracted at "
                            f"{int(np.sum(off[~coned]))}/{int((~coned).sum())} points (the "
                            "law predicts no drift there — what drift there is lies beyond its "
                            "second + fourth order in the amplitudes — so no drift is resolved against "
                            "the phase error): factor 1, no harm")
        if off[coned].any():
            measured.append(f"{title}: nothing subtracted at {int(np.sum(off[coned]))} points "
                            "with ε ∉ {0°, 180°}")
        if coned.any():
            i = np.flatnonzero(coned)[np.argmin(r[coned])]
            x = df.iloc[i]
            measured.append(f"{title}: lowest factor {r[i]:.3g}× at {x['frequency_hz']:.3g} Hz, "
                            f"θ_m = φ_m = {np.degrees(x['amplitude']):.2g}°, ε = "
                            f"{np.degrees(x['epsilon']):.0f}° (drift there "
                            f"{x['drift']:.3g} rad/s, law's prediction {x['drift_predicted']:.3g}: "
                            "the law is of second + fourth order in the amplitudes)")
    fig.colorbar(im, ax=list(axes), shrink=0.6, label="log10 reduction factor")
    caption = ("Each cell: |drift| / |drift after compensation| of the yaw of SAKS3h4 at "
               "h = 0.005 s, the coning estimated over the whole record (20 periods) and the "
               "closed-form law's drift subtracted; 'off' where nothing was subtracted (no coning, or no drift resolved against the phase uncertainty: factor 1); '≥' where the compensated drift is below "
               "three standard errors of its slope (the factor is then a lower bound). Rows: "
               "θ_m = φ_m and ε. With gyro errors the estimator sees noisy, quantised "
               "increments (angle random walk 0.003 °/√h, 2″ pulses) while the attitude is the "
               "exact gyros' — the noise's own random walk is not coning drift.")
    return Output(figure=fig, measured=measured, caption=caption,
                  config=src.table("exact").meta.get("config"))

"""The coning components of a recorded motion, by the thesis's estimator
(:func:`sinscli.drift.coning_estimate.estimate_window`) applied in turn: each pass finds
the dominant component of what is left, whose fitted sinusoids (every axis, least squares
at the found ω) are then removed before the next pass."""

from __future__ import annotations

import numpy as np

from sinscli.errors import SinsError

#: a further component is kept only if both its amplitudes exceed this share of the first's
MIN_SHARE = 1e-3


def components_from_rates(t, rate, kind: str, h: float, max_components: int = 3):
    """(components, estimates) from gyro data: ``t`` (n,) s (for increments, each
    interval's end), ``rate`` (n, 3) rad/s (increments / h), ``kind`` "rate" or
    "increment". Components are :class:`~sinscli.advise.environment.Component`; the
    estimates are the :class:`~sinscli.drift.coning_estimate.ConingEstimate` of each pass
    (the last one the pass that stopped)."""
    from sinscli.advise.environment import Component
    from sinscli.drift.coning_estimate import estimate_window

    t = np.asarray(t, float)
    left = np.asarray(rate, float).copy()
    tc = t - (h / 2 if kind == "increment" else 0.0)
    comps, ests = [], []
    for _ in range(max_components):
        est = estimate_window(t, left, kind, h)
        ests.append(est)
        if not est.coning:
            break
        if comps and min(est.theta_m / comps[0].theta, est.phi_m / comps[0].phi) < MIN_SHARE:
            break
        comps.append(Component(est.theta_m, est.phi_m, est.omega, est.epsilon))
        design = np.stack([np.ones_like(tc), np.cos(est.omega * tc),
                           np.sin(est.omega * tc)], axis=1)
        coef, *_ = np.linalg.lstsq(design, left, rcond=None)
        left = left - design[:, 1:] @ coef[1:]
    if not comps:
        raise SinsError(f"no coning found in the record ({ests[0].reason})")
    return comps, ests


def components_from_record(path, max_components: int = 3):
    """:func:`components_from_rates` on an IMU Parquet record (``sinscli simulate motion``,
    ``sinscli import``); errors name the file."""
    from sinscli.io.parquet import read_table
    from sinscli.io.schemas import GYRO, T

    table = read_table(path, "imu")
    meta = table.meta
    kind = meta.get("gyro_kind")
    if kind not in ("rate", "increment"):
        raise SinsError(f"gyro kind {kind!r}: calibrate the record first (rates or "
                        "increments in SI are needed)", file=path)
    h = float(meta["sample_interval_s"])
    g = table.data[list(GYRO)].to_numpy(float)
    if kind == "increment":
        g = g / h
    try:
        return components_from_rates(table.data[T].to_numpy(float), g, kind, h,
                                     max_components)
    except SinsError as exc:
        raise exc.located(path) from None

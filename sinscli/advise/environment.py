"""An environment to advise on: coning components, a drift budget, candidate gyro rates.

YAML keys (SI, or with the unit suffixes of :mod:`sinscli.config`)::

    components:                      # one or more; θ_m, φ_m about x and y, ε pitch ahead
      - {theta_deg: 1.0, phi_deg: 1.0, frequency_hz: 20, epsilon_deg: 90}
    budget_deg_h: 1.0e-3             # |drift| allowed (or budget: rad/s)
    rates_hz: [100, 200, 400, 1000]  # candidate gyro sample rates
    costs: costs.yaml                # optional, relative to this file
    methods: [all]                   # optional: method names or 'all'
    law_tolerance: 0.05              # optional: relative accuracy assumed of the laws

or, instead of ``components``, a power spectral density of the body rate about x and y::

    psd:
      frequency_hz: [2, 8, 10, 12, 40]  # grid (Hz), increasing; linear between points
      x: [0, 0, 0.03, 0, 0]             # one-sided PSD of the rate about x (pitch)
      y: [0, 0, 0.03, 0, 0]             # ... about y (roll)
      units: deg^2/s^2/Hz               # or rad^2/s^2/Hz
      epsilon_deg: 90                   # pitch ahead of roll in every band (90: the worst)
      bands: 3                          # at most 3 bands: stretches of nonzero power

A PSD holds no phase between the axes (a cross-spectral density would); ``epsilon`` says
it, 90° being the most drift for most methods. Each stretch of nonzero power (a line, or
a continuum) is a band, the nearest merged down to ``bands``; each band becomes one coning
component (:func:`psd_components`): rate variance σ² = ∫ S df about each axis, a sinusoid of
amplitude √(2σ²) at the band's power-weighted mean frequency ω_b, so θ_m = √(2σ_x²)/ω_b,
φ_m = √(2σ_y²)/ω_b; at most 3 bands, and from there on the environment is those
components (the cross terms between them included, commensurate centres refused). What
this leaves out: at second order a band's drift is that of its centroid tone to the
kernel's variation across the band; at fourth order the terms among the frequencies of a
continuum inside one band are not those of one tone (not checked against a random-phase
continuum). Narrow peaks, a shaker's or an engine's lines, are what it suits.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from sinscli.config import build, spec
from sinscli.errors import ConfigError

#: the largest μ = ω h at which an option is considered (the laws are checked up to it);
#: a rate giving more for some component is left out
MAX_MU = 1.0
#: the largest amplitude (rad) the laws are checked at against simulation (the random
#: environments of tests/test_advise.py; at 30° the advice missed its budget by 17 %)
MAX_AMPLITUDE = 0.2
#: °/h of drift per (rad/s)
DEG_H_PER_RAD_S = 180.0 / math.pi * 3600.0


@dataclass(frozen=True)
class Component:
    """One coning component: θ = θ_m sin(ωt + ε) about x, γ = φ_m sin ωt about y."""

    theta: float = spec(unit="rad", gt=0.0, le=MAX_AMPLITUDE, doc="pitch amplitude θ_m (rad)")
    phi: float = spec(unit="rad", gt=0.0, le=MAX_AMPLITUDE, doc="roll amplitude φ_m (rad)")
    frequency: float = spec(unit="rad/s", cyclic=True, gt=0.0, doc="ω (rad/s)")
    epsilon: float = spec(math.pi / 2, unit="rad", ge=-2 * math.pi, le=2 * math.pi,
                          doc="phase shift ε of pitch ahead of roll (rad)")

    @property
    def frequency_hz(self) -> float:
        return self.frequency / (2 * math.pi)


#: PSD units -> factor to (rad/s)²/Hz
PSD_UNITS = {"rad^2/s^2/Hz": 1.0, "deg^2/s^2/Hz": (math.pi / 180) ** 2}


@dataclass(frozen=True)
class RatePSD:
    """One-sided PSD of the body rate about x and y on a frequency grid."""

    frequency_hz: tuple[float, ...] = spec(gt=0.0, doc="grid (Hz), increasing")
    x: tuple[float, ...] = spec(ge=0.0, doc="PSD of the rate about x (pitch), in ``units``")
    y: tuple[float, ...] = spec(ge=0.0, doc="PSD of the rate about y (roll), in ``units``")
    units: str = spec(choices=tuple(PSD_UNITS), doc="units of x and y")
    epsilon: float = spec(math.pi / 2, unit="rad", ge=-2 * math.pi, le=2 * math.pi,
                          doc="phase of pitch ahead of roll in every band (rad)")
    bands: int = spec(3, ge=1, le=3, doc="at most this many bands, the stretches of "
                      "nonzero power (at most 3: the normal form on the torus of their phases)")

    def __post_init__(self):
        n = len(self.frequency_hz)
        if n < 2:
            raise ConfigError("key 'psd.frequency_hz': at least two frequencies")
        if len(self.x) != n or len(self.y) != n:
            raise ConfigError(f"keys 'psd.x' and 'psd.y' must have as many values as "
                              f"'psd.frequency_hz' ({n}; got {len(self.x)} and {len(self.y)})")
        if any(b <= a for a, b in zip(self.frequency_hz, self.frequency_hz[1:])):
            raise ConfigError("key 'psd.frequency_hz' must increase strictly")


def _moments(x, y) -> tuple[float, float]:
    """(∫ y dx, ∫ x y dx) of ``y`` linear between the nodes ``x``, exactly."""
    import numpy as np

    dx, x0, x1, y0, y1 = np.diff(x), x[:-1], x[1:], y[:-1], y[1:]
    return (float(np.sum(dx * (y0 + y1)) / 2),
            float(np.sum(dx * (2 * x0 * y0 + x0 * y1 + x1 * y0 + 2 * x1 * y1)) / 6))


def _lines(f, power, n_max: int) -> list[tuple[float, float]]:
    """Frequency intervals (Hz) of the stretches where ``power`` (linear between the grid
    points ``f``) is not zero, the two nearest in log frequency merged until at most
    ``n_max`` remain."""
    import numpy as np

    live = (power[:-1] > 0) | (power[1:] > 0)            # segment i: f[i]..f[i + 1]
    runs, start = [], None
    for i, on in enumerate(live):
        if on and start is None:
            start = i
        if not on and start is not None:
            runs.append([f[start], f[i]])
            start = None
    if start is not None:
        runs.append([f[start], f[-1]])
    while len(runs) > n_max:
        gaps = [np.log(b[0] / a[1]) for a, b in zip(runs, runs[1:])]
        k = int(np.argmin(gaps))
        runs[k:k + 2] = [[runs[k][0], runs[k + 1][1]]]
    return [tuple(r) for r in runs]


def psd_components(psd: RatePSD, where: str = "environment") -> tuple[Component, ...]:
    """The bands of ``psd`` as components (module docstring): each stretch of nonzero
    power (a line, or a continuum) one band, at most ``psd.bands`` of them (the nearest
    merged); a band with no power about one of the axes makes no coning and is left out."""
    import numpy as np

    f = np.asarray(psd.frequency_hz, float)
    k = PSD_UNITS[psd.units]
    sx, sy = np.asarray(psd.x, float) * k, np.asarray(psd.y, float) * k
    out = []
    for lo, hi in _lines(f, sx + sy, psd.bands):
        g = f[(f >= lo) & (f <= hi)]
        (vx, mx), (vy, my) = _moments(g, np.interp(g, f, sx)), _moments(g, np.interp(g, f, sy))
        if vx <= 0 or vy <= 0:
            continue
        w = 2 * math.pi * (mx + my) / (vx + vy)
        theta, phi = math.sqrt(2 * vx) / w, math.sqrt(2 * vy) / w
        if max(theta, phi) > MAX_AMPLITUDE:
            raise ConfigError(f"{where}: key 'psd': the band {lo:.4g}–{hi:.4g} Hz has an "
                              f"amplitude of {math.degrees(max(theta, phi)):.3g}° (the laws "
                              f"are checked to {math.degrees(MAX_AMPLITUDE):.3g}°); check "
                              "'units'")
        out.append(Component(theta, phi, w, psd.epsilon))
    if not out:
        raise ConfigError(f"{where}: key 'psd': no band has power about both x and y: no "
                          "coning, no drift to advise on")
    return tuple(out)


@dataclass(frozen=True)
class Environment:
    budget: float = spec(unit="rad/s", gt=0.0, doc="drift budget |D| (rad/s)")
    rates_hz: tuple[float, ...] = spec(gt=0.0, doc="candidate gyro sample rates (Hz)")
    components: tuple[Component, ...] = spec(())
    psd: RatePSD | None = spec(None, doc="the body rate's PSD, instead of components")
    costs: str | None = spec(None, doc="cost table YAML (relative to the environment file)")
    methods: tuple[str, ...] = spec(("all",), doc="method names, or 'all'")
    law_tolerance: float = spec(0.05, ge=0.0, lt=1.0,
                                doc="relative accuracy assumed of the drift laws")

    def __post_init__(self):
        if not self.components and self.psd is None:
            raise ConfigError("key 'components' is empty (or give 'psd')")
        if not self.rates_hz:
            raise ConfigError("key 'rates_hz' is empty")

    @property
    def budget_deg_h(self) -> float:
        return self.budget * DEG_H_PER_RAD_S


def environment_from_dict(raw: dict, where: str = "environment", base: Path | None = None):
    """:class:`Environment` from a mapping; ``costs`` resolved against ``base``."""
    if isinstance(raw, dict) and "psd" in raw and "components" in raw:
        raise ConfigError(f"{where}: give 'components' or 'psd', not both")
    env = build(Environment, raw, where)
    if env.psd is not None:
        from dataclasses import replace

        env = replace(env, components=psd_components(env.psd, where))
    if env.costs is not None and base is not None and not Path(env.costs).is_absolute():
        from dataclasses import replace

        env = replace(env, costs=str(base / env.costs))
    from sinscli.advise.checks import check_commensurate, method_list

    method_list(env.methods, f"{where}: key 'methods'")
    check_commensurate(env.components, where)
    check_rates(env.components, env.rates_hz, f"{where}: key 'rates_hz'")
    return env


def check_rates(components, rates_hz, where: str) -> None:
    """ConfigError naming ``where`` when every rate gives μ = ω h > :data:`MAX_MU` for the
    fastest component (no option to advise)."""
    top = max(c.frequency for c in components)
    if all(top / r > MAX_MU for r in rates_hz):
        raise ConfigError(f"{where}: every rate gives μ = ω h > {MAX_MU:g} rad for the "
                          f"fastest component ({top / (2 * math.pi):g} Hz); the laws are "
                          f"checked up to {MAX_MU:g} rad: offer at least {top / MAX_MU:.4g} Hz")


def load_environment(path) -> Environment:
    """Read and validate an environment YAML; ConfigError naming the file and key."""
    from sinscli.io.yaml_io import read_yaml

    from sinscli.io.yaml_kinds import refuse_wrong_kind

    path = Path(path)
    raw = read_yaml(path)
    try:
        return environment_from_dict(raw, str(path), path.parent)
    except ConfigError:
        refuse_wrong_kind(path, raw, "environment")    # another kind of file: say which
        raise
